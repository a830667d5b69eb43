//! The renderer's looks through the binary (issue 16): a scene file's `motion_blur`, `light`,
//! `soft` and `flipbook` change what `motes render` writes, the way each should.

mod common;
use common::{motes, temp_dir};

const BASE: &str = "[simulation]\ndt = 0.01\nduration = 5\n\n[[emitter]]\nbursts = [{ count = 1 }]\ndirection = [1, 0, 0]\nspeed = SPEED\nlifetime = 5\nsize = 0.8\n\n[render]\nwidth = 96\nheight = 64\nbackground = \"#000000\"\nblend = \"additive\"\ncamera = { eye = [0, 0, 5], target = [0, 0, 0], ortho_height = 4 }\n";

/// The red channel of `motes render` of BASE (with `speed` and `extra` [render] keys) at `time`.
fn frame(name: &str, speed: f32, extra: &str, time: &str) -> Vec<u8> {
    let d = temp_dir(&format!("looks-{name}"));
    let scene = d.join("s.toml");
    std::fs::write(&scene, format!("{}{extra}\n", BASE.replace("SPEED", &speed.to_string()))).unwrap();
    let png = d.join("f.png");
    let out = motes(&["render", scene.to_str().unwrap(), "--out", png.to_str().unwrap(), "--time", time, "-q"]);
    assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
    let mut rd = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap())).read_info().unwrap();
    let mut buf = vec![0; rd.output_buffer_size().unwrap()];
    let info = rd.next_frame(&mut buf).unwrap();
    buf[..info.buffer_size()].chunks(4).map(|p| p[0]).collect()
}

fn lit_columns(img: &[u8]) -> usize {
    (0..96).filter(|&x| (0..64).any(|y| img[y * 96 + x] > 8)).count()
}

#[test]
fn issue_16_motion_blur_and_light_from_a_scene_file() {
    // 8 m/s for 0.1 s of shutter: a streak 0.8 m (19 px) longer than the dot.
    let (sharp, blurred) = (frame("sharp", 8.0, "", "0.2"), frame("blur", 8.0, "motion_blur = 0.1", "0.2"));
    assert!(lit_columns(&blurred) >= lit_columns(&sharp) + 12, "{} {}", lit_columns(&sharp), lit_columns(&blurred));
    // Light from +x: the particle's right half is brighter than its left (in sRGB bytes), where
    // the unlit particle is symmetric.
    let halves = |img: &[u8]| -> (u32, u32) {
        let sum = |cols: std::ops::Range<usize>| -> u32 {
            (0..64).flat_map(|y| cols.clone().map(move |x| u32::from(img[y * 96 + x]))).sum()
        };
        (sum(0..48), sum(48..96))
    };
    let (l0, r0) = halves(&frame("unlit", 0.0, "", "1"));
    assert!(l0.abs_diff(r0) * 10 < r0, "unlit: {l0} {r0}");
    let (l, r) = halves(&frame("lit", 0.0, "light = { direction = [1, 0, 0.3], ambient = 0.1 }", "1"));
    assert!(2 * r > 3 * l, "lit: {l} {r}");
}

#[test]
fn issue_16_a_built_in_flipbook_changes_frames_with_age() {
    let sheet = "style = \"sprites\"\ntexture = \"builtin:smoke-sheet\"";
    let (young, old) = (frame("young", 0.0, sheet, "0.1"), frame("old", 0.0, sheet, "4.5"));
    let differ = young.iter().zip(&old).filter(|(a, b)| a.abs_diff(**b) > 4).count();
    assert!(differ > 100, "{differ} pixels differ between ages");
    // Without the sheet's layout the whole sheet would be drawn on the sprite: the young frame
    // is one puff, so the image's corners are dark.
    assert!(young[0] < 8 && young[95] < 8);
}

#[test]
fn issue_16_soft_particles_fade_into_a_prop_from_a_scene_file() {
    // A large sphere just behind the particle: with a soft depth of 2 m the particle fades into
    // it; with none it is drawn whole in front.
    let prop = "\n[[prop]]\nmesh = { sphere = { radius = 3 } }\nposition = [0, 0, -3.3]\ncolor = \"#000000\"";
    let total = |img: &[u8]| img.iter().map(|&v| u32::from(v)).sum::<u32>();
    let hard = total(&frame("hard", 0.0, prop, "1"));
    let soft = total(&frame("soft", 0.0, &format!("soft = 2{prop}"), "1"));
    assert!(hard > 1000 && soft * 10 < hard * 7, "hard {hard}, soft {soft}");
}

/// `style = "ribbons"` from a scene file: a particle flying at 8 m/s with a 30-step history
/// draws a strip behind it (2.4 m, 38 px at 16 px/m), where round splats draw only the particle.
#[test]
fn issue_16_ribbons_from_a_scene_file_draw_a_strip_through_the_history() {
    let base = BASE
        .replace("[simulation]\ndt = 0.01", "[simulation]\ndt = 0.01\ntrail = 30")
        .replace("size = 0.8", "size = 0.3");
    let d = temp_dir("looks-ribbon");
    let draw = |name: &str, extra: &str| {
        let scene = d.join(format!("{name}.toml"));
        std::fs::write(&scene, format!("{}{extra}\n", base.replace("SPEED", "8"))).unwrap();
        let png = d.join(format!("{name}.png"));
        let out = motes(&["render", scene.to_str().unwrap(), "--out", png.to_str().unwrap(), "--time", "0.3", "-q"]);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let mut rd =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap())).read_info().unwrap();
        let mut buf = vec![0; rd.output_buffer_size().unwrap()];
        let info = rd.next_frame(&mut buf).unwrap();
        buf[..info.buffer_size()].chunks(4).map(|p| p[0]).collect::<Vec<u8>>()
    };
    let (dot, ribbon) = (draw("dot", ""), draw("ribbon", "style = \"ribbons\"\ntaper = 0.3"));
    assert!(lit_columns(&ribbon) >= lit_columns(&dot) + 28, "{} {}", lit_columns(&dot), lit_columns(&ribbon));
    // It tapers: more rows lit near the head than near the tail.
    let rows = |img: &[u8], x: usize| (0..64).filter(|&y| img[y * 96 + x] > 8).count();
    let lit: Vec<usize> = (0..96).filter(|&x| rows(&ribbon, x) > 0).collect();
    let (tail, head) = (lit[2], lit[lit.len() - 4]);
    assert!(rows(&ribbon, head) > rows(&ribbon, tail), "head {} tail {}", rows(&ribbon, head), rows(&ribbon, tail));
}

/// `style = "volume"` from a scene file: the particle glows through its centre as an additive
/// splat of the same alpha does (colour light, no absorption), over a footprint as wide.
#[test]
fn issue_16_a_volume_from_a_scene_file_glows_like_its_particle() {
    let splat = frame("vol-splat", 0.0, "", "1");
    let vol = frame("vol", 0.0, "style = \"volume\"\nvolume = { absorption = 0, resolution = 64 }", "1");
    let centre = 32 * 96 + 48;
    assert!(vol[centre] > 200 && splat[centre] > 200, "{} {}", vol[centre], splat[centre]);
    let (a, b) = (lit_columns(&splat) as i32, lit_columns(&vol) as i32);
    assert!((a - b).abs() <= 3, "splat {a} columns, volume {b}");
}

/// The built-in fire is drawn as a black-body volume: hot yellow-orange glow low in the frame,
/// and above it cooler, redder light fading into smoke.
#[test]
fn issue_16_the_builtin_fire_is_a_black_body_volume() {
    let d = temp_dir("looks-fire");
    let png = d.join("fire.png");
    let out = motes(&["render", "fire", "--out", png.to_str().unwrap(), "--time", "4", "--size", "160x90", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut rd = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap())).read_info().unwrap();
    let mut buf = vec![0; rd.output_buffer_size().unwrap()];
    let info = rd.next_frame(&mut buf).unwrap();
    let px: Vec<&[u8]> = buf[..info.buffer_size()].chunks(4).collect();
    let hot = |p: &[u8]| p[0] > 230 && p[1] > 150 && p[1] > p[2] + 60;
    let lowest_hot = (0..90).rev().find(|&y| (0..160).any(|x| hot(px[y * 160 + x]))).expect("a hot glow");
    let highest_hot = (0..90).find(|&y| (0..160).any(|x| hot(px[y * 160 + x]))).unwrap();
    assert!(lowest_hot > 55, "the glow is low: rows {highest_hot}..{lowest_hot}");
    // Above the glow: lit pixels that are red, not yellow (cooler), within the fire's columns.
    let cool = (0..highest_hot).flat_map(|y| (0..160).map(move |x| (x, y))).filter(|&(x, y)| {
        let p = px[y * 160 + x];
        p[0] > 40 && p[0] > p[1] + 20
    });
    assert!(cool.count() > 20, "cooler light above the glow");
}

/// `transmit` from a scene file: an opaque black particle over a white background shows the
/// transmit colour, red with half the green (the hex is sRGB: "#ffbc00" is 1, 0.5, 0 linear).
#[test]
fn issue_16_coloured_transparency_from_a_scene_file() {
    let d = temp_dir("looks-transmit");
    let scene = d.join("s.toml");
    std::fs::write(
        &scene,
        "[simulation]\ndt = 0.01\nduration = 1\n\n[[emitter]]\nbursts = [{ count = 1 }]\nspeed = 0\nlifetime = 5\nsize = 2\ncolor = \"#000000\"\n\n[render]\nwidth = 32\nheight = 32\nbackground = \"#ffffff\"\nfalloff = \"hard\"\ntransmit = \"#ffbc00\"\ncamera = { eye = [0, 0, 5], target = [0, 0, 0], ortho_height = 4 }\n",
    )
    .unwrap();
    let png = d.join("f.png");
    let out = motes(&["render", scene.to_str().unwrap(), "--out", png.to_str().unwrap(), "--time", "0.5", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut rd = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap())).read_info().unwrap();
    let mut buf = vec![0; rd.output_buffer_size().unwrap()];
    rd.next_frame(&mut buf).unwrap();
    let c = &buf[(16 * 32 + 16) * 4..(16 * 32 + 16) * 4 + 3];
    // Linear 0.5 is sRGB 188.
    assert!(c[0] > 250 && (c[1] as i32 - 188).abs() <= 3 && c[2] < 5, "{c:?}");
    let corner = &buf[0..3];
    assert!(corner.iter().all(|&v| v > 250), "{corner:?}");
}
