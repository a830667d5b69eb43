//! The bus of lecture 001 (issue 19): the walker's scripted camera path reaches each face, and
//! each sphere of particles explodes on exactly the step at whose start the walker's eye is
//! first inside its trigger, as `motes run` and `motes render` drive it (the scene camera's view
//! set before every step).

use motes::DeathCause;

#[test]
fn issue_19_both_spheres_of_the_bus_explode_exactly_when_the_walker_reaches_them() {
    let scene = motes_scene::load_str("bus.toml", motes_scene::builtin("bus").unwrap(), None).unwrap();
    let view = motes_view::scene_view::SceneView::of(&scene.system, &scene.render).expect("a scene camera");
    let mut sys = scene.system;
    let triggers: Vec<_> = sys.triggers.clone();
    assert_eq!(triggers.len(), 2);
    let faces: Vec<u32> =
        ["driver", "back"].iter().map(|n| sys.emitters.iter().position(|e| e.name == *n).unwrap() as u32).collect();
    let mut expected = [None, None];
    let mut exploded = [None, None];
    let mut pieces = [0usize; 2];
    let steps = (sys.settings.dt.recip() * 11.0) as usize;
    for step in 0..steps {
        let frustum = view.at(sys.time() as f32);
        for (k, t) in triggers.iter().enumerate() {
            if expected[k].is_none() && t.region.contains(frustum.eye) {
                expected[k] = Some(step);
            }
        }
        sys.view = Some(frustum);
        sys.step().unwrap();
        for (k, &face) in faces.iter().enumerate() {
            let deaths: Vec<_> = sys.events().deaths.iter().filter(|d| d.tag == face).collect();
            if !deaths.is_empty() {
                assert!(exploded[k].is_none(), "sphere {k} explodes once");
                assert!(deaths.iter().all(|d| d.cause == DeathCause::Trigger(k as u32)));
                assert_eq!(deaths.len(), 5000, "all of its particles at once");
                exploded[k] = Some(step);
                pieces[k] = sys.events().births.iter().filter(|b| b.emitter == face + 1).count();
            }
        }
        if exploded.iter().all(Option::is_some) {
            break;
        }
    }
    assert!(expected.iter().all(Option::is_some), "the walk reaches both faces: {expected:?}");
    assert_eq!(exploded, expected, "each sphere explodes on the step the walker reaches it");
    // Each particle bursts into two pieces of debris; the driver's goes first, the back's later.
    assert_eq!(pieces, [10_000, 10_000]);
    assert!(expected[0] < expected[1]);
}

/// The same through the binary: `motes run bus` reports the driver's 5,000 deaths and its
/// 10,600 births (two pieces each and the flash) in the frame that holds the step on which the
/// scripted walk first reaches the driver's trigger.
#[test]
fn issue_19_motes_run_bus_reports_the_driver_bursting_in_the_frame_the_walker_reaches_it() {
    let scene = motes_scene::load_str("bus.toml", motes_scene::builtin("bus").unwrap(), None).unwrap();
    let view = motes_view::scene_view::SceneView::of(&scene.system, &scene.render).expect("a scene camera");
    let dt = scene.system.settings.dt;
    let reached = (0..10_000).find(|&k| scene.system.triggers[0].region.contains(view.at((k as f64 * dt) as f32).eye));
    let fired = (reached.expect("the walk reaches the driver") + 1) as f64 * dt;
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_motes"))
        .args(["run", "bus", "--duration", "3.5"])
        .output()
        .expect("the motes binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    // Frame lines: frame, time, alive, born, died, collisions, kinetic energy.
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter_map(|l| l.split_whitespace().map(str::parse::<f64>).collect::<Result<Vec<_>, _>>().ok())
        .filter(|r| r.len() == 7)
        .collect();
    let burst: Vec<usize> = (0..rows.len()).filter(|&i| rows[i][4] == 5000.0).collect();
    assert_eq!(burst.len(), 1, "one frame holds the burst:\n{text}");
    let i = burst[0];
    assert_eq!(rows[i][3], 10_600.0, "two pieces per particle and the flash's 600");
    assert!(
        rows[i][1] >= fired - 1e-9 && (i == 0 || rows[i - 1][1] < fired),
        "burst in the frame ending {} s, fired at {fired} s",
        rows[i][1]
    );
}
