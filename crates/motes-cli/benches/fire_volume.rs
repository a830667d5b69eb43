//! Issue 16's volume speed check: the built-in fire, simulated to full flame, drawn at
//! 1280×720 as the black-body volume it is (splat, march) and, on the same particles in the same
//! run, as the round splats it was drawn as before (the baseline). Prints ms per frame, frames
//! per second and the phases (target: the volume at 2 frames/s or more).
//!
//! `cargo bench -p motes-cli --bench fire_volume`

use motes_render::{Camera, RenderSettings, Renderer, Style, ToneMap, Volume, VolumeLight};
use std::time::Instant;

fn main() {
    let text = motes_scene::builtin("fire").expect("built-in");
    let mut scene = motes_scene::load_str("bench:fire", text, None).expect("scene loads");
    while scene.system.time() < 4.0 {
        scene.system.step().expect("no blow-up");
    }
    let r = &scene.render;
    let camera = Camera { eye: r.eye, target: r.target, up: r.up, ..Default::default() };
    let (hot, cold, smoke) = r.volume.blackbody.expect("the fire is a black-body volume");
    let volume = RenderSettings {
        width: 1280,
        height: 720,
        background: r.background,
        style: Style::Volume,
        size_scale: r.size_scale,
        tone: ToneMap::Filmic { exposure: r.exposure },
        volume: Volume {
            resolution: r.volume.resolution,
            absorption: r.volume.absorption,
            emission: r.volume.emission,
            light: VolumeLight::Blackbody { hot, cold, smoke },
            step: r.volume.step,
            transmit: r.volume.transmit,
        },
        ..Default::default()
    };
    let splats = RenderSettings { style: Style::Splat, size_scale: 1.0, ..volume.clone() };
    let alive = scene.system.particles().len();
    let frames = 12;
    let mut renderer = Renderer::default();
    let mut time = |s: &RenderSettings| {
        let _ = renderer.draw(scene.system.particles(), &camera, 4.0, s);
        let (mut best, mut phases) = (f64::INFINITY, motes_render::Timings::default());
        for _ in 0..frames {
            let t = Instant::now();
            let tm = renderer.draw(scene.system.particles(), &camera, 4.0, s);
            let secs = t.elapsed().as_secs_f64();
            if secs < best {
                (best, phases) = (secs, tm);
            }
        }
        (best, phases)
    };
    let (v, vt) = time(&volume);
    let (b, _) = time(&splats);
    println!(
        "fire, {alive} fire particles at 1280x720 (best of {frames}): volume {:.1} ms/frame ({:.1} frames/s, target 2; {}³ grid), splats {:.1} ms/frame; volume / splats {:.2}",
        1e3 * v,
        1.0 / v,
        r.volume.resolution,
        1e3 * b,
        v / b
    );
    println!(
        "  volume phases, ms: project {:.1}, bin {:.1}, blend {:.1}, volume (splat + march) {:.1}",
        1e3 * vt.project,
        1e3 * vt.bin,
        1e3 * vt.blend,
        1e3 * vt.volume
    );
}
