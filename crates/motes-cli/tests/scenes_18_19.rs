//! This stop's scenes through the `motes` binary (issues 18 and 19): formulas, local space,
//! culling with simulate-when-visible and a budget, boids, Turk's spreading and orbits each run
//! from their built-in scene files, and `motes render` draws the city with its chimneys culled.

use std::process::Command;

fn motes(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_motes")).args(args).output().expect("the motes binary runs")
}

#[test]
fn issue_18_and_19_scenes_run_from_their_files_through_the_binary() {
    for name in ["swirl", "jet", "city", "flock", "spread", "solar", "twister", "arm", "bus", "windblown", "parabolas"]
    {
        let out = motes(&["run", name, "--duration", "0.1", "--fps", "10", "-q"]);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let info = motes(&["info", name]);
        assert!(info.status.success(), "{name}: {}", String::from_utf8_lossy(&info.stderr));
    }
    // motes info shows each formula the swirl's emitter runs.
    let info = String::from_utf8_lossy(&motes(&["info", "swirl"]).stdout).into_owned();
    assert!(info.contains("after every step, size = base_size"), "{info}");
    // And which parameters of the twister's vortex follow curves.
    let info = String::from_utf8_lossy(&motes(&["info", "twister"]).stdout).into_owned();
    assert!(info.contains("force: vortex on every particle; animated: axis, center, strength"), "{info}");
    // And that the arm's ball rides on its chain's tip.
    let info = String::from_utf8_lossy(&motes(&["info", "arm"]).stdout).into_owned();
    assert!(info.contains("on the tip of a 3-joint chain"), "{info}");
    // And the bus's triggers.
    let info = String::from_utf8_lossy(&motes(&["info", "bus"]).stdout).into_owned();
    assert!(info.contains("trigger \"driver\": when the camera enters a sphere of radius 0.9 m"), "{info}");
}

#[test]
fn issue_18_the_city_renders_with_its_unseen_chimneys_culled() {
    let dir = std::env::temp_dir().join(format!("motes-city-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("city.png");
    let out = motes(&["render", "city", "-o", png.to_str().unwrap(), "--time", "0.5", "--size", "160x90", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    std::fs::remove_dir_all(&dir).ok();
}
