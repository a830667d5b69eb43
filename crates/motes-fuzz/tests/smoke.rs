//! A bounded fuzz run in the test suite (issue 15): mutated scenes and damaged checkpoints for
//! about twenty seconds, no panic and no input slower than the bound. `scripts/fuzz` runs it
//! for longer, in release.

use std::time::Duration;

#[test]
fn issue_15_fuzzed_scenes_and_checkpoints_never_panic_or_hang() {
    let (tried, findings) = motes_fuzz::run(7, 100_000, Duration::from_secs(20), Duration::from_secs(20));
    assert!(tried >= 200, "only {tried} inputs in the time");
    let shown: Vec<String> =
        findings.iter().take(3).map(|(input, out)| format!("{out:?} on:\n{input}\n----")).collect();
    assert!(findings.is_empty(), "{} findings in {tried} inputs; the first:\n{}", findings.len(), shown.join("\n"));
}
