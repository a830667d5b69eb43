//! `motes run`'s diagnostics log (issue 5): the conserved quantities a scene asks for, in a CSV
//! that other tools read, with the physics checked: the fcc lattice's potential energy per atom,
//! energy and momentum conserved by an NVE melt, Barnes–Hut's potential, rows kept up to a
//! blow-up, bad settings refused.

use std::path::{Path, PathBuf};
use std::process::Command;

fn motes(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_motes")).current_dir(dir).args(args).output().unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("motes-diag-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The log's rows as numbers, after checking its header (LAMMPS's thermo names, issue 13), as
/// `step, time, alive, ke, pe, etotal, px, py, pz, lx, ly, lz`.
fn rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 14, "{header:?}");
    let names: Vec<&str> = header.iter().map(|h| h.split(' ').next().unwrap()).collect();
    assert_eq!(
        names,
        ["step", "time", "alive", "temp", "pe", "ke", "etotal", "press", "px", "py", "pz", "lx", "ly", "lz"]
    );
    let pick = [0, 1, 2, 5, 4, 6, 8, 9, 10, 11, 12, 13];
    lines
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            pick.iter().map(|&k| v[k].parse::<f64>().unwrap()).collect()
        })
        .collect()
}

/// Nothing but `keep` in `dir` (no temporary left behind).
fn only(dir: &Path, keep: &[&str]) {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    names.sort();
    let mut want: Vec<String> = keep.iter().map(|s| s.to_string()).collect();
    want.sort();
    assert_eq!(names, want);
}

const MELT: &str = r#"[simulation]
dt = 0.002
duration = 0.4
capacity = 256

[[interaction]]
pair = { law = { lennard_jones = { epsilon = 1.0, sigma = 1.0 } }, cutoff = 2.5, skin = 0.3, fcc = { cells = 4, density = 0.8442, temperature = 1.44 } }

[diagnostics]
file = "energy.csv"
every = 5
"#;

/// A 256-atom melt from the scene's `[diagnostics]`: the first row is the perfect fcc lattice
/// (potential −6.7733 per atom at density 0.8442 and cutoff 2.5σ, the value under LAMMPS's
/// −4.6134 total; kinetic 3/2·T·(N − 1)/N), then a row every 5 steps, the momentum staying
/// zero. The energy the log reports behaves as symplectic Euler's should: its error is first
/// order (about halved when Δt is halved, with the shifted potential so that no pair's
/// crossing of the cutoff adds a jump) and bounded (back near the start after the crystal has
/// melted, the fast transient in which the error peaks).
#[test]
fn issue_5_a_scene_logs_its_energies_and_momenta() {
    let d = temp_dir("melt");
    std::fs::write(d.join("melt.toml"), MELT).unwrap();
    let out = motes(&d, &["run", "melt.toml", "-q"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    only(&d, &["melt.toml", "energy.csv"]);
    let r = rows(&d.join("energy.csv"));
    assert_eq!(r.len(), 200 / 5 + 1, "a row before the first step, then every 5 of 200 steps");
    assert_eq!((r[0][0], r[1][0], r[40][0]), (0.0, 5.0, 200.0));
    let n = 256.0;
    let (u0, k0) = (r[0][4] / n, r[0][3] / n);
    assert!((u0 - -6.7733).abs() < 2e-3, "lattice potential {u0} per atom");
    assert!((k0 - 1.5 * 1.44 * (n - 1.0) / n).abs() < 1e-3, "kinetic {k0} per atom at T = 1.44");
    assert!(r.last().unwrap()[4] / n > u0 + 0.5, "the crystal melts: potential {} per atom", r.last().unwrap()[4] / n);
    for row in &r {
        assert!((row[5] - (row[3] + row[4])).abs() < 1e-9 * row[5].abs(), "total = kinetic + potential");
        assert!(row[6..9].iter().all(|p| p.abs() < 1e-3), "momentum {:?}", &row[6..9]);
        assert!(row[9..12].iter().all(|l| l.is_finite()));
    }

    // The energy error against the step, shifted potential, a row every step.
    let error = |dt: &str| {
        let text = MELT
            .replace("sigma = 1.0 }", "sigma = 1.0, shift = true }")
            .replace("dt = 0.002", &format!("dt = {dt}"))
            .replace("every = 5", "every = 1");
        std::fs::write(d.join("shifted.toml"), text).unwrap();
        assert!(motes(&d, &["run", "shifted.toml", "-q"]).status.success());
        let r = rows(&d.join("energy.csv"));
        let e0 = r[0][5];
        let worst = r.iter().map(|row| (row[5] - e0).abs() / n).fold(0.0, f64::max);
        (worst, (r.last().unwrap()[5] - e0).abs() / n)
    };
    let ((coarse, _), (fine, fine_end)) = (error("0.002"), error("0.001"));
    println!(
        "largest energy error per atom: {coarse:.2e} at Δt = 0.002, {fine:.2e} at 0.001 (at the end {fine_end:.1e})"
    );
    assert!((1.6..2.6).contains(&(coarse / fine)), "first order: {coarse:e} then {fine:e}");
    assert!(fine < 0.03 && fine_end < 0.1 * fine, "bounded: largest {fine:e}, at the end {fine_end:e}");

    // The command line overrides the scene's file and interval.
    let out = motes(
        &d,
        &[
            "run",
            "melt.toml",
            "-q",
            "--duration",
            "0.1",
            "--fps",
            "10",
            "--diagnostics",
            "other.csv",
            "--diagnostics-every",
            "2",
        ],
    );
    assert!(out.status.success());
    assert_eq!(rows(&d.join("other.csv")).len(), 50 / 2 + 1, "50 steps, a row every 2");
}

/// Barnes–Hut's potential in the log: negative, of the size of the direct sum's −G·M²/(2R)-ish
/// scale, and the total energy of a small galaxy conserved to a percent over its first steps.
#[test]
fn issue_5_the_galaxy_logs_its_tree_potential() {
    let d = temp_dir("galaxy");
    let text = motes_scene::builtin("galaxy")
        .unwrap()
        .replace("bodies = 6000", "bodies = 300")
        .replace("bodies = 4000", "bodies = 200");
    std::fs::write(d.join("g.toml"), text).unwrap();
    let out =
        motes(&d, &["run", "g.toml", "-q", "--duration", "0.5", "--diagnostics", "g.csv", "--diagnostics-every", "10"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r = rows(&d.join("g.csv"));
    assert!(r.len() > 3);
    let (k0, u0) = (r[0][3], r[0][4]);
    assert!(u0 < 0.0 && k0 > 0.0, "kinetic {k0}, potential {u0}");
    // Circular orbits: the virial ratio 2K/|U| near 1 (central masses dominate).
    assert!((0.5..1.5).contains(&(2.0 * k0 / -u0)), "virial ratio {}", 2.0 * k0 / -u0);
    let e0 = r[0][5];
    for row in &r {
        assert!((row[5] - e0).abs() < 0.01 * e0.abs(), "total energy {} → {}", e0, row[5]);
    }
}

/// A run that blows up keeps its log up to the last good step (what went wrong is in it); bad
/// settings are refused before anything is written.
#[test]
fn issue_5_the_log_survives_a_blow_up_and_bad_settings_are_refused() {
    let d = temp_dir("bad");
    std::fs::write(
        d.join("stiff.toml"),
        "[simulation]\ndt = 0.5\nintegrator = \"euler\"\nduration = 400\n\n[[emitter]]\nbursts = [{ count = 1 }]\nlifetime = inf\nspeed = 1\n\n[[force]]\nlinear_drag = 50\n\n[diagnostics]\nfile = \"blow.csv\"\n",
    )
    .unwrap();
    let out = motes(&d, &["run", "stiff.toml", "-q"]);
    assert_eq!(out.status.code(), Some(1));
    let r = rows(&d.join("blow.csv"));
    assert!(r.len() >= 2, "{} rows", r.len());
    let kinetic: Vec<f64> = r.iter().map(|row| row[3]).collect();
    assert!(kinetic.windows(2).skip(1).all(|w| w[1] > w[0]), "the runaway is in the log: {kinetic:?}");
    only(&d, &["stiff.toml", "blow.csv"]);

    let out = motes(&d, &["run", "stiff.toml", "--diagnostics", "x.csv", "--diagnostics-every", "0"]);
    assert_eq!(out.status.code(), Some(2));
    let out = motes(&d, &["run", "stiff.toml", "-q", "--diagnostics", "no/such/dir/x.csv"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("diagnostics log"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(d.join("zero.toml"), "[simulation]\nduration = 1\n\n[diagnostics]\nfile = \"z.csv\"\nevery = 0\n")
        .unwrap();
    let out = motes(&d, &["run", "zero.toml"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("zero.toml:6:9") && err.contains("at least 1"), "{err}");
    only(&d, &["stiff.toml", "blow.csv", "zero.toml"]);
}

/// A run resumed from a checkpoint continues bit for bit even while a pair law keeps the store
/// in cell order (it reorders on a schedule of the step count, which the checkpoint holds, not
/// on its neighbour list's history, which it does not), and its diagnostics log continues the
/// earlier one: the same file as an uninterrupted run's.
#[test]
fn issue_5_a_resumed_run_with_reordering_continues_bit_for_bit_and_so_does_its_log() {
    let d = temp_dir("resume");
    std::fs::write(
        d.join("cloud.toml"),
        r#"[simulation]
dt = 0.008333333
duration = 0.5
fps = 20
capacity = 2500

[[emitter]]
shape = { box = { half = [1, 1, 1] } }
bursts = [{ count = 2500 }]
lifetime = inf
speed = { mean = 0.5, range = 0.5 }

[[interaction]]
pair = { law = { inverse_square = { k = 0.001, softening = 0.01 } }, cutoff = 0.2, skin = 0.02 }
"#,
    )
    .unwrap();
    let run = |args: &[&str]| {
        let mut all = vec!["run", "cloud.toml", "-q", "--diagnostics-every", "4"];
        all.extend_from_slice(args);
        let out = motes(&d, &all);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    };
    run(&["--diagnostics", "full.csv", "--checkpoint-every", "1000", "--checkpoint", "full.ckp"]);
    // 5 frames = 30 steps, then resumed (not on a row of the log's 4; with this thin skin the
    // store is put in cell order every step, permutations and all).
    run(&["--duration", "0.25", "--diagnostics", "half.csv", "--checkpoint-every", "3", "--checkpoint", "half.ckp"]);
    run(&[
        "--resume",
        "half.ckp",
        "--diagnostics",
        "half.csv",
        "--checkpoint-every",
        "1000",
        "--checkpoint",
        "half.ckp",
    ]);
    let (a, b) = (std::fs::read(d.join("full.ckp")).unwrap(), std::fs::read(d.join("half.ckp")).unwrap());
    assert!(a == b, "the resumed run's final state differs from the uninterrupted run's");
    let (a, b) =
        (std::fs::read_to_string(d.join("full.csv")).unwrap(), std::fs::read_to_string(d.join("half.csv")).unwrap());
    assert_eq!(rows(&d.join("full.csv")).len(), 60 / 4 + 1);
    assert_eq!(a, b, "the resumed log is the uninterrupted one");
    // The scene's log can be switched off; a folder is no file name.
    let out = motes(&d, &["run", "cloud.toml", "-q", "--duration", "0.05", "--no-diagnostics"]);
    assert!(out.status.success());
    std::fs::create_dir_all(d.join("folder")).unwrap();
    let out = motes(&d, &["run", "cloud.toml", "-q", "--diagnostics", "folder"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is a folder"));
}
