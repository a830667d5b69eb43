//! Issue 17 through the binary: the new colliders and props from scene files, run, exported,
//! described and rendered by `motes`, and bad mesh files refused with the file and the fault.

mod common;
use common::{motes, temp_dir};

/// Every particle row (x, y, z, tag) of the CSV frames in `dir`.
fn rows(dir: &std::path::Path) -> Vec<[f32; 4]> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if !name.ends_with(".csv") || name.ends_with("tags.csv") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines = text.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |k: &str| head.iter().position(|h| *h == k).unwrap();
        let (x, y, z, tag) = (col("x"), col("y"), col("z"), col("tag"));
        for l in lines {
            let f: Vec<&str> = l.split(',').collect();
            out.push([x, y, z, tag].map(|c| f[c].parse::<f32>().unwrap()));
        }
    }
    out
}

#[test]
fn issue_17_rain_on_the_house_never_gets_inside_or_under_its_roof() {
    let d = temp_dir("world-house");
    let out = motes(&[
        "export",
        "house",
        "--format",
        "csv",
        "--out",
        d.to_str().unwrap(),
        "--duration",
        "2.5",
        "--fps",
        "10",
        "-q",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = rows(&d);
    let rain: Vec<_> = rows.iter().filter(|r| r[3] == 0.0).collect();
    assert!(rain.len() > 10_000, "{} rain rows", rain.len());
    // The built-in house: x in [−2, 2], z in [−1.5, 1.5], walls to 2.5 m, ridge at 4 m.
    let roof = |x: f32| 4.0 - 0.75 * x.abs();
    let inside =
        rain.iter().filter(|r| r[0].abs() < 2.0 && r[2].abs() < 1.5 && r[1] < roof(r[0]).min(4.0) - 1e-3).count();
    assert_eq!(inside, 0, "rain drops inside the house or under its roof");
    // And the rain does reach the roof: drops are killed there (and splash).
    assert!(rows.iter().any(|r| r[3] == 1.0 && r[0].abs() < 1.9 && r[1] > 2.4), "splashes on the roof");
}

#[test]
fn issue_17_a_user_scene_with_an_obj_file_runs_and_a_broken_one_is_refused() {
    let d = temp_dir("world-obj");
    // A ramp: a closed wedge, its slope facing up and +x.
    let wedge = "v 0 0 -1\nv 2 0 -1\nv 0 1 -1\nv 0 0 1\nv 2 0 1\nv 0 1 1\n\
f 1 3 2\nf 4 5 6\nf 1 2 5 4\nf 1 4 6 3\nf 2 3 6 5\n";
    std::fs::write(d.join("wedge.obj"), wedge).unwrap();
    let scene = "[simulation]\ndt = 0.002\nduration = 2\n\n[[emitter]]\nshape = { disk = { radius = 0.3 } }\n\
position = [0.4, 2.5, 0]\ndirection = [0, -1, 0]\nspeed = 1\nrate = 500\nlifetime = 3\n\n\
[[force]]\ngravity = [0, -9.81, 0]\n\n[[prop]]\nmesh = { file = \"wedge.obj\" }\ncollide = true\n\n\
[[collider]]\nplane = { normal = [0, 1, 0] }\n\n[render]\nwidth = 64\nheight = 48\n";
    std::fs::write(d.join("ramp.toml"), scene).unwrap();
    let csv = d.join("out");
    let s = d.join("ramp.toml");
    let out =
        motes(&["export", s.to_str().unwrap(), "--format", "csv", "--out", csv.to_str().unwrap(), "--fps", "10", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // None inside the wedge (x in [0, 2], y below 1 − x/2).
    let rows = rows(&csv);
    assert!(rows.len() > 1000);
    let inside = rows.iter().filter(|r| r[0] > 0.0 && r[0] < 2.0 && r[2].abs() < 1.0 && r[1] < 1.0 - 0.5 * r[0] - 1e-3);
    assert_eq!(inside.count(), 0);
    // The grains slid down the slope toward +x: some are past its foot.
    assert!(rows.iter().any(|r| r[0] > 2.0 && r[1] < 0.1));
    let info = motes(&["info", s.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(text.contains("a solid mesh of 8 triangles") && text.contains("prop: a mesh of 8 triangles"), "{text}");
    let png = d.join("ramp.png");
    let out = motes(&["render", s.to_str().unwrap(), "--out", png.to_str().unwrap(), "--time", "1", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    // The same scene with a mesh whose last face is gone: refused, naming the file and line.
    std::fs::write(d.join("wedge.obj"), wedge.lines().take(10).collect::<Vec<_>>().join("\n")).unwrap();
    let out = motes(&["run", s.to_str().unwrap(), "-q"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("ramp.toml:17:") && err.contains("wedge.obj") && err.contains("not closed"), "{err}");
    assert!(err.contains("solid = false"), "{err}");
}

#[test]
fn issue_17_the_grinder_throws_sparks_off_its_wheel() {
    let d = temp_dir("world-grinder");
    let out = motes(&[
        "export",
        "grinder",
        "--format",
        "csv",
        "--out",
        d.to_str().unwrap(),
        "--duration",
        "1",
        "--fps",
        "4",
        "-q",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = rows(&d);
    // The wheel (radius 0.3 about z) turns its top toward +x: grit lands near x = 0 and is
    // thrown off to the right, beyond the rim.
    assert!(rows.iter().filter(|r| r[0] > 0.5).count() > 500, "sparks thrown to +x");
    let inside = rows.iter().filter(|r| (r[0] * r[0] + r[1] * r[1]).sqrt() < 0.3 - 1e-3 && r[2].abs() < 0.03 - 1e-3);
    assert_eq!(inside.count(), 0, "nothing inside the wheel");
}
