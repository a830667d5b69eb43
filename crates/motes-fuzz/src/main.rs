//! `scripts/fuzz [SECONDS] [SEED]` (or `cargo run --profile fuzz -p motes-fuzz -- …`): fuzzes
//! the scene loader and the checkpoint reader for SECONDS (default 60), an input slower than
//! 10 s counting as a finding, prints the inputs tried and their rate, and writes each finding to `fuzz-findings/NNN.toml` with its outcome on the first line (make it
//! a case in `tests/bad-scenes/` once fixed). Exit code 1 when anything was found, 2 for a
//! hang (an input still running after a minute, kept as `fuzz-findings/hang.toml`).

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// An input running longer than this is a hang: the watchdog keeps it and ends the run.
const HANG: Duration = Duration::from_secs(60);

fn main() {
    let mut args = std::env::args().skip(1);
    let secs: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(60.0);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let t = Instant::now();
    // The input being tried is in fuzz-current.toml: if the process is killed (out of memory),
    // that is the input that did it. A watchdog prints progress every minute and ends a run
    // whose input has not finished within HANG, keeping that input as a finding.
    let (started, count) = (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
    let t0 = Instant::now();
    {
        let (started, count) = (started.clone(), count.clone());
        std::thread::spawn(move || {
            let mut last_report = 0;
            loop {
                std::thread::sleep(Duration::from_secs(1));
                let now = t0.elapsed().as_millis() as u64;
                let n = count.load(Ordering::Relaxed);
                if now / 60_000 > last_report {
                    last_report = now / 60_000;
                    println!("{n} inputs in {:.0} s ({:.0} inputs/s)", now as f64 / 1e3, n as f64 / (now as f64 / 1e3));
                }
                if now.saturating_sub(started.load(Ordering::Relaxed)) > HANG.as_millis() as u64 {
                    let _ = std::fs::create_dir_all("fuzz-findings");
                    let _ = std::fs::copy("fuzz-current.toml", "fuzz-findings/hang.toml");
                    println!("after {n} inputs: an input ran past {HANG:?}: fuzz-findings/hang.toml");
                    std::process::exit(2);
                }
            }
        });
    }
    let (tried, findings) =
        motes_fuzz::run_with(seed, u64::MAX, Duration::from_secs_f64(secs), Duration::from_secs(10), |input| {
            let _ = std::fs::write("fuzz-current.toml", input);
            started.store(t0.elapsed().as_millis() as u64, Ordering::Relaxed);
            count.fetch_add(1, Ordering::Relaxed);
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
