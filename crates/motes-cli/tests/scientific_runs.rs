//! Scientists' runs through the `motes` binary (issue 13): a clock in whole steps, initial
//! states that keep their ids, and f64 exports that read back exactly.

use std::path::PathBuf;

mod common;
use common::{motes, temp_dir};

/// An export's frame files in order (not its tag table).
fn frame_files(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| !p.file_name().unwrap().to_string_lossy().contains(".tags."))
        .collect();
    files.sort();
    files
}

/// The clock counts whole steps (issue 13): `duration` ends on the last whole step at or
/// before it (10 s of 0.004 s is 2,500 steps, though neither is exact in binary), `steps = N`
/// runs N steps, `validate` says both the step count and the end time, and the last frame
/// ends with the last step.
#[test]
fn issue_13_runs_end_on_whole_steps_and_validate_says_where() {
    let d = temp_dir("clock");
    let scene = d.join("clock.toml");
    std::fs::write(&scene, "[simulation]\ndt = 0.004\nduration = 10\nfps = 30\n").unwrap();
    let out = motes(&["validate", scene.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("2500 steps of dt"), "{text}");
    assert!(text.contains("300 frames at 30 fps"), "{text}");
    // A duration that is not a whole number of steps ends on the step before it.
    std::fs::write(&scene, "[simulation]\ndt = 0.25\nduration = 1.1\nfps = 4\n").unwrap();
    let out = motes(&["validate", scene.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("4 steps of dt, ending at t = 1 s"), "{text}");
    // steps = N, and the frame lines of the run end exactly there.
    std::fs::write(&scene, "[simulation]\ndt = 0.1\nsteps = 25\nfps = 4\n").unwrap();
    let out = motes(&["run", scene.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let last = text.lines().rev().nth(1).unwrap();
    assert!(last.split_whitespace().nth(1) == Some("2.5000"), "the last frame ends at step 25: {text}");
    assert!(text.lines().last().unwrap().contains("25 steps"), "{text}");
    let out = motes(&["run", scene.to_str().unwrap(), "--steps", "3"]);
    assert!(String::from_utf8_lossy(&out.stdout).lines().last().unwrap().contains("3 steps"));
}

/// An initial state's ids are the file's (issue 13): a CSV with ids 7 and 3 exports ids 7
/// and 3 with their own masses, and a mass column misspelt `m` is an error, not a mass of 1.
#[test]
fn issue_13_initial_state_keeps_the_files_ids_and_refuses_unknown_columns() {
    let d = temp_dir("initial-ids");
    std::fs::write(d.join("start.csv"), "x,y,z,id,mass\n0,0,0,7,2\n1,0,0,3,1\n").unwrap();
    let scene = d.join("ids.toml");
    std::fs::write(&scene, "[simulation]\nsteps = 1\nfps = 60\n\n[initial]\nfile = \"start.csv\"\n").unwrap();
    let out_dir = d.join("out");
    let out = motes(&["export", scene.to_str().unwrap(), "--format", "csv", "--out", out_dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let files = frame_files(&out_dir);
    let text = std::fs::read_to_string(files.last().unwrap()).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<&str>> = text.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let mut by_id: Vec<(u64, f32)> =
        rows.iter().map(|r| (r[col("id")].parse().unwrap(), r[col("mass")].parse().unwrap())).collect();
    by_id.sort_by_key(|r| r.0);
    assert_eq!(by_id, vec![(3, 1.0), (7, 2.0)]);
    std::fs::write(d.join("start.csv"), "x,y,z,m\n0,0,0,2\n").unwrap();
    let out = motes(&["validate", scene.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown column `m` (did you mean `mass`?)"));
}

/// An f64 scene (issue 13) exports its f64 state: the CSV's positions and velocities read back
/// as an `[initial]` state of another f64 scene to the same bits as the library's run holds.
#[test]
fn issue_13_f64_exports_round_trip_exactly() {
    let d = temp_dir("f64-export");
    std::fs::write(
        d.join("start.csv"),
        "x,y,z,vx,vy,vz,mass,id\n0.1,0.2,0.3,1e-9,0.7,0,0.3,4\n-0.1,0,0,0,-0.7,0,0.3,9\n",
    )
    .unwrap();
    let scene = d.join("pair.toml");
    let text = "[simulation]\nprecision = \"f64\"\nintegrator = \"velocity-verlet\"\ndt = 0.001\nsteps = 7\nfps = 1000\n\n\
                [initial]\nfile = \"start.csv\"\n\n[[interaction]]\npair = { law = { gravity = { g = 1, softening = 0.01 } } }\n";
    std::fs::write(&scene, text).unwrap();
    let out_dir = d.join("out");
    let out = motes(&["export", scene.to_str().unwrap(), "--format", "csv", "--out", out_dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let files = frame_files(&out_dir);
    assert_eq!(files.len(), 8, "the state at t = 0 and one file per step");
    let mut lib = motes_scene::load_file(&scene).unwrap();
    for _ in 0..7 {
        lib.system.step().unwrap();
    }
    std::fs::copy(files.last().unwrap(), d.join("start.csv")).unwrap();
    let reread = motes_scene::load_file(&scene).unwrap();
    let (a, b) = (lib.system.particles(), reread.system.particles());
    for id in [4u64, 9] {
        let (i, j) = (a.index_of(motes::ParticleId(id)).unwrap(), b.index_of(motes::ParticleId(id)).unwrap());
        assert_eq!(a.positions64().unwrap()[i], b.positions64().unwrap()[j], "particle {id}");
        assert_eq!(a.velocities64().unwrap()[i], b.velocities64().unwrap()[j], "particle {id}");
    }
    // PLY and VTP carry the same f64 state: `double` properties and `Float64` arrays (from
    // the start the CSV's state now holds, seven steps on).
    let mut later = motes_scene::load_file(&scene).unwrap();
    for _ in 0..7 {
        later.system.step().unwrap();
    }
    let a = later.system.particles();
    let ply_dir = d.join("ply");
    let out = motes(&["export", scene.to_str().unwrap(), "--format", "ply", "--out", ply_dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut plys: Vec<PathBuf> = std::fs::read_dir(&ply_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ply"))
        .collect();
    plys.sort();
    let bytes = std::fs::read(plys.last().unwrap()).unwrap();
    let end = bytes.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let header = std::str::from_utf8(&bytes[..end]).unwrap();
    let props: Vec<(&str, &str)> =
        header.lines().filter_map(|l| l.strip_prefix("property ")).map(|l| l.split_once(' ').unwrap()).collect();
    let size = |ty: &str| match ty {
        "double" => 8,
        "uchar" => 1,
        _ => 4,
    };
    assert!(props.iter().filter(|(ty, _)| *ty == "double").any(|(_, n)| *n == "x"), "{header}");
    let record: usize = props.iter().map(|(ty, _)| size(ty)).sum();
    let field = |row: usize, name: &str| -> f64 {
        let mut at = end + row * record;
        for (ty, n) in &props {
            if *n == name {
                let b = &bytes[at..at + size(ty)];
                return if *ty == "double" {
                    f64::from_le_bytes(b.try_into().unwrap())
                } else {
                    f64::from(f32::from_le_bytes(b.try_into().unwrap()))
                };
            }
            at += size(ty);
        }
        panic!("no property {name}");
    };
    for row in 0..2 {
        let id = field(row, "id") as u64;
        let i = a.index_of(motes::ParticleId(id)).unwrap();
        let x = a.positions64().unwrap()[i];
        assert_eq!([field(row, "x"), field(row, "y"), field(row, "z")], x.to_array(), "PLY particle {id}");
        assert_eq!(field(row, "vy"), a.velocities64().unwrap()[i].y);
    }
    let vtp_dir = d.join("vtp");
    let out = motes(&["export", scene.to_str().unwrap(), "--format", "vtp", "--out", vtp_dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut vtps: Vec<PathBuf> = std::fs::read_dir(&vtp_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "vtp"))
        .collect();
    vtps.sort();
    let arrays = common::vtp_arrays(vtps.last().unwrap());
    let (_, ty, points) = arrays.iter().find(|a| a.0 == "Points").expect("points");
    assert_eq!(ty, "Float64", "points in f64");
    let points: Vec<f64> = points.chunks(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    let want: Vec<f64> = a.positions64().unwrap().iter().flat_map(|x| x.to_array()).collect();
    assert_eq!(points, want, "the f64 positions, to the last bit");
}

/// `motes run lj-melt` logs LAMMPS's thermo (issue 13): per atom in reduced units, and at
/// step 0 LAMMPS's own figures for the same start (temp 1.44, pe −6.7733681, ke 2.1599325,
/// etotal −4.6134356, press −5.0197073; the later steps are checked in release by
/// motes-scene's `lammps_melt` test).
#[test]
fn issue_13_lj_melt_logs_lammps_thermo_through_the_binary() {
    let d = temp_dir("lj-thermo");
    let log = d.join("thermo.csv");
    let out = motes(&["run", "lj-melt", "-q", "--steps", "1", "--diagnostics", log.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&log).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("step,time,alive,temp,pe,ke,etotal,press,px,py,pz,lx,ly,lz"));
    let row: Vec<f64> = lines.next().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    for (k, want) in [(3, 1.44), (4, -6.7733681), (5, 2.1599325), (6, -4.6134356), (7, -5.0197073)] {
        assert!((row[k] - want).abs() <= 5e-8 + 1e-7 * want.abs(), "column {k}: {} against LAMMPS's {want}", row[k]);
    }
}
