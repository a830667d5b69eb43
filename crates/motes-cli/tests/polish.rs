//! The command line's polish (issue 23): completions and manual pages, help that lists every
//! command, "did you mean" for scene names, `motes info` in words for every built-in scene, the
//! default still, and a GIF that keeps its frames when interrupted.

use std::process::Command;

mod common;
use common::{interrupt, motes, temp_dir, temp_files};

const COMMANDS: [&str; 10] =
    ["run", "validate", "export", "render", "scenes", "bench", "view", "info", "completions", "man"];

#[test]
fn issue_23_help_lists_every_command_and_says_what_motes_is() {
    let out = motes(&["--help"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    let about = text.lines().next().unwrap();
    for word in ["run", "render", "view", "export"] {
        assert!(about.contains(word), "the first line forgets {word}: {about}");
    }
    for c in COMMANDS {
        assert!(text.lines().any(|l| l.trim_start().starts_with(&format!("{c} "))), "help forgets {c}:\n{text}");
    }
}

#[test]
fn issue_23_completions_and_man_pages() {
    for shell in ["bash", "zsh", "fish"] {
        let out = motes(&["completions", shell]);
        let script = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{shell}");
        for c in ["render", "export", "checkpoint-every"] {
            assert!(script.contains(c), "{shell} completion lacks {c}");
        }
    }
    let out = motes(&["man"]);
    let page = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(page.contains(".TH motes"), "{page}");
    let d = temp_dir("man");
    let out = motes(&["man", "--out", d.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for c in COMMANDS {
        let name = format!("motes-{c}.1");
        let page = std::fs::read_to_string(d.join(&name)).unwrap_or_else(|_| panic!("{name} missing"));
        assert!(page.contains(&format!(".TH motes-{c}")), "{name}");
    }
    assert!(std::fs::read_to_string(d.join("motes.1")).unwrap().contains(".TH motes"));
}

#[test]
fn issue_23_a_misspelt_scene_name_gets_did_you_mean() {
    let out = motes(&["run", "fountian"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("did you mean the built-in scene `fountain`"), "{err}");
    assert!(!err.contains("waterfall"), "not the whole list when one name is near: {err}");
}

#[test]
fn issue_23_info_describes_every_builtin_scene_in_words() {
    let list = motes(&["scenes"]);
    for line in String::from_utf8_lossy(&list.stdout).lines() {
        let name = line.split_whitespace().next().unwrap();
        let out = motes(&["info", name]);
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        // Plain words: no Rust debug text.
        for debug in ["Some(", " { ", "::", "Vec3(", "Curve", "Constant("] {
            assert!(!text.contains(debug), "{name}: `{debug}` in\n{text}");
        }
        assert!(text.contains("expected alive: about"), "{name}:\n{text}");
        let scene = motes_scene::load(name).unwrap();
        let sys = &scene.system;
        let count = |prefix: &str| text.lines().filter(|l| l.starts_with(prefix)).count();
        assert_eq!(count("emitter "), sys.emitters.len(), "{name}");
        assert_eq!(count("force: "), sys.forces.len(), "{name}");
        assert_eq!(count("collider: "), sys.colliders.len(), "{name}");
        assert_eq!(count("kill rule: "), sys.kill_rules.len(), "{name}");
        assert_eq!(count("sub-emitter: "), sys.sub_emitters.len(), "{name}");
        assert_eq!(count("fire "), sys.fires.len(), "{name}");
        assert_eq!(count("interaction: "), sys.interactions.len(), "{name}");
    }
    // The fireworks' estimate is near its peak of about 1,200, not "≈ 15".
    let out = motes(&["info", "fireworks"]);
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find(|l| l.starts_with("expected alive")).unwrap();
    let n: f64 = line.split("about ").nth(1).unwrap().split(' ').next().unwrap().replace(',', "").parse().unwrap();
    assert!((600.0..2400.0).contains(&n), "{line}");
}

/// Non-background pixels of a PNG (the background is near black).
fn lit_pixels(path: &std::path::Path) -> usize {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut rd = dec.read_info().unwrap();
    let mut buf = vec![0; rd.output_buffer_size().unwrap()];
    let info = rd.next_frame(&mut buf).unwrap();
    buf[..info.buffer_size()].chunks(4).filter(|p| p[0] > 40 || p[1] > 40 || p[2] > 40).count()
}

#[test]
fn issue_23_the_default_still_is_the_frame_with_the_most_light() {
    let d = temp_dir("still");
    // One burst at t = 1 s that is gone by t = 1.5 s; the run lasts 3 s.
    let scene = d.join("flash.toml");
    let base = "[simulation]\ndt = 0.01\nduration = 3\n\n[[emitter]]\nbursts = [{ time = 1, count = 400 }]\nshape = { sphere = { radius = 1 } }\nspeed = 0\nlifetime = 0.4\nsize = 0.1\n\n[render]\nwidth = 96\nheight = 64\ncamera = { eye = [0, 0, 6], target = [0, 0, 0] }\n";
    std::fs::write(&scene, base).unwrap();
    let s = scene.to_str().unwrap();
    let (by_default, last) = (d.join("default.png"), d.join("last.png"));
    for (out, extra) in [(&by_default, vec![]), (&last, vec!["--time", "3"])] {
        let mut args = vec!["render", s, "--out", out.to_str().unwrap(), "-q"];
        args.extend(extra);
        let o = motes(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert_eq!(lit_pixels(&last), 0, "the last frame is empty");
    assert!(lit_pixels(&by_default) > 200, "the default still shows the burst");
    // `[render] still = T` picks the time.
    std::fs::write(&scene, format!("{base}still = 3\n")).unwrap();
    let chosen = d.join("chosen.png");
    let o = motes(&["render", s, "--out", chosen.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&chosen).unwrap(), std::fs::read(&last).unwrap());
}

#[test]
fn issue_23_an_interrupted_gif_keeps_the_frames_drawn_so_far() {
    let d = temp_dir("gif-interrupt");
    let gif = d.join("out.gif");
    let child = Command::new(env!("CARGO_BIN_EXE_motes"))
        .args(["render", "fountain", "--out", gif.to_str().unwrap(), "--size", "64x36", "--duration", "600", "-q"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until the temporary GIF has some frames, then Ctrl-C.
    let t0 = std::time::Instant::now();
    let grown = || {
        std::fs::read_dir(&d).unwrap().any(|e| {
            let e = e.unwrap();
            e.file_name().to_string_lossy().starts_with(".out.gif.tmp") && e.metadata().unwrap().len() > 20_000
        })
    };
    while !grown() && t0.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let out = interrupt(child);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(err.contains("frames drawn so far"), "{err}");
    let mut dec = gif::DecodeOptions::new();
    dec.set_color_output(gif::ColorOutput::RGBA);
    let mut rd = dec.read_info(std::fs::File::open(&gif).unwrap()).unwrap();
    let mut frames = 0;
    while rd.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert!(frames >= 2, "{frames} frames");
    let left = temp_files(&d);
    assert!(left.is_empty(), "{left:?}");
}
