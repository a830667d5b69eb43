//! What the binary's tests share: running `motes`, and a fresh folder per test.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs the `motes` binary with `args` and waits for it.
pub fn motes(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_motes")).args(args).output().unwrap()
}

/// An empty folder for test `name`, under the system's temporary folder.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("motes-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The arrays of a VTP file written with appended raw data, zlib-compressed, UInt64 headers:
/// `(name, type, bytes)` decoded as VTK does.
#[allow(dead_code)] // used by some of the test files
pub fn vtp_arrays(path: &Path) -> Vec<(String, String, Vec<u8>)> {
    use std::io::Read;
    let bytes = std::fs::read(path).unwrap();
    let open: &[u8] = b"<AppendedData encoding=\"raw\">\n   _";
    let marker = bytes.windows(open.len()).position(|w| w == open).expect("appended data");
    let head = String::from_utf8_lossy(&bytes[..marker]).to_string();
    assert!(head.contains("compressor=\"vtkZLibDataCompressor\"") && head.contains("header_type=\"UInt64\""));
    assert!(!head.contains("format=\"ascii\""), "every array is binary");
    let data = &bytes[marker + open.len()..];
    let u64_at = |o: usize| u64::from_le_bytes(data[o..o + 8].try_into().unwrap()) as usize;
    let mut out = Vec::new();
    for tag in head.split("<DataArray ").skip(1) {
        let attr = |k: &str| tag.split(&format!("{k}=\"")).nth(1).unwrap().split('"').next().unwrap().to_string();
        let offset: usize = attr("offset").parse().unwrap();
        let (blocks, block, last) = (u64_at(offset), u64_at(offset + 8), u64_at(offset + 16));
        let sizes: Vec<usize> = (0..blocks).map(|b| u64_at(offset + 24 + 8 * b)).collect();
        let mut at = offset + 24 + 8 * blocks;
        let mut raw = Vec::new();
        for (b, &size) in sizes.iter().enumerate() {
            let mut z = flate2::read::ZlibDecoder::new(&data[at..at + size]);
            let mut chunk = Vec::new();
            z.read_to_end(&mut chunk).unwrap();
            let want = if b + 1 == blocks && last != 0 { last } else { block };
            assert_eq!(chunk.len(), want, "block {b} of {}", attr("Name"));
            raw.extend_from_slice(&chunk);
            at += size;
        }
        out.push((attr("Name"), attr("type"), raw));
    }
    out
}

/// The temporary files (`.NAME.tmp-PID…`) left in `dir`: none after any run that ended.
#[allow(dead_code)] // used by some of the test files
pub fn temp_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.contains(".tmp"))
        .collect()
}

/// Sends Ctrl-C (SIGINT) to `child` and waits for it to end.
#[allow(dead_code)] // used by some of the test files
pub fn interrupt(child: std::process::Child) -> std::process::Output {
    Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    child.wait_with_output().unwrap()
}
