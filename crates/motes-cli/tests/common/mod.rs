//! What the binary's tests share: running `motes`, and a fresh folder per test.

use std::path::PathBuf;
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
