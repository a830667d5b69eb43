//! `cargo run --release -p motes-fuzz -- [SECONDS] [SEED]`: fuzzes the scene loader and the
//! checkpoint reader for SECONDS (default 60), an input slower than 10 s counting as a hang,
//! prints the inputs tried and their rate, and
//! writes each finding to `fuzz-findings/NNN.toml` with its outcome on the first line (make it
//! a case in `tests/bad-scenes/` once fixed). Exit code 1 when anything was found.

use std::time::{Duration, Instant};

fn main() {
    let mut args = std::env::args().skip(1);
    let secs: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(60.0);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let t = Instant::now();
    // The input being tried is in fuzz-current.toml: if the process is killed (out of memory),
    // that is the input that did it.
    let (tried, findings) =
        motes_fuzz::run_with(seed, u64::MAX, Duration::from_secs_f64(secs), Duration::from_secs(10), |input| {
            let _ = std::fs::write("fuzz-current.toml", input);
        });
    let _ = std::fs::remove_file("fuzz-current.toml");
    let took = t.elapsed().as_secs_f64();
    println!(
        "{tried} inputs in {took:.1} s ({:.0} inputs/s), seed {seed}: {} findings",
        tried as f64 / took,
        findings.len()
    );
    if !findings.is_empty() {
        let _ = std::fs::create_dir_all("fuzz-findings");
        for (k, (input, outcome)) in findings.iter().enumerate() {
            let path = format!("fuzz-findings/{k:03}.toml");
            let _ = std::fs::write(&path, format!("# {outcome:?}\n{input}"));
            println!("{path}: {outcome:?}");
        }
        std::process::exit(1);
    }
}
