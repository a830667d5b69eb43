//! The `motes` binary end to end: built-in scenes, exit codes, exports read back by other
//! readers, initial state from CSV.

use std::path::Path;
use std::process::Command;

mod common;
use common::{motes, temp_dir};

#[test]
fn issue_3_builtin_scenes_run_and_summarise_each_frame() {
    for name in ["fountain", "box", "snow", "lorentz", "vortex"] {
        let out = motes(&["run", name, "--duration", "0.2", "--fps", "10"]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        // Header, two frame lines, the throughput line.
        let lines: Vec<&str> = stdout.lines().collect();
        assert_eq!(lines.len(), 4, "{name}: {stdout}");
        assert!(lines[0].contains("alive") && lines[0].contains("kinetic"));
        assert!(lines[3].contains("particle-steps/s"));
    }
    let list = motes(&["scenes"]);
    assert!(String::from_utf8_lossy(&list.stdout).lines().count() >= 5);
}

#[test]
fn issue_3_exit_codes() {
    assert_eq!(motes(&["run", "no-such-scene"]).status.code(), Some(2));
    assert_eq!(motes(&["run", "fountain", "--duration", "-1"]).status.code(), Some(2));
    assert_eq!(motes(&["validate", "box"]).status.code(), Some(0));
    assert_eq!(motes(&["info", "fountain"]).status.code(), Some(0));
    // A blow-up while running is a failure, exit code 1, with the likely cause.
    let d = temp_dir("blowup");
    let scene = d.join("stiff.toml");
    std::fs::write(
        &scene,
        "[simulation]\ndt = 0.5\nintegrator = \"euler\"\nduration = 400\n\n[[emitter]]\nbursts = [{ count = 1 }]\nlifetime = inf\n\n[[force]]\nlinear_drag = 50\n",
    )
    .unwrap();
    let out = motes(&["run", scene.to_str().unwrap(), "-q"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("stability limit"));
}

#[test]
fn issue_3_initial_state_from_csv_reproduces_the_same_run_as_code() {
    use motes::prelude::*;
    let d = temp_dir("initial");
    let mut csv = String::from("x,y,z,vx,vy,vz,mass\n");
    for i in 0..50 {
        let f = i as f32;
        csv.push_str(&format!(
            "{},{},{},{},{},{},{}\n",
            f * 0.1,
            1.0 + f * 0.01,
            -f * 0.05,
            1.0 - f * 0.02,
            2.0,
            0.5,
            1.0 + f * 0.01
        ));
    }
    std::fs::write(d.join("start.csv"), &csv).unwrap();
    std::fs::write(
        d.join("scene.toml"),
        "[simulation]\ndt = 0.01\n\n[initial]\nfile = \"start.csv\"\n\n[[force]]\ngravity = [0, -9.81, 0]\n\n[[collider]]\nplane = { normal = [0, 1, 0], resilience = 0.5 }\n",
    )
    .unwrap();
    let mut from_file = motes_scene::load_file(&d.join("scene.toml")).unwrap().system;
    let mut by_hand = ParticleSystem::new(Settings { dt: 0.01, capacity: 100_000, ..Default::default() });
    by_hand.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
    by_hand.colliders.push(Collider {
        resilience: 0.5,
        ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
    });
    for i in 0..50 {
        let f = i as f32;
        by_hand.add_particle(NewParticle {
            position: Vec3::new(f * 0.1, 1.0 + f * 0.01, -f * 0.05),
            velocity: Vec3::new(1.0 - f * 0.02, 2.0, 0.5),
            mass: 1.0 + f * 0.01,
            ..Default::default()
        });
    }
    for _ in 0..300 {
        from_file.step().unwrap();
        by_hand.step().unwrap();
    }
    assert_eq!(from_file.particles().positions(), by_hand.particles().positions());
    assert_eq!(from_file.particles().velocities(), by_hand.particles().velocities());
}

#[test]
fn issue_3_resumed_cli_run_is_bit_identical_to_an_uninterrupted_one() {
    let d = temp_dir("resume");
    let full = d.join("full.ckp");
    let half = d.join("half.ckp");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    // Uninterrupted: 2 s, checkpoint only at the end.
    let out =
        motes(&["run", "fountain", "--duration", "2", "-q", "--checkpoint-every", "1000", "--checkpoint", &s(&full)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // The first second, then resumed to 2 s.
    let out =
        motes(&["run", "fountain", "--duration", "1", "-q", "--checkpoint-every", "7", "--checkpoint", &s(&half)]);
    assert!(out.status.success());
    let out = motes(&[
        "run",
        "fountain",
        "--duration",
        "2",
        "-q",
        "--resume",
        &s(&half),
        "--checkpoint-every",
        "1000",
        "--checkpoint",
        &s(&half),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (a, b) = (std::fs::read(&full).unwrap(), std::fs::read(&half).unwrap());
    assert!(a.len() > 10_000);
    assert!(a == b, "the resumed run's final state differs from the uninterrupted run's");
    // A checkpoint of another scene, or a damaged one, is refused with exit code 2.
    let other = motes(&["run", "box", "--resume", &s(&full)]);
    assert_eq!(other.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&other.stderr).contains("another scene"));
    let mut damaged = a.clone();
    let mid = damaged.len() / 2;
    damaged[mid] ^= 1;
    std::fs::write(d.join("damaged.ckp"), &damaged).unwrap();
    let bad = motes(&["run", "fountain", "--resume", &s(&d.join("damaged.ckp"))]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("corrupt"));
    std::fs::write(d.join("short.ckp"), &a[..a.len() / 3]).unwrap();
    assert_eq!(motes(&["run", "fountain", "--resume", &s(&d.join("short.ckp"))]).status.code(), Some(2));
}

/// Every byte of a checkpoint matters: flipping any one of them (header included) makes
/// `--resume` refuse it (issue 15).
#[test]
fn issue_15_a_checkpoint_with_any_byte_flipped_is_refused() {
    let d = temp_dir("flip");
    let scene = d.join("tiny.toml");
    std::fs::write(&scene, "[[emitter]]\nbursts = [{ time = 0, count = 3 }]\nlifetime = 100\nspeed = 1\n").unwrap();
    let scene = scene.to_str().unwrap();
    let ckp = d.join("c.ckp");
    let out =
        motes(&["run", scene, "--steps", "3", "-q", "--checkpoint-every", "1", "--checkpoint", ckp.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let good = std::fs::read(&ckp).unwrap();
    let n = good.len();
    assert!(n < 4096, "a small checkpoint: {n} bytes");
    // Every byte in turn, headers and checksums included.
    let bad = d.join("bad.ckp");
    for i in 0..n {
        let mut b = good.clone();
        b[i] ^= 0x20;
        std::fs::write(&bad, &b).unwrap();
        let r = motes(&["run", scene, "--steps", "6", "-q", "--resume", bad.to_str().unwrap()]);
        assert_eq!(r.status.code(), Some(2), "byte {i} of {n} flipped was accepted");
    }
    let r = motes(&["run", scene, "--steps", "6", "-q", "--resume", ckp.to_str().unwrap()]);
    assert!(r.status.success(), "the undamaged checkpoint resumes: {}", String::from_utf8_lossy(&r.stderr));
    // A device is refused before a byte is read.
    let r = motes(&["run", scene, "--steps", "6", "-q", "--resume", "/dev/zero"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("not a regular file"));
}

#[test]
fn issue_3_same_scene_and_seed_same_bits_at_one_and_two_threads() {
    let d = temp_dir("threads");
    let ckp = |n: &str| d.join(format!("t{n}.ckp"));
    for n in ["1", "2"] {
        let path = ckp(n);
        let out = motes(&[
            "run",
            "vortex",
            "--duration",
            "0.5",
            "--threads",
            n,
            "-q",
            "--checkpoint-every",
            "1000",
            "--checkpoint",
            path.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    assert!(std::fs::read(ckp("1")).unwrap() == std::fs::read(ckp("2")).unwrap(), "1 and 2 threads differ");
}

#[test]
fn issue_4_render_still_sequence_and_gif() {
    let d = temp_dir("render");
    let png = d.join("fountain.png");
    let out = motes(&["render", "fountain", "-o", png.to_str().unwrap(), "--time", "1", "--size", "160x90", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (w, h, rgba) = motes_render::decode_png(&std::fs::read(&png).unwrap()).unwrap();
    assert_eq!((w, h), (160, 90));
    // Something was drawn: not every pixel is the background.
    assert!(rgba.chunks(4).any(|p| p[0] > 60 || p[1] > 60 || p[2] > 60));
    let pattern = d.join("seq/%03d.png");
    let out = motes(&["render", "box", "-o", pattern.to_str().unwrap(), "--frames", "4", "--size", "80x60", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for k in 0..4 {
        assert!(d.join(format!("seq/{k:03}.png")).exists());
    }
    let gif = d.join("vortex.gif");
    let out = motes(&["render", "vortex", "-o", gif.to_str().unwrap(), "--frames", "5", "--size", "80x60", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut dec = gif::DecodeOptions::new().read_info(std::fs::File::open(&gif).unwrap()).unwrap();
    let mut frames = 0;
    while dec.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    assert_eq!(frames, 5);
    assert!(std::fs::read_dir(&d).unwrap().all(|e| !e.unwrap().file_name().to_string_lossy().contains(".tmp-")));
}

#[test]
fn issue_4_render_mp4_through_ffmpeg_or_a_clear_error() {
    let d = temp_dir("mp4");
    let mp4 = d.join("fountain.mp4");
    let have_ffmpeg = Command::new("ffmpeg").arg("-version").output().is_ok_and(|o| o.status.success());
    if have_ffmpeg {
        let out =
            motes(&["render", "fountain", "-o", mp4.to_str().unwrap(), "--frames", "10", "--size", "96x64", "-q"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let bytes = std::fs::read(&mp4).unwrap();
        assert_eq!(&bytes[4..8], b"ftyp", "an MP4 file starts with an ftyp box");
    } else {
        assert!(std::env::var_os("MOTES_REQUIRE_FFMPEG").is_none(), "CI installs ffmpeg; it is missing");
    }
    // Without ffmpeg on the PATH: a clear error naming the Debian package and suggesting .gif.
    let out = Command::new(env!("CARGO_BIN_EXE_motes"))
        .args(["render", "fountain", "-o", mp4.to_str().unwrap(), "--frames", "2", "--size", "32x32", "-q"])
        .env("PATH", d.to_str().unwrap())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr.contains("ffmpeg") && stderr.contains(".gif"), "{stderr}");
}

#[test]
fn issue_6_fireworks_scene_bursts_each_rocket_into_its_sparks() {
    let mut scene = motes_scene::load("fireworks").unwrap();
    let names: Vec<&str> = scene.system.emitters.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(names, ["rockets", "sparks", "crackle"]);
    let (mut rockets, mut sparks) = (0, 0);
    for _ in 0..1200 {
        scene.system.step().unwrap();
        let ev = scene.system.events();
        rockets += ev.deaths.iter().filter(|d| d.tag == 0).count();
        sparks += ev.births.iter().filter(|b| b.emitter == 1).count();
    }
    assert_eq!(rockets, 15);
    assert_eq!(sparks, 15 * 120);
}

/// The classic scenes of issue 6, each checked for the property that would catch it going wrong.
#[test]
fn issue_6_classic_scenes_behave() {
    let run = |name: &str, steps: usize, mut each: Box<dyn FnMut(&motes::ParticleSystem)>| {
        let mut scene = motes_scene::load(name).unwrap();
        for _ in 0..steps {
            scene.system.step().unwrap();
            each(&scene.system);
        }
        scene.system
    };
    // Genesis: births lie on the ring whose geodesic radius grows at 1.6 m/s on the 5 m sphere.
    run(
        "genesis",
        300,
        Box::new(|s| {
            let t = s.time() as f32;
            for b in &s.events().births {
                let theta = (b.position.y / 5.0).clamp(-1.0, 1.0).acos();
                assert!((5.0 * theta - 1.6 * t).abs() < 0.05, "ring at {} m, expected {}", 5.0 * theta, 1.6 * t);
            }
        }),
    );
    // Smoke rises: after 6 s the older puffs are well above the chimney.
    let smoke = run("smoke", 600, Box::new(|_| {}));
    let p = smoke.particles();
    let now = smoke.time() as f32;
    let old: Vec<f32> = (0..p.len()).filter(|&i| p.age(i, now) > 3.0).map(|i| p.positions()[i].y).collect();
    assert!(!old.is_empty() && old.iter().sum::<f32>() / old.len() as f32 > 1.5);
    // Welding sparks bounce off the plate and never go below it.
    let hits = std::rc::Rc::new(std::cell::Cell::new(0usize));
    let counter = hits.clone();
    run(
        "sparks",
        1000,
        Box::new(move |s| {
            counter.set(counter.get() + s.events().collisions.len());
            assert!(s.particles().positions().iter().all(|x| x.y >= 0.0));
        }),
    );
    assert!(hits.get() > 1000, "sparks should bounce off the plate, {} hits", hits.get());
    // The waterfall pours over the ledge: nothing inside the ledge, water falling beyond it.
    let ledge = motes::ColliderShape::Box {
        min: motes::Vec3::new(-2.0, 0.0, -1.0),
        max: motes::Vec3::new(0.0, 2.0, 1.0),
        container: false,
    };
    let falls = run(
        "waterfall",
        750,
        Box::new(move |s| {
            assert!(s.particles().positions().iter().all(|x| ledge.signed_distance(*x) >= 0.0));
        }),
    );
    let poured = falls.particles().positions().iter().filter(|x| x.x > 0.1 && x.y < 1.5).count();
    assert!(poured > 500, "only {poured} drops fell over the edge");
    // Fire: flames sampled every step, never inside the ring of stones or under the ground,
    // warm below the smoke height and grey above it.
    let fire = run(
        "fire",
        120,
        Box::new(|s| {
            let p = s.particles();
            let smoke = s.fires[0].smoke_height;
            assert!(s.time() < 1.0 || p.len() > 5000, "{} fire particles", p.len());
            for (x, c) in p.positions().iter().zip(p.colors()) {
                assert!(s.colliders.iter().all(|k| k.shape.signed_distance(*x) >= 0.0), "fire inside a stone at {x}");
                assert!(if x.y > smoke { c.x == c.y && c.y == c.z } else { c.x > c.z });
            }
        }),
    );
    assert_eq!(fire.fire_state(0).unwrap().flames.len(), 7);
    // Rain: every drop's impact fires six splash droplets, from the ground or from the dome
    // roof (radius 1.2 about (0, 0.6, 0)) that the rain's layer meets.
    let dome = motes::Vec3::new(0.0, 0.6, 0.0);
    run(
        "rain",
        1000,
        Box::new(move |s| {
            let ev = s.events();
            let impacts = ev.collisions.iter().filter(|c| c.tag == 0).count();
            let splashes: Vec<_> = ev.births.iter().filter(|b| b.emitter == 1).collect();
            assert_eq!(splashes.len(), 6 * impacts);
            let on_a_surface = |x: motes::Vec3| x.y.abs() < 1e-4 || ((x - dome).length() - 1.2).abs() < 1e-3;
            assert!(splashes.iter().all(|b| on_a_surface(b.position)));
        }),
    );
}

#[test]
fn issue_6_clouds_carry_their_droplets() {
    let mut scene = motes_scene::load("clouds").unwrap();
    for _ in 0..500 {
        scene.system.step().unwrap();
    }
    let p = scene.system.particles();
    let index_of = |id: motes::ParticleId| p.ids().iter().position(|&x| x == id.0);
    let mut droplets = 0;
    for i in 0..p.len() {
        if p.tags()[i] != 1 {
            continue;
        }
        let parent = index_of(p.parent_of(i).expect("droplets have a cloud")).expect("clouds are immortal");
        assert_eq!(p.tags()[parent], 0);
        // Within the cloud's churn radius even though the cloud has drifted ~8 m.
        assert!((p.positions()[i] - p.positions()[parent]).length() < 2.5);
        droplets += 1;
    }
    assert!(droplets > 500, "{droplets} droplets");
}

/// Particle Dreams: the sparkles stay with their comets while the comets wander metres away, and
/// the sparkles orbit their comets (the carried vortex): the angle of each sparkle about its
/// comet's vertical axis advances, on average, in the vortex's sense.
#[test]
fn issue_6_dreams_sparkles_travel_with_and_orbit_their_comets() {
    let mut scene = motes_scene::load("dreams").unwrap();
    let mut last: std::collections::HashMap<u64, f32> = std::collections::HashMap::new();
    let (mut turned, mut samples, mut sparkles, mut far) = (0.0f64, 0usize, 0usize, 0usize);
    let comets = |s: &motes::ParticleSystem| -> std::collections::BTreeMap<u64, motes::Vec3> {
        let p = s.particles();
        (0..p.len()).filter(|&i| p.tags()[i] == 0).map(|i| (p.ids()[i], p.positions()[i])).collect()
    };
    scene.system.step().unwrap();
    let start = comets(&scene.system);
    assert_eq!(start.len(), 12);
    let mut farthest = std::collections::BTreeMap::new();
    for _ in 0..600 {
        scene.system.step().unwrap();
        let p = scene.system.particles();
        let index_of = |id: motes::ParticleId| p.ids().iter().position(|&x| x == id.0);
        let mut now = std::collections::HashMap::new();
        for i in 0..p.len() {
            if p.tags()[i] != 1 {
                continue;
            }
            let parent = index_of(p.parent_of(i).expect("sparkles have a comet")).expect("comets are immortal");
            let d = p.positions()[i] - p.positions()[parent];
            far += usize::from(d.length() > 0.6);
            let angle = d.z.atan2(d.x);
            if let Some(a) = last.get(&p.ids()[i]) {
                // Wrapped to (−π, π]; the vortex turns z towards x (rotation about +y).
                let da = (angle - a + std::f32::consts::PI).rem_euclid(std::f32::consts::TAU) - std::f32::consts::PI;
                turned += f64::from(-da);
                samples += 1;
            }
            now.insert(p.ids()[i], angle);
            sparkles += 1;
        }
        last = now;
        for (id, x) in comets(&scene.system) {
            let d = (x - start[&id]).length();
            let m = farthest.entry(id).or_insert(0.0f32);
            *m = m.max(d);
        }
    }
    assert!(sparkles > 100_000, "{sparkles} sparkle-steps");
    // A few are swept off by another comet's vortex when two comets pass close; without
    // the hierarchy they would be metres behind.
    assert!(far * 10 < sparkles, "{far} of {sparkles} sparkle-steps over 0.6 m from their comet");
    let rate = turned / samples as f64 / 0.01;
    assert!(rate > 1.0, "sparkles orbit their comets at {rate} rad/s");
    // Meanwhile the comets themselves wandered far more than the sparkles' orbit.
    let moved = farthest.values().copied().fold(f32::INFINITY, f32::min);
    assert!(moved > 1.0, "comets moved only {moved} m");
}

/// The fountain after fountain.cpp: no drop below the water inside the basin, and the pattern of
/// steps × rays is rotationally symmetric in distribution (a χ² test over the 16 rays).
#[test]
fn issue_6_fountain_stays_above_the_water_and_is_rotationally_symmetric() {
    let mut scene = motes_scene::load("fountain").unwrap();
    let rays = 16usize;
    let mut counts = vec![0usize; rays];
    for _ in 0..1500 {
        scene.system.step().unwrap();
        for x in scene.system.particles().positions() {
            let r = (x.x * x.x + x.z * x.z).sqrt();
            assert!(r > 2.4 || x.y >= 0.15 - 1e-5, "a drop below the water inside the basin at {x}");
        }
        for b in &scene.system.events().births {
            let az = b.velocity.z.atan2(b.velocity.x).rem_euclid(std::f32::consts::TAU);
            let ray = az / std::f32::consts::TAU * rays as f32;
            let nearest = ray.round();
            // Each drop leaves along one of the rays: on the outer ring (27° from the vertical)
            // the 1.5° spread moves the azimuth by at most 3.3°, a seventh of the ray spacing.
            let elevation = (b.velocity.y / b.velocity.length()).clamp(-1.0, 1.0).acos().to_degrees();
            if elevation > 22.0 {
                assert!((ray - nearest).abs() * 360.0 / rays as f32 <= 4.0, "azimuth {az} is between rays");
            }
            counts[nearest as usize % rays] += 1;
        }
    }
    let n: usize = counts.iter().sum();
    let expected = n as f64 / rays as f64;
    let chi2: f64 = counts.iter().map(|&c| (c as f64 - expected).powi(2) / expected).sum();
    assert!(n > 4000 && chi2 < 37.7, "χ² = {chi2:.1} over {n} drops: {counts:?}");
}

/// The interacting scenes of issue 5, each run briefly and checked for its physics.
#[test]
fn issue_5_interaction_scenes_behave() {
    let steps = |scene: &mut motes_scene::Scene, n: usize| {
        for _ in 0..n {
            scene.system.step().unwrap();
        }
    };
    let nearest_low = |sys: &motes::ParticleSystem| {
        let x = sys.particles().positions();
        let mut d: Vec<f32> = (0..x.len())
            .map(|i| (0..x.len()).filter(|&j| j != i).map(|j| (x[i] - x[j]).length()).fold(f32::INFINITY, f32::min))
            .collect();
        d.sort_by(f32::total_cmp);
        d[d.len() / 20]
    };
    // particles.c with repulsion: close pairs are pushed apart, compared with the same scene
    // with the interaction removed (5th percentile of nearest-neighbour distances).
    let mut plain = motes_scene::load("repulsion").unwrap();
    plain.system.interactions.clear();
    let mut repelled = motes_scene::load("repulsion").unwrap();
    steps(&mut plain, 1500);
    steps(&mut repelled, 1500);
    let (a, b) = (nearest_low(&plain.system), nearest_low(&repelled.system));
    assert!(b > 1.3 * a, "5th-percentile nearest-neighbour distance {b} with repulsion, {a} without");
    // The galaxy (fewer bodies here): momentum is nearly conserved by the tree's forces and the
    // two centres fall towards each other.
    let text = motes_scene::builtin("galaxy")
        .unwrap()
        .replace("bodies = 6000", "bodies = 600")
        .replace("bodies = 4000", "bodies = 400");
    let mut galaxy = motes_scene::load_str("galaxy-small", &text, None).unwrap();
    let momentum = |s: &motes::ParticleSystem| {
        let p = s.particles();
        p.velocities().iter().zip(p.masses()).map(|(v, m)| *v * *m).sum::<motes::Vec3>()
    };
    let heavy = |s: &motes::ParticleSystem| {
        let p = s.particles();
        let mut k: Vec<usize> = (0..p.len()).collect();
        k.sort_by(|&a, &b| p.masses()[b].total_cmp(&p.masses()[a]));
        (p.positions()[k[0]] - p.positions()[k[1]]).length()
    };
    let (p0, d0) = (momentum(&galaxy.system), heavy(&galaxy.system));
    steps(&mut galaxy, 100);
    let total_mass: f32 = galaxy.system.particles().masses().iter().sum();
    assert!(
        (momentum(&galaxy.system) - p0).length() < 0.01 * total_mass,
        "momentum {p0} → {}",
        momentum(&galaxy.system)
    );
    assert!(heavy(&galaxy.system) < d0 - 0.1, "the cores approach: {d0} → {}", heavy(&galaxy.system));
    // The rope: its pin holds, its free end swings down, its springs barely stretch.
    let mut rope = motes_scene::load("rope").unwrap();
    let pin = rope.system.particles().positions()[0];
    steps(&mut rope, 2000);
    let p = rope.system.particles();
    assert_eq!(p.positions()[0], pin);
    let length: f32 = p.positions().windows(2).map(|w| (w[1] - w[0]).length()).sum();
    assert!((length - 2.0).abs() < 0.1, "rope length {length}");
    assert!(p.positions()[39].y < pin.y - 0.5, "the free end fell to {}", p.positions()[39].y);
    // The jelly cube lands on the plane and keeps its shape.
    let mut jelly = motes_scene::load("jelly").unwrap();
    let mut touched = f32::INFINITY;
    for _ in 0..30 {
        steps(&mut jelly, 100);
        touched = touched.min(jelly.system.particles().positions().iter().map(|p| p.y).fold(f32::INFINITY, f32::min));
    }
    assert!(touched < 0.02, "it landed: lowest at {touched}");
    let x = jelly.system.particles().positions();
    assert!(x.iter().all(|p| p.y >= -1e-4), "nothing below the plane");
    let (lo, hi) =
        x.iter().fold((motes::Vec3::splat(f32::INFINITY), motes::Vec3::splat(f32::NEG_INFINITY)), |(l, h), p| {
            (l.min(*p), h.max(*p))
        });
    let extent = hi - lo;
    assert!(extent.min_element() > 0.7 && extent.max_element() < 1.3, "it keeps its shape: {extent}");
    // The LJ melt (4,000 atoms here, 32,000 in the scene): the crystal melts and its temperature falls from 1.44 to about
    // 0.7 as kinetic energy becomes potential (LAMMPS's run settles there too); the atoms stay in
    // the periodic box and the total momentum stays zero.
    let text = motes_scene::builtin("lj-melt").unwrap().replace("cells = 20", "cells = 10");
    let mut melt = motes_scene::load_str("lj-melt-small", &text, None).unwrap();
    steps(&mut melt, 300);
    let p = melt.system.particles();
    let ke: f32 = p.velocities().iter().map(|v| 0.5 * v.length_squared()).sum();
    let t = 2.0 * ke / (3.0 * (p.len() - 1) as f32);
    assert!((0.55..0.9).contains(&t), "temperature {t} after 300 steps");
    let side = (4000.0f32 / 0.8442).cbrt();
    assert!(p.positions().iter().all(|x| x.min_element() >= 0.0 && x.max_element() <= side));
    let momentum: motes::Vec3 = p.velocities().iter().copied().sum();
    assert!(momentum.length() < 0.05, "momentum {momentum}");
    // The flag: the pole holds and the cloth streams downstream.
    let mut flag = motes_scene::load("flag").unwrap();
    let pole: Vec<motes::Vec3> = flag.system.particles().positions().iter().step_by(24).copied().collect();
    steps(&mut flag, 2000);
    let x = flag.system.particles().positions();
    assert!(x.iter().step_by(24).zip(&pole).all(|(a, b)| a == b), "the pole holds");
    let mean_z = x.iter().map(|p| p.z).sum::<f32>() / x.len() as f32;
    assert!(mean_z > 0.1, "the flag streams downstream: mean z {mean_z}");
    // The curtain: implicit springs 4,000 N/m at 120 steps per second (explicit ones would
    // need ~0.7 ms steps). One second in, the rail holds, the wind has pushed the cloth
    // downstream, and the ball keeps it out (no particle inside it).
    let mut curtain = motes_scene::load("curtain").unwrap();
    let n = curtain.system.particles().len();
    let rail: Vec<motes::Vec3> = curtain.system.particles().positions()[n - 31..].to_vec();
    steps(&mut curtain, 120);
    let x = curtain.system.particles().positions();
    assert!(rail.iter().all(|r| x.contains(r)), "the rail holds");
    let furthest = x.iter().map(|p| p.z).fold(f32::MIN, f32::max);
    assert!(furthest > 0.2, "the wind pushes the curtain: furthest z {furthest}");
    let ball = motes::Vec3::new(0.1, 0.55, 0.45);
    let inside = x.iter().map(|p| 0.3 - (*p - ball).length()).fold(f32::MIN, f32::max);
    assert!(inside < 0.01, "the ball keeps the cloth out: {inside} m inside");
    assert!(inside > -0.03, "the cloth lies on the ball: its nearest particle is {} m off", -inside);
}

/// The plasma scene: Coulomb charges from the scene file make unlike ions pair up. After a
/// second and a half, a particle's nearest unlike neighbour is much closer than its nearest
/// like one (they start uniformly mixed, where the two are about equal).
#[test]
fn issue_5_plasma_ions_pair_up_with_unlike_charges() {
    let mut sys = motes_scene::load("plasma").unwrap().system;
    let ratio = |sys: &motes::ParticleSystem| {
        let p = sys.particles();
        let (x, tag) = (p.positions(), p.tags());
        let (mut unlike, mut like) = (0.0f64, 0.0f64);
        for i in 0..x.len() {
            let (mut u, mut l) = (f32::INFINITY, f32::INFINITY);
            for j in 0..x.len() {
                if i == j {
                    continue;
                }
                let d = (x[i] - x[j]).length();
                if tag[i] == tag[j] { l = l.min(d) } else { u = u.min(d) }
            }
            unlike += u as f64;
            like += l as f64;
        }
        unlike / like
    };
    sys.step().unwrap();
    let start = ratio(&sys);
    assert!((0.7..1.3).contains(&start), "mixed at the start: {start}");
    for _ in 0..750 {
        sys.step().unwrap();
    }
    let paired = ratio(&sys);
    println!("plasma: unlike/like nearest-neighbour distance {start:.2} at the start, {paired:.2} after 1.5 s");
    assert!(paired < 0.65, "unlike neighbours {paired}× as far as like ones after 1.5 s");
}

/// A run killed outright (SIGKILL: no handler runs) and resumed from its last checkpoint has the
/// same diagnostics log, row for row, as a run never stopped (issue 15): the log is published
/// with every checkpoint.
#[cfg(unix)]
#[test]
fn issue_15_the_diagnostics_log_survives_kill_9_and_resume() {
    let d = temp_dir("kill9");
    let (ckp, log, whole) = (d.join("box.ckp"), d.join("log.csv"), d.join("whole.csv"));
    let s = |p: &std::path::Path| p.to_str().unwrap().to_string();
    let child = Command::new(env!("CARGO_BIN_EXE_motes"))
        .args(["run", "box", "--steps", "1000000", "-q", "--checkpoint-every", "2", "--checkpoint", &s(&ckp)])
        .args(["--diagnostics", &s(&log), "--diagnostics-every", "3"])
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !ckp.exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    Command::new("kill").args(["-KILL", &child.id().to_string()]).status().unwrap();
    let _ = child.wait_with_output();
    let resumed = motes(&[
        "run",
        "box",
        "--steps",
        "400",
        "-q",
        "--resume",
        &s(&ckp),
        "--diagnostics",
        &s(&log),
        "--diagnostics-every",
        "3",
    ]);
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    let straight =
        motes(&["run", "box", "--steps", "400", "-q", "--diagnostics", &s(&whole), "--diagnostics-every", "3"]);
    assert!(straight.status.success());
    let (a, b) = (std::fs::read_to_string(&log).unwrap(), std::fs::read_to_string(&whole).unwrap());
    assert_eq!(a.lines().count(), b.lines().count(), "rows lost");
    assert!(a == b, "the resumed log differs from the uninterrupted one");
}

/// A scene may raise the default limits with `[limits]`; `--max-memory` on the command line
/// is a hard cap that the scene cannot raise (issue 15).
#[test]
fn issue_15_the_command_lines_memory_limit_is_a_hard_cap() {
    let d = temp_dir("limits");
    let scene = d.join("big.toml");
    std::fs::write(
        &scene,
        "[simulation]\ncapacity = 100000000\n[limits]\nmax_memory_mb = 20000\n[[emitter]]\nrate = 10\n",
    )
    .unwrap();
    let ok = motes(&["validate", scene.to_str().unwrap()]);
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));
    assert!(
        String::from_utf8_lossy(&ok.stdout).contains("needs about 14.2 GiB"),
        "{}",
        String::from_utf8_lossy(&ok.stdout)
    );
    let capped = motes(&["run", scene.to_str().unwrap(), "--steps", "1", "-q", "--max-memory", "64"]);
    assert_eq!(capped.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&capped.stderr).contains("above the limit of 64.0 MiB"));
}

/// `motes render` stopped by SIGTERM (a PNG sequence, then a GIF streaming to its temporary
/// file) exits 130 and leaves only complete files (issue 15).
#[cfg(unix)]
#[test]
fn issue_15_an_interrupted_render_leaves_only_complete_files() {
    let d = temp_dir("render-term");
    let frames = d.join("frames");
    std::fs::create_dir_all(&frames).unwrap();
    let gif = d.join("long.gif");
    for (out, done) in [(frames.join("f%04d.png"), frames.join("f0002.png")), (gif.clone(), d.join(".long.gif.tmp-"))] {
        let child = Command::new(env!("CARGO_BIN_EXE_motes"))
            .args(["render", "fountain", "--duration", "10000", "-q", "--size", "64x48", "-o"])
            .arg(&out)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait for the third PNG, or for the GIF's temporary file to exist.
        let t0 = std::time::Instant::now();
        let started = |p: &std::path::Path| {
            if p.to_string_lossy().ends_with(".tmp-") {
                std::fs::read_dir(&d)
                    .unwrap()
                    .any(|e| e.unwrap().file_name().to_string_lossy().starts_with(".long.gif.tmp-"))
            } else {
                p.exists()
            }
        };
        while !started(&done) && t0.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
        Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(130), "{}", String::from_utf8_lossy(&out.stderr));
        for dir in [&d, &frames] {
            for e in std::fs::read_dir(dir).unwrap() {
                let name = e.unwrap().file_name().to_string_lossy().to_string();
                assert!(!name.contains(".tmp-"), "temporary file left behind: {name}");
            }
        }
    }
    // An interrupted GIF keeps the frames drawn so far (issue 23): if any were, it is a whole
    // GIF that decodes to its end.
    if gif.exists() {
        let mut rd = gif::DecodeOptions::new().read_info(std::fs::File::open(&gif).unwrap()).unwrap();
        while rd.read_next_frame().expect("a complete GIF").is_some() {}
    }
    assert!(std::fs::read_dir(&frames).unwrap().count() >= 3);
}
