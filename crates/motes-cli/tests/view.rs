//! `motes view` in a real window under Xvfb (software OpenGL): it opens on a built-in scene,
//! runs frames, takes a screenshot, and the particles are in it (issue 7). CI installs Xvfb
//! and sets MOTES_REQUIRE_XVFB, so there the test cannot skip.

use std::process::Command;

fn have(program: &str) -> bool {
    Command::new("sh").args(["-c", &format!("command -v {program}")]).output().is_ok_and(|o| o.status.success())
}

fn view(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x720x24", env!("CARGO_BIN_EXE_motes"), "view"])
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn issue_7_the_window_opens_under_xvfb_and_shows_the_particles() {
    if !have("xvfb-run") {
        assert!(std::env::var_os("MOTES_REQUIRE_XVFB").is_none(), "CI installs Xvfb; xvfb-run is missing");
        eprintln!("skipped: xvfb-run not installed (apt install xvfb)");
        return;
    }
    let dir = std::env::temp_dir().join(format!("motes-view-smoke-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("box.png");
    let out = view(
        &dir,
        &["box", "--frames", "12", "--size", "1024x720", "--screenshot", shot.to_str().unwrap(), "--report"],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("frames/s") && stdout.contains("% of the frame"), "{stdout}");
    let (w, h, rgba) = motes_render::decode_png(&std::fs::read(&shot).unwrap()).unwrap();
    assert!(w >= 1000 && h >= 700, "{w}×{h}");
    // The box's particles are light blue (#7fb2ff ± 0.3) on a near-black background: count
    // such pixels in the middle of the viewport, right of the editor and above the plots.
    let mut blue = 0;
    for y in h / 8..h / 2 {
        for x in w / 2..w * 7 / 8 {
            let i = 4 * (y * w + x) as usize;
            let (r, g, b) = (rgba[i] as i32, rgba[i + 1] as i32, rgba[i + 2] as i32);
            if b > 150 && b > r + 30 && g > 60 {
                blue += 1;
            }
        }
    }
    assert!(blue > 300, "only {blue} particle-coloured pixels in the viewport");
    let leftovers: Vec<_> =
        std::fs::read_dir(&dir).unwrap().filter_map(Result::ok).filter(|e| e.file_name() != "box.png").collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn issue_7_a_bad_scene_is_reported_before_any_window_opens() {
    let out = Command::new(env!("CARGO_BIN_EXE_motes")).args(["view", "no-such-scene"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("built-in scenes are"));
}
