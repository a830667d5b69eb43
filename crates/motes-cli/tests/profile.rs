//! Issue 24's reports through the binary: `--profile` (`motes run` prints the time of each stage
//! of the step, `motes render` the frame's phases as well), `motes bench`, and the bytes per
//! particle `motes info` gives.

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
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .find(|l| l.starts_with("memory for the capacity"))
            .unwrap()
            .to_string()
    };
    let bytes = |l: &str| -> u64 {
        let at = l.find(" bytes a particle").unwrap();
        l[..at].rsplit(' ').next().unwrap().parse().unwrap()
    };
    let (plain, trailed) = (line("fountain"), line("fireworks"));
    assert!(plain.contains("4,000 particles ×"), "{plain}");
    assert!(trailed.contains("trail included") && bytes(&trailed) > bytes(&plain), "{plain} / {trailed}");
}

/// `motes bench SCENE...` times each scene and prints a row of figures under the machine's
/// description; a bad --seconds is a usage error.
#[test]
fn issue_24_bench_prints_a_table_of_scenes_under_the_machine() {
    let out = motes(&["bench", "fountain", "parabolas", "--seconds", "0.2", "--size", "96x64"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("machine: ") && lines[0].contains("SIMD"), "{text}");
    assert!(lines[1].contains("particle-steps/s") && lines[1].contains("fps"), "{text}");
    for (line, scene) in lines[2..].iter().zip(["fountain", "parabolas"]) {
        let cols: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cols[0], scene, "{text}");
        let numbers: Vec<f64> = cols[1..].iter().map(|c| c.parse().unwrap()).collect();
        assert!(numbers.len() == 5 && numbers.iter().all(|v| v.is_finite() && *v > 0.0), "{line}");
    }
    let bad = motes(&["bench", "fountain", "--seconds", "-1"]);
    assert_eq!(bad.status.code(), Some(2), "{}", String::from_utf8_lossy(&bad.stderr));
}
