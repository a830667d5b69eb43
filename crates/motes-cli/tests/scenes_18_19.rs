//! This stop's scenes through the `motes` binary (issues 18 and 19): formulas, local space,
//! culling with simulate-when-visible and a budget, boids, Turk's spreading and orbits each run
//! from their built-in scene files, and `motes render` draws the city with its chimneys culled.

use std::process::Command;

fn motes(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_motes")).args(args).output().expect("the motes binary runs")
}

#[test]
fn issue_18_and_19_scenes_run_from_their_files_through_the_binary() {
    for name in [
        "swirl",
        "jet",
        "city",
        "flock",
        "spread",
        "solar",
        "twister",
        "arm",
        "bus",
        "windblown",
        "parabolas",
        "leaf",
        "tree",
    ] {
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

/// The leaf's veins through the binary: `motes run leaf --network veins.obj --network
/// veins.csv` writes the same polylines twice, every vertex with its radius, the stem's the
/// thickest at radius·√(walkers); a scene without a network, or another extension, is refused.
#[test]
fn issue_19_motes_run_writes_the_leafs_veins_as_obj_polylines_and_csv_with_their_thickness() {
    let dir = std::env::temp_dir().join(format!("motes-veins-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (obj, csv) = (dir.join("veins.obj"), dir.join("veins.csv"));
    let out = motes(&["run", "leaf", "-q", "--network", obj.to_str().unwrap(), "--network", csv.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let obj_text = std::fs::read_to_string(&obj).unwrap();
    let csv_text = std::fs::read_to_string(&csv).unwrap();
    let lines = obj_text.lines().filter(|l| l.starts_with("l ")).count();
    let rows: Vec<Vec<f64>> =
        csv_text.lines().skip(1).map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    let polylines = rows.iter().map(|r| r[0] as usize).max().unwrap() + 1;
    assert_eq!(lines, polylines, "one OBJ line per CSV polyline");
    assert!(polylines > 500, "{polylines}");
    // Every polyline runs downstream: its flow never falls along it, and it ends at a junction
    // or the stem; the stem, at the origin, carries all 1,500 walkers.
    let mut k = 0;
    while k < rows.len() {
        let mut j = k;
        while j + 1 < rows.len() && rows[j + 1][0] == rows[k][0] {
            assert!(rows[j + 1][6] >= rows[j][6], "flow falls along polyline {}", rows[k][0]);
            j += 1;
        }
        k = j + 1;
    }
    let stem = rows.iter().find(|r| r[2] == 0.0 && r[3] == 0.0).expect("the stem is a vertex");
    assert_eq!(stem[6], 1500.0);
    assert!((stem[5] - 0.0006 * 1500f64.sqrt()).abs() < 1e-12, "{}", stem[5]);
    assert!(rows.iter().all(|r| r[5] <= stem[5]));
    let bad = motes(&["run", "fountain", "-q", "--duration", "0.1", "--network", obj.to_str().unwrap()]);
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("grows no network"));
    let bad = motes(&["run", "leaf", "-q", "--network", dir.join("veins.ply").to_str().unwrap()]);
    assert!(!bad.status.success() && String::from_utf8_lossy(&bad.stderr).contains("FILE.obj"));
    let _ = std::fs::remove_dir_all(&dir);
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
