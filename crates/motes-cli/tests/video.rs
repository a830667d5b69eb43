//! Videos (issue 23): a 600-frame GIF is written in bounded memory (frames stream to the file),
//! and an interrupted MP4 keeps the frames drawn so far and exits 130. Its own test binary, so
//! that the children's peak memory it reads is its own children's.

use std::process::Command;

mod common;
use common::{interrupt, motes, temp_dir, temp_files};

/// The largest peak resident size of this process's finished children, KiB.
fn children_peak_kib() -> i64 {
    // SAFETY: getrusage writes into the struct we pass; nothing else is touched.
    unsafe {
        let mut r: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_CHILDREN, &mut r);
        r.ru_maxrss
    }
}

#[cfg(unix)]
#[test]
fn issue_23_a_600_frame_gif_is_written_in_bounded_memory() {
    let d = temp_dir("gif-memory");
    // 30 frames first: its peak is the baseline. Then 600: with the frames held in memory
    // (192 × 108 × 4 bytes each) it would need 50 MB more.
    let run = |frames: &str| {
        let gif = d.join(format!("f{frames}.gif"));
        let out = motes(&[
            "render",
            "fountain",
            "--out",
            gif.to_str().unwrap(),
            "--size",
            "192x108",
            "--frames",
            frames,
            "-q",
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let mut rd = gif::DecodeOptions::new().read_info(std::fs::File::open(&gif).unwrap()).unwrap();
        let mut n = 0;
        while rd.read_next_frame().unwrap().is_some() {
            n += 1;
        }
        n
    };
    assert_eq!(run("30"), 30);
    let short = children_peak_kib();
    assert_eq!(run("600"), 600);
    let long = children_peak_kib();
    assert!(long - short < 16 * 1024, "600 frames peaked at {long} KiB, 30 frames at {short} KiB");
}

#[cfg(unix)]
#[test]
fn issue_23_an_interrupted_mp4_keeps_the_frames_drawn_so_far() {
    if !Command::new("ffmpeg").arg("-version").output().is_ok_and(|o| o.status.success()) {
        assert!(std::env::var_os("MOTES_REQUIRE_FFMPEG").is_none(), "CI installs ffmpeg; it is missing");
        eprintln!("skipped: ffmpeg is not installed");
        return;
    }
    let d = temp_dir("mp4-interrupt");
    let mp4 = d.join("out.mp4");
    let child = Command::new(env!("CARGO_BIN_EXE_motes"))
        .args(["render", "fountain", "--out", mp4.to_str().unwrap(), "--size", "64x36", "--duration", "600", "-q"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Let it draw for a while (the temporary video exists from the start), then Ctrl-C.
    let t0 = std::time::Instant::now();
    while t0.elapsed().as_millis() < 1500 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let out = interrupt(child);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("frames drawn so far"), "{err}");
    let bytes = std::fs::read(&mp4).expect("the video of the frames so far");
    assert_eq!(&bytes[4..8], b"ftyp", "a whole MP4 file");
    let left = temp_files(&d);
    assert!(left.is_empty(), "{left:?}");
}
