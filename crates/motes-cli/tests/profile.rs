//! `--profile` through the binary (issue 24): `motes run` prints the time of each stage of the
//! step, and `motes render` the frame's phases as well, in tables a person reads.

mod common;
use common::{motes, temp_dir};

#[test]
fn issue_24_run_profile_prints_the_steps_stages() {
    let out = motes(&["run", "fountain", "--profile", "-q", "--duration", "0.5"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("profile: ") && text.contains("ms a step"), "{text}");
    for stage in ["emit", "forces, integrate, collide", "kill expired"] {
        assert!(text.lines().any(|l| l.trim_start().starts_with(stage)), "no {stage}: {text}");
    }
    // Shares add up to about 100 %.
    let shares: f64 = text
        .lines()
        .filter_map(|l| l.split_whitespace().find(|w| w.ends_with('%')))
        .filter_map(|w| w.trim_end_matches('%').parse::<f64>().ok())
        .sum();
    assert!((95.0..=100.5).contains(&shares), "{shares} %: {text}");
}

#[test]
fn issue_24_render_profile_prints_the_frames_phases() {
    let d = temp_dir("profile-render");
    let gif = d.join("f.gif");
    let out = motes(&[
        "render",
        "fire",
        "--out",
        gif.to_str().unwrap(),
        "--frames",
        "4",
        "--size",
        "160x90",
        "--profile",
        "-q",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("render profile: 4 frames"), "{text}");
    for phase in ["simulate", "volume (splat, march)", "tone map, encode, write"] {
        assert!(text.contains(phase), "no {phase}: {text}");
    }
    assert!(text.lines().any(|l| l.trim_start().starts_with("fire")), "the step's fire stage: {text}");
}

/// `motes info` says the bytes each particle takes (issue 24's memory report): the columns
/// alone, then more with a trail, the total the capacity times it.
#[test]
fn issue_24_info_reports_bytes_per_particle() {
    let line = |scene: &str| {
        let out = motes(&["info", scene]);
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stdout).lines().find(|l| l.starts_with("memory for the capacity")).unwrap().to_string()
    };
    let bytes = |l: &str| -> u64 {
        let at = l.find(" bytes a particle").unwrap();
        l[..at].rsplit(' ').next().unwrap().parse().unwrap()
    };
    let (plain, trailed) = (line("fountain"), line("fireworks"));
    assert!(plain.contains("4,000 particles ×"), "{plain}");
    assert!(trailed.contains("trail included") && bytes(&trailed) > bytes(&plain), "{plain} / {trailed}");
}
