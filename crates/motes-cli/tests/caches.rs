//! `motes export` end to end: every format read back (by the readers DCC tools use where they
//! are installed), the frame at t = 0, clean times, tag tables, Houdini naming, trails,
//! interrupted and resumed exports, and an exported frame as the next run's initial state.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{motes, temp_dir, temp_files, vtp_arrays};

/// The library's own run of the exported scene, to compare files with, column by column.
fn fountain_after_one_second() -> motes_scene::Scene {
    let mut scene = motes_scene::load("fountain").unwrap();
    for _ in 0..(1.0 / scene.system.settings.dt).round() as usize {
        scene.system.step().unwrap();
    }
    scene
}

fn export_with(format: &str, dir: &Path, extra: &[&str]) {
    let d = dir.to_str().unwrap();
    let mut args = vec!["export", "fountain", "--format", format, "--out", d, "--duration", "1", "--fps", "5", "-q"];
    args.extend_from_slice(extra);
    let out = motes(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

fn export(format: &str, dir: &Path) {
    export_with(format, dir, &[]);
}

/// The frame files of `ext` in `dir`, in order.
fn frames(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            name.ends_with(&format!(".{ext}")) && !name.contains(".tags.") && !name.contains(".trails.")
        })
        .collect();
    files.sort();
    files
}

#[test]
fn issue_3_csv_export_parses_and_matches_the_simulation() {
    let d = temp_dir("csv");
    export("csv", &d);
    let files = frames(&d, "csv");
    // The state at t = 0, then one file per frame (issue 23).
    assert_eq!(files.len(), 6, "one file per frame: {files:?}");
    assert!(files[0].ends_with("fountain.00000.csv"));
    let scene = fountain_after_one_second();
    let p = scene.system.particles();
    let mut rd = csv::Reader::from_path(files.last().unwrap()).unwrap();
    let header: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(&header[..3], ["x", "y", "z"]);
    assert!(!header.contains(&"fx".to_string()), "force accumulators only on request: {header:?}");
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), p.len());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    // Rows in id order (issue 13), each carrying the frame's time and step.
    let ids: Vec<u64> = rows.iter().map(|r| r[col("id")].parse().unwrap()).collect();
    assert!(ids.windows(2).all(|w| w[0] < w[1]), "rows sorted by id");
    for r in &rows {
        // The time as the scene counts it: 1 s exactly, not the f32 step's sum (issue 23).
        assert_eq!(&r[col("time")], "1");
        assert_eq!(r[col("step")].parse::<u64>().unwrap(), scene.system.substeps_done());
    }
    for r in rows.iter() {
        let i = p.index_of(motes::ParticleId(r[col("id")].parse().unwrap())).unwrap();
        let f = |name: &str| r[col(name)].parse::<f32>().unwrap();
        assert_eq!(f("x"), p.positions()[i].x);
        assert_eq!(f("vy"), p.velocities()[i].y);
        assert_eq!(f("a"), p.colors()[i].w);
        assert_eq!(f("lifetime"), p.lifetimes()[i]);
        assert_eq!(r[col("id")].parse::<u64>().unwrap(), p.ids()[i]);
    }
    // The frame at t = 0 is the scene's initial state: the fountain starts empty.
    assert_eq!(csv::Reader::from_path(&files[0]).unwrap().records().count(), 0);
    assert_eq!(std::fs::read_to_string(d.join("fountain.tags.csv")).unwrap(), "tag,name\n0,\"jet\"\n");
}

#[test]
fn issue_23_ply_export_writes_srgb_colour_bytes_and_the_radius() {
    use ply_rs::parser::Parser;
    use ply_rs::ply::{DefaultElement, Property};
    let d = temp_dir("ply");
    export("ply", &d);
    let files = frames(&d, "ply");
    assert_eq!(files.len(), 6);
    let scene = fountain_after_one_second();
    let p = scene.system.particles();
    let mut f = std::fs::File::open(files.last().unwrap()).unwrap();
    let ply = Parser::<DefaultElement>::new().read_ply(&mut f).unwrap();
    assert!(ply.header.comments.iter().any(|c| c == "tag 0 = jet"), "{:?}", ply.header.comments);
    let verts = &ply.payload["vertex"];
    assert_eq!(verts.len(), p.len());
    let get = |e: &DefaultElement, k: &str| match e[k] {
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        Property::UInt(v) => v as f64,
        ref other => panic!("unexpected {other:?} for {k}"),
    };
    let byte = |e: &DefaultElement, k: &str| match e[k] {
        Property::UChar(v) => v,
        ref other => panic!("{k} is {other:?}, not an sRGB byte"),
    };
    for (i, v) in verts.iter().enumerate() {
        assert_eq!(get(v, "x") as f32, p.positions()[i].x);
        assert_eq!(get(v, "vz") as f32, p.velocities()[i].z);
        assert_eq!(get(v, "mass") as f32, p.masses()[i]);
        let c = p.colors()[i];
        let srgb = |x: f32| (motes::color::linear_to_srgb(x.clamp(0.0, 1.0)) * 255.0).round() as u8;
        assert_eq!(byte(v, "red"), srgb(c.x));
        assert_eq!(byte(v, "blue"), srgb(c.z));
        assert_eq!(byte(v, "alpha"), (c.w.clamp(0.0, 1.0) * 255.0).round() as u8);
        assert_eq!(get(v, "radius") as f32, 0.5 * p.sizes()[i]);
        assert_eq!(get(v, "id") as u64, p.ids()[i]);
        assert_eq!(get(v, "tag") as u32, p.tags()[i]);
    }
    // On request, linear float colour (which keeps HDR values above 1); the radius as before.
    let d = temp_dir("ply-linear");
    export_with("ply", &d, &["--ply-color", "linear"]);
    let mut f = std::fs::File::open(frames(&d, "ply").last().unwrap()).unwrap();
    let ply = Parser::<DefaultElement>::new().read_ply(&mut f).unwrap();
    let v = &ply.payload["vertex"][3];
    assert_eq!(get(v, "r") as f32, p.colors()[3].x);
    assert_eq!(get(v, "radius") as f32, 0.5 * p.sizes()[3]);
}

fn f32s(b: &[u8]) -> Vec<f32> {
    b.chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect()
}

#[test]
fn issue_23_vtp_export_is_compressed_binary_with_every_array_once() {
    let d = temp_dir("vtp");
    export("vtp", &d);
    let scene = fountain_after_one_second();
    let p = scene.system.particles();
    let arrays = vtp_arrays(&d.join("fountain.00005.vtp"));
    let get = |name: &str| arrays.iter().find(|a| a.0 == name).unwrap_or_else(|| panic!("no {name}"));
    let names: Vec<&str> = arrays.iter().map(|a| a.0.as_str()).collect();
    assert!(!names.contains(&"position"), "the points are not repeated as an array: {names:?}");
    let points = f32s(&get("Points").2);
    assert_eq!(points, p.positions().iter().flat_map(|x| x.to_array()).collect::<Vec<_>>());
    assert_eq!(f32s(&get("velocity").2), p.velocities().iter().flat_map(|x| x.to_array()).collect::<Vec<_>>());
    assert_eq!(f32s(&get("color").2), p.colors().iter().flat_map(|x| x.to_array()).collect::<Vec<_>>());
    assert_eq!(f32s(&get("mass").2), p.masses());
    assert_eq!(f32s(&get("birth").2), p.births());
    assert_eq!(f32s(&get("lifetime").2), p.lifetimes());
    assert_eq!(f32s(&get("size").2), p.sizes());
    assert_eq!(f32s(&get("rotation").2), p.rotations());
    assert_eq!(f32s(&get("spin").2), p.spins());
    let tags: Vec<u32> = get("tag").2.chunks(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
    assert_eq!(tags, p.tags());
    let ids: Vec<u64> = get("id").2.chunks(8).map(|c| u64::from_le_bytes(c.try_into().unwrap())).collect();
    assert_eq!(ids, p.ids());
    assert_eq!(f64::from_le_bytes(get("TimeValue").2[..8].try_into().unwrap()), 1.0);
    // The collection starts at t = 0 and lists clean times.
    let pvd = std::fs::read_to_string(d.join("fountain.pvd")).unwrap();
    let times: Vec<&str> = pvd.split("timestep=\"").skip(1).map(|s| s.split('"').next().unwrap()).collect();
    assert_eq!(times, ["0", "0.2", "0.4", "0.6", "0.8", "1"]);
    // Far smaller than ASCII's 378 bytes per particle.
    let size = std::fs::metadata(d.join("fountain.00005.vtp")).unwrap().len() as f64;
    assert!(size / (p.len() as f64) < 60.0, "{size} bytes for {} particles", p.len());
}

#[test]
fn issue_23_trails_export_as_polylines() {
    let d = temp_dir("trails");
    export_with("vtp", &d, &["--trails"]);
    let arrays = vtp_arrays(&d.join("fountain.trails.00005.vtp"));
    let get = |name: &str| &arrays.iter().find(|a| a.0 == name).unwrap().2;
    let offsets: Vec<i64> = get("offsets").chunks(8).map(|c| i64::from_le_bytes(c.try_into().unwrap())).collect();
    let scene = fountain_after_one_second();
    let p = scene.system.particles();
    assert_eq!(offsets.len(), p.len(), "one line per particle");
    // Each line ends at the particle's position.
    let points = f32s(get("Points"));
    for (i, &end) in offsets.iter().enumerate() {
        let e = end as usize * 3;
        assert_eq!(&points[e - 3..e], &p.positions()[i].to_array());
    }
    assert!(std::fs::read_to_string(d.join("fountain.trails.pvd")).unwrap().contains("fountain.trails.00005.vtp"));
    let refused = motes(&["export", "fountain", "--format", "csv", "--trails", "--out", d.to_str().unwrap()]);
    assert_eq!(refused.status.code(), Some(2));
}

#[test]
fn issue_23_houdini_naming() {
    let d = temp_dir("houdini");
    export_with("csv", &d, &["--attributes", "houdini"]);
    let last = frames(&d, "csv").pop().unwrap();
    let mut rd = csv::Reader::from_path(&last).unwrap();
    let header: Vec<String> = rd.headers().unwrap().iter().map(String::from).collect();
    for name in ["age", "life", "pscale"] {
        assert!(header.contains(&name.to_string()), "{name} missing from {header:?}");
    }
    let scene = fountain_after_one_second();
    let p = scene.system.particles();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let row = rd.records().next().unwrap().unwrap();
    let i = p.index_of(motes::ParticleId(row[col("id")].parse().unwrap())).unwrap();
    assert_eq!(row[col("pscale")].parse::<f32>().unwrap(), 0.5 * p.sizes()[i]);
    let age: f32 = row[col("age")].parse().unwrap();
    assert!((age - (scene.system.time() as f32 - p.births()[i])).abs() < 1e-5);
    let d = temp_dir("houdini-usda");
    export_with("usda", &d, &["--attributes", "houdini"]);
    let usda = std::fs::read_to_string(d.join("fountain.usda")).unwrap();
    for decl in ["float[] widths", "float[] primvars:pscale", "float[] primvars:age", "float[] primvars:life"] {
        assert!(usda.contains(decl), "{decl} missing");
    }
}

#[test]
fn issue_23_usda_has_layer_metadata_extents_and_spells_extreme_values() {
    let d = temp_dir("usda");
    // Immortal particles (lifetime inf) and extreme sizes.
    let scene = d.join("immortal.toml");
    std::fs::write(
        &scene,
        "[simulation]\ndt = 0.01\nduration = 0.1\n\n[[emitter]]\nname = \"dust\"\nbursts = [{ count = 5 }]\nlifetime = inf\nsize = 1e-12\n",
    )
    .unwrap();
    let out = motes(&["export", scene.to_str().unwrap(), "--format", "usda", "--out", d.to_str().unwrap(), "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let usda = std::fs::read_to_string(d.join("immortal.usda")).unwrap();
    assert!(usda.starts_with("#usda 1.0"));
    for meta in
        ["framesPerSecond = 30", "timeCodesPerSecond = 30", "upAxis = \"Y\"", "metersPerUnit = 1", "startTimeCode = 0"]
    {
        assert!(usda.contains(meta), "{meta} missing");
    }
    assert!(usda.contains("\"0 = dust\""), "the tag table");
    assert_eq!(usda.matches("point3f[] points.timeSamples").count(), 1);
    assert_eq!(usda.matches("float3[] extent.timeSamples").count(), 1);
    assert!(usda.contains("[inf, inf, inf, inf, inf]"), "immortal lifetimes are inf");
    assert!(usda.contains("1e-12"), "tiny values in exponent form");
    assert!(!usda.contains("0000000000"), "no long digit runs");
    // Frames one step short of k/fps (dt 0.02 s at 40 fps) still get one time code each, k.
    let d2 = temp_dir("usda-codes");
    let out = motes(&[
        "export",
        "clouds",
        "--format",
        "usda",
        "--out",
        d2.to_str().unwrap(),
        "--fps",
        "40",
        "--duration",
        "0.5",
        "-q",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(d2.join("clouds.usda")).unwrap();
    let block = text.split("point3f[] points.timeSamples = {").nth(1).unwrap().split("    }").next().unwrap();
    let codes: Vec<u32> = block.lines().filter_map(|l| l.trim().split(':').next()?.parse().ok()).collect();
    assert_eq!(codes, (0..codes.len() as u32).collect::<Vec<_>>(), "one code per frame, in order");
    assert_eq!(codes.len(), 21);
    // No spool or temporary file is left.
    let names: Vec<String> =
        std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    assert!(names.iter().all(|n| !n.contains(".tmp-")), "{names:?}");
}

/// Reads the exports with usd-core, VTK and plyfile (Python), where they are installed; CI
/// installs them and sets MOTES_REQUIRE_READERS=1 so that this cannot pass by skipping.
#[test]
fn issue_23_dcc_readers_open_the_galaxy_exports() {
    let have = Command::new("python3").args(["-c", "import pxr, vtk, plyfile, numpy"]).output();
    if !have.is_ok_and(|o| o.status.success()) {
        assert!(
            std::env::var_os("MOTES_REQUIRE_READERS").is_none(),
            "usd-core, vtk and plyfile are required (pip install usd-core vtk plyfile)"
        );
        eprintln!("skipped: python3 with usd-core, vtk and plyfile is not installed");
        return;
    }
    let d = temp_dir("readers");
    let exports: [(&str, &str, Option<&str>); 5] = [
        ("csv", "csv", None),
        ("usda", "usda", None),
        ("usda", "usdclips", Some("--usd-clips")),
        ("vtp", "vtp", None),
        ("ply", "ply", None),
    ];
    for (f, dir, extra) in exports {
        let dir = d.join(dir);
        let mut args = vec![
            "export",
            "galaxy",
            "--format",
            f,
            "--out",
            dir.to_str().unwrap(),
            "--duration",
            "0.5",
            "--fps",
            "10",
            "-q",
        ];
        args.extend(extra);
        let out = motes(&args);
        assert!(out.status.success(), "{f}: {}", String::from_utf8_lossy(&out.stderr));
    }
    // An empty frame (the fountain at t = 0) is a file VTK reads too.
    let empty = d.join("emptyvtp");
    let out =
        motes(&["export", "fountain", "--format", "vtp", "--out", empty.to_str().unwrap(), "--duration", "0.1", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // The two galaxies carry their own tags.
    let tags = std::fs::read_to_string(d.join("csv/galaxy.tags.csv")).unwrap();
    assert!(tags.contains("disk 1") && tags.contains("disk 2"), "{tags}");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/readers/check_exports.py");
    let out = Command::new("python3").arg(script).arg(&d).args(["galaxy", "10"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    eprintln!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success() && stdout.contains("all readers agree"));
}

#[test]
fn issue_3_interrupted_export_leaves_only_complete_files_and_says_how_to_resume() {
    let d = temp_dir("interrupt");
    let out_dir = d.join("frames");
    let child = Command::new(env!("CARGO_BIN_EXE_motes"))
        .args(["export", "box", "--format", "csv", "--out", out_dir.to_str().unwrap(), "--duration", "10000", "-q"])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until some frames exist, then Ctrl-C.
    let t0 = std::time::Instant::now();
    // The tag table, the state at t = 0, then three frames.
    while std::fs::read_dir(&out_dir).map_or(0, |r| r.count()) < 5 && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("interrupted"));
    let files: Vec<_> = std::fs::read_dir(&out_dir).unwrap().map(|e| e.unwrap().path()).collect();
    assert!(files.len() >= 5);
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        assert!(!name.contains(".tmp-"), "temporary file left behind: {name}");
        if name.contains(".tags.") || name.contains(".00000.") {
            continue; // the tag table, and the state at t = 0
        }
        let rows = csv::Reader::from_path(f).unwrap().records().count();
        assert_eq!(rows, 1000, "{name} is incomplete");
    }
    // A run with checkpoints, stopped by SIGINT or by SIGTERM (what timeout, systemd and
    // Slurm send), writes its checkpoint, leaves no temporary file and says how to resume with
    // every flag it was given.
    for signal in ["-INT", "-TERM"] {
        let ckp = d.join(format!("box{signal}.ckp"));
        let log = d.join(format!("energy{signal}.csv"));
        let child = Command::new(env!("CARGO_BIN_EXE_motes"))
            .args(["run", "box", "--duration", "10000", "-q", "--checkpoint-every", "5", "--checkpoint"])
            .arg(&ckp)
            .arg("--diagnostics")
            .arg(&log)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let t0 = std::time::Instant::now();
        while !ckp.exists() && t0.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        Command::new("kill").args([signal, &child.id().to_string()]).status().unwrap();
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "{signal}: {stderr}");
        assert!(stderr.contains("--resume") && stderr.contains("--duration 10000"), "{stderr}");
        let left = temp_files(&d);
        assert!(left.is_empty(), "{signal} left {left:?}");
        assert!(log.exists(), "{signal}: the diagnostics log was not kept");
        // Resuming at or past the run's end is an error, not "0 frames" and success.
        let resumed = motes(&["run", "box", "--duration", "0.1", "--resume", ckp.to_str().unwrap(), "-q"]);
        assert_eq!(resumed.status.code(), Some(2), "{}", String::from_utf8_lossy(&resumed.stderr));
        assert!(String::from_utf8_lossy(&resumed.stderr).contains("nothing is left to run"));
    }
}

#[test]
fn issue_3_initial_state_from_an_exported_ply_frame() {
    let d = temp_dir("ply-initial");
    export("ply", &d);
    let frame = d.join("fountain.00005.ply");
    std::fs::write(
        d.join("restart.toml"),
        format!(
            "[simulation]\ncapacity = 10000\n\n[initial]\nfile = \"{}\"\n",
            frame.file_name().unwrap().to_string_lossy()
        ),
    )
    .unwrap();
    let loaded = motes_scene::load_file(&d.join("restart.toml")).unwrap().system;
    let scene = fountain_after_one_second();
    let (a, b) = (loaded.particles(), scene.system.particles());
    assert_eq!(a.len(), b.len());
    assert_eq!(a.positions(), b.positions());
    assert_eq!(a.velocities(), b.velocities());
    assert_eq!(a.masses(), b.masses());
    assert_eq!(a.lifetimes(), b.lifetimes());
    // The radius reads back as the size, the sRGB bytes as the colour to within a byte.
    assert_eq!(a.sizes(), b.sizes());
    for (x, y) in a.colors().iter().zip(b.colors()) {
        for k in 0..4 {
            let (x, y) = (x[k], y[k].clamp(0.0, 1.0));
            let srgb = |c: f32| motes::color::linear_to_srgb(c) * 255.0;
            assert!((srgb(x) - srgb(y)).abs() <= 0.5 + 1e-3 || k == 3 && (x - y).abs() <= 0.5 / 255.0, "{x} {y}");
        }
    }
}

/// `motes export --resume` continues an interrupted export (issue 15): the frames after the
/// checkpoint are written, and every file equals the one an uninterrupted export writes; the
/// VTP collection lists every frame.
#[test]
fn issue_15_an_export_resumes_from_its_checkpoint() {
    let d = temp_dir("export-resume");
    let (split, whole) = (d.join("split"), d.join("whole"));
    let s = |p: &std::path::Path| p.to_str().unwrap().to_string();
    let ckp = d.join("f.ckp");
    // The first 0.2 s with checkpoints, then resumed to 0.5 s.
    let first = motes(&[
        "export",
        "fountain",
        "--format",
        "vtp",
        "--out",
        &s(&split),
        "--duration",
        "0.2",
        "-q",
        "--checkpoint-every",
        "2",
        "--checkpoint",
        &s(&ckp),
    ]);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let rest = motes(&[
        "export",
        "fountain",
        "--format",
        "vtp",
        "--out",
        &s(&split),
        "--duration",
        "0.5",
        "-q",
        "--resume",
        &s(&ckp),
    ]);
    assert!(rest.status.success(), "{}", String::from_utf8_lossy(&rest.stderr));
    let all = motes(&["export", "fountain", "--format", "vtp", "--out", &s(&whole), "--duration", "0.5", "-q"]);
    assert!(all.status.success());
    let mut names: Vec<String> =
        std::fs::read_dir(&whole).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    names.sort();
    assert!(names.len() >= 15, "{names:?}");
    for n in &names {
        let (a, b) = (std::fs::read(split.join(n)).unwrap(), std::fs::read(whole.join(n)).unwrap());
        assert!(a == b, "{n} differs between the resumed and the uninterrupted export");
    }
    // A single-file USDA export cannot be resumed: a clear error that names the way that can.
    let usda = motes(&["export", "fountain", "--format", "usda", "--out", &s(&split), "--resume", &s(&ckp)]);
    assert_eq!(usda.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&usda.stderr).contains("--usd-clips"));
    // USD value clips resume like the VTP frames: every layer and the root as uninterrupted.
    let (split, whole) = (d.join("clips-split"), d.join("clips-whole"));
    let ckp = d.join("clips.ckp");
    let run = |out: &Path, duration: &str, extra: &[&str]| {
        let out = s(out);
        let mut args = vec!["export", "fountain", "--format", "usda", "--usd-clips", "--out", &out];
        args.extend(["--duration", duration, "-q"]);
        args.extend_from_slice(extra);
        let o = motes(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run(&split, "0.2", &["--checkpoint-every", "2", "--checkpoint", &s(&ckp)]);
    run(&split, "0.5", &["--resume", &s(&ckp)]);
    run(&whole, "0.5", &[]);
    let names = [
        "fountain.usda",
        "fountain.manifest.usda",
        "fountain.clips/fountain.00015.usda",
        "fountain.clips/fountain.00003.usda",
    ];
    for name in names {
        let (a, b) = (std::fs::read(split.join(name)).unwrap(), std::fs::read(whole.join(name)).unwrap());
        assert!(a == b, "{name} differs between the resumed and the uninterrupted export");
    }
}

/// Houdini's classic `.geo`, read back by the grammar SideFX documents: the header's counts,
/// the attribute dictionary, one line `x y z 1 (values)` per point.
#[test]
fn issue_23_houdini_geo_frames_hold_every_particle_with_houdinis_attributes() {
    let d = temp_dir("geo");
    export("geo", &d);
    let files = frames(&d, "geo");
    assert_eq!(files.len(), 6);
    let text = std::fs::read_to_string(files.last().unwrap()).unwrap();
    let scene = fountain_after_one_second();
    let p = scene.system.particles();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("PGEOMETRY V5"));
    assert_eq!(lines.next().unwrap(), format!("NPoints {} NPrims 0", p.len()));
    assert_eq!(lines.next(), Some("NPointGroups 0 NPrimGroups 0"));
    let counts = lines.next().unwrap();
    let attribs: usize = counts.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert_eq!(lines.next(), Some("PointAttrib"));
    // Name, size, type, default; an index attribute lists its strings instead.
    let mut layout: Vec<(String, usize)> = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for _ in 0..attribs {
        let l: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        let size: usize = l[1].parse().unwrap();
        if l[2] == "index" {
            names = l[4..].iter().map(|s| s.to_string()).collect();
        } else {
            assert_eq!(l.len(), 3 + size, "the default has {size} values: {l:?}");
        }
        layout.push((l[0].to_string(), size));
    }
    for want in ["Cd", "Alpha", "pscale", "v", "age", "life", "mass", "id", "emitter"] {
        assert!(layout.iter().any(|(n, _)| n == want), "{want} missing");
    }
    assert_eq!(names, ["jet"]);
    let width: usize = layout.iter().map(|a| a.1).sum();
    for i in 0..p.len() {
        let l = lines.next().unwrap();
        let (xyz, rest) = l.split_once(" (").unwrap();
        let xyz: Vec<f32> = xyz.split_whitespace().map(|v| v.parse().unwrap()).collect();
        assert_eq!(&xyz[..3], &p.positions()[i].to_array());
        assert_eq!(xyz[3], 1.0, "the homogeneous w");
        let values: Vec<&str> = rest.trim_end_matches(')').split_whitespace().collect();
        assert_eq!(values.len(), width);
        let at = |name: &str| {
            let k: usize = layout.iter().take_while(|(n, _)| n != name).map(|a| a.1).sum();
            values[k]
        };
        assert_eq!(at("Cd").parse::<f32>().unwrap(), p.colors()[i].x);
        assert_eq!(at("pscale").parse::<f32>().unwrap(), 0.5 * p.sizes()[i]);
        assert_eq!(at("id").parse::<u64>().unwrap(), p.ids()[i]);
        assert_eq!(names[at("emitter").parse::<usize>().unwrap()], "jet");
    }
    assert_eq!(lines.next(), Some("beginExtra"));
    assert_eq!(lines.next(), Some("endExtra"));
}
