//! Atomic file writes: a temporary name in the same folder, flushed, then renamed.

use std::io::Write;
use std::path::Path;

/// The temporary name beside `path` that an atomic write goes to first: `.NAME.tmp-PID` in the
/// same folder (so the final rename stays on one file system).
pub fn temp_path(path: &Path) -> std::io::Result<std::path::PathBuf> {
    let name = path.file_name().ok_or_else(|| std::io::Error::other("the output path has no file name"))?;
    Ok(path.with_file_name(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id())))
}

/// Writes `bytes` to `path` so that `path` either keeps its old contents or has all the new
/// ones, never a part: the data goes to `path.tmp-PID` first and is renamed over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temp_path(path)?;
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
