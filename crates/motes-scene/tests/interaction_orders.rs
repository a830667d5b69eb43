//! Issue 13: forces between particles are evaluated at every derivative evaluation of the
//! integrator, so each explicit integrator keeps its order with interactions. Measured from
//! scene files (a Kepler orbit of two bodies under the pair law `gravity`, read from an
//! `[initial]` CSV) and from a spring pair, against closed forms.

use motes::prelude::*;
use motes_interact::in_system::SpringInteraction;
use motes_interact::springs::{Air, Spring};

/// Least-squares slope of log(err) against log(dt).
fn slope(dts: &[f64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = dts.iter().map(|d| d.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    num / den
}

/// Relative position and velocity of a Kepler orbit (μ = 1, a = 1, eccentricity `e`, at
/// pericentre on +x at t = 0, moving towards +y) at time `t`.
fn kepler(e: f64, t: f64) -> ([f64; 2], [f64; 2]) {
    let m = t.rem_euclid(std::f64::consts::TAU);
    let mut big_e = if e > 0.8 { std::f64::consts::PI } else { m };
    for _ in 0..50 {
        big_e -= (big_e - e * big_e.sin() - m) / (1.0 - e * big_e.cos());
    }
    let b = (1.0 - e * e).sqrt();
    let rate = 1.0 / (1.0 - e * big_e.cos());
    ([big_e.cos() - e, b * big_e.sin()], [-big_e.sin() * rate, b * big_e.cos() * rate])
}

/// A scene: two bodies of 0.5 each (G = 1, so μ = 1) on an e = 0.5 orbit, from a CSV.
fn kepler_scene(dir: &std::path::Path, integrator: &str, dt: f64) -> motes_scene::Scene {
    let e = 0.5f64;
    let (rp, vp) = (1.0 - e, ((1.0 + e) / (1.0 - e)).sqrt());
    let csv = format!(
        "x,y,z,vx,vy,vz,mass\n{},0,0,0,{},0,0.5\n{},0,0,0,{},0,0.5\n",
        0.5 * rp,
        0.5 * vp,
        -0.5 * rp,
        -0.5 * vp
    );
    std::fs::write(dir.join("kepler.csv"), csv).unwrap();
    let text = format!(
        "[simulation]\ndt = {dt:e}\nintegrator = \"{integrator}\"\ncapacity = 2\n\n[initial]\nfile = \"kepler.csv\"\n\n\
         [[interaction]]\npair = {{ law = {{ gravity = {{ g = 1, softening = 0 }} }} }}\n"
    );
    motes_scene::load_str("kepler.toml", &text, Some(dir.to_path_buf())).expect("the Kepler scene loads")
}

/// Error in relative position and velocity after `orbits` orbits at `steps_per_orbit`.
fn kepler_error(dir: &std::path::Path, integrator: &str, steps_per_orbit: u32, orbits: f64) -> f64 {
    let dt = std::f64::consts::TAU / steps_per_orbit as f64;
    let mut scene = kepler_scene(dir, integrator, dt);
    let sys = &mut scene.system;
    for _ in 0..(steps_per_orbit as f64 * orbits).round() as u64 {
        sys.step().expect("the orbit does not blow up");
    }
    let p = sys.particles();
    let i0 = p.index_of(motes::ParticleId(0)).unwrap();
    let i1 = p.index_of(motes::ParticleId(1)).unwrap();
    let r = (p.positions()[i0] - p.positions()[i1]).as_dvec3();
    let v = (p.velocities()[i0] - p.velocities()[i1]).as_dvec3();
    let (rx, vx) = kepler(0.5, sys.time());
    ((r.x - rx[0]).powi(2) + (r.y - rx[1]).powi(2) + (v.x - vx[0]).powi(2) + (v.y - vx[1]).powi(2)).sqrt()
}

/// Orders of convergence with the pair law `gravity` for every explicit integrator (Kepler,
/// e = 0.5, 0.7 of a period, through the pericentre and past the apocentre): Euler, symplectic
/// Euler and the lecture's midpoint 1, Heun and velocity Verlet 2, RK4 4, each within ±0.2.
/// Before issue 13 the pair forces were held at the step's start and Heun, velocity Verlet
/// and RK4 measured about 1. Steps are chosen so that the errors stand well above the f32
/// state's rounding.
#[test]
fn issue_13_every_integrator_keeps_its_order_on_a_kepler_orbit_from_a_scene_file() {
    let dir = std::env::temp_dir().join(format!("motes-kepler-orders-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases: [(&str, f64, &[u32]); 6] = [
        ("euler", 1.0, &[10_000, 20_000, 40_000]),
        ("symplectic-euler", 1.0, &[1_000, 2_000, 4_000]),
        ("midpoint", 1.0, &[1_000, 2_000, 4_000]),
        ("heun", 2.0, &[250, 500, 1_000]),
        ("velocity-verlet", 2.0, &[250, 500, 1_000]),
        ("rk4", 4.0, &[100, 140, 200]),
    ];
    for (integrator, order, steps) in cases {
        let dts: Vec<f64> = steps.iter().map(|&n| std::f64::consts::TAU / n as f64).collect();
        let errs: Vec<f64> = steps.iter().map(|&n| kepler_error(&dir, integrator, n, 0.7)).collect();
        let p = slope(&dts, &errs);
        eprintln!("{integrator}: measured order {p:.3} (errors {errs:?})");
        assert!((p - order).abs() <= 0.2, "{integrator}: measured order {p:.3}, expected {order} (errors {errs:?})");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Error of a spring pair (k = 50 N/m, m = 0.2 kg each, rest 1 m, released 0.2 m stretched)
/// at t = 2 s against x(t) = rest + A·cos(ωt), ω = √(2k/m).
fn spring_error(integrator: Integrator, dt: f64) -> f64 {
    let (k, m, rest, amp) = (50.0f64, 0.2f32, 1.0f64, 0.2f64);
    let mut sys = ParticleSystem::new(Settings { dt, integrator, capacity: 2, ..Default::default() });
    let half = (0.5 * (rest + amp)) as f32;
    let a = sys.add_particle(NewParticle { position: Vec3::new(-half, 0.0, 0.0), mass: m, ..Default::default() });
    let b = sys.add_particle(NewParticle { position: Vec3::new(half, 0.0, 0.0), mass: m, ..Default::default() });
    let spring = Spring { a: a.unwrap().0 as u32, b: b.unwrap().0 as u32, rest, ks: k, kd: 0.0 };
    sys.interactions.push(Box::new(SpringInteraction::new(vec![spring], vec![], vec![], Air::default(), None)));
    let steps = (2.0 / dt).round() as usize;
    for _ in 0..steps {
        sys.step().unwrap();
    }
    let w = (2.0 * k / m as f64).sqrt();
    let t = sys.time();
    let p = sys.particles();
    let sep = (p.positions()[1].x - p.positions()[0].x) as f64;
    let rate = (p.velocities()[1].x - p.velocities()[0].x) as f64;
    let (x, v) = (rest + amp * (w * t).cos(), -amp * w * (w * t).sin());
    ((sep - x).powi(2) + ((rate - v) / w).powi(2)).sqrt()
}

/// Orders of convergence with a spring between two particles (an interaction, not a field).
#[test]
fn issue_13_every_integrator_keeps_its_order_with_a_spring_interaction() {
    let cases: [(Integrator, f64, &[f64]); 6] = [
        (Integrator::Euler, 1.0, &[2e-5, 1e-5, 5e-6]),
        (Integrator::SymplecticEuler, 1.0, &[2e-4, 1e-4, 5e-5]),
        (Integrator::Midpoint, 1.0, &[2e-4, 1e-4, 5e-5]),
        (Integrator::Heun, 2.0, &[2e-3, 1e-3, 5e-4]),
        (Integrator::VelocityVerlet, 2.0, &[2e-3, 1e-3, 5e-4]),
        (Integrator::Rk4, 4.0, &[2e-2, 1e-2, 5e-3]),
    ];
    for (integ, order, dts) in cases {
        assert_eq!(order, f64::from(integ.order()), "{integ:?} declares the order it shows");
        let errs: Vec<f64> = dts.iter().map(|&dt| spring_error(integ, dt)).collect();
        let p = slope(dts, &errs);
        eprintln!("{integ:?}: measured order {p:.3} (errors {errs:?})");
        assert!((p - order).abs() <= 0.2, "{integ:?}: measured order {p:.3}, expected {order} (errors {errs:?})");
    }
}

/// The Kepler scene in f64 (`precision = "f64"`): two bodies from the CSV, kept exactly.
fn kepler_f64(dir: &std::path::Path, steps_per_orbit: u32) -> motes_scene::Scene {
    let text = format!(
        "[simulation]\nprecision = \"f64\"\ndt = {:e}\nintegrator = \"velocity-verlet\"\ncapacity = 2\n\n[initial]\nfile = \"kepler.csv\"\n\n\
         [[interaction]]\npair = {{ law = {{ gravity = {{ g = 1, softening = 0 }} }} }}\n",
        std::f64::consts::TAU / steps_per_orbit as f64
    );
    let e = 0.5f64;
    let (rp, vp) = (1.0 - e, ((1.0 + e) / (1.0 - e)).sqrt());
    let csv = format!(
        "x,y,z,vx,vy,vz,mass\n{:e},0,0,0,{:e},0,0.5\n{:e},0,0,0,{:e},0,0.5\n",
        0.5 * rp,
        0.5 * vp,
        -0.5 * rp,
        -0.5 * vp
    );
    std::fs::write(dir.join("kepler.csv"), csv).unwrap();
    motes_scene::load_str("kepler64.toml", &text, Some(dir.to_path_buf())).expect("the f64 Kepler scene loads")
}

/// Position error of the relative orbit and the largest energy error after 10 orbits.
fn kepler_f64_errors(dir: &std::path::Path, steps_per_orbit: u32) -> (f64, f64) {
    let mut scene = kepler_f64(dir, steps_per_orbit);
    let sys = &mut scene.system;
    let energy = |s: &mut ParticleSystem| s.diagnostics().total();
    let e0 = energy(sys);
    let mut worst = 0.0f64;
    for k in 0..10 * steps_per_orbit {
        sys.step().unwrap();
        if k % 500 == 0 {
            worst = worst.max((energy(sys) - e0).abs());
        }
    }
    let p = sys.particles();
    let (x0, x1) = (p.positions64().unwrap()[0], p.positions64().unwrap()[1]);
    let r = x0 - x1;
    let (rx, _) = kepler(0.5, sys.time());
    (((r.x - rx[0]).powi(2) + (r.y - rx[1]).powi(2)).sqrt(), worst / e0.abs())
}

/// Issue 13: a Kepler orbit (e = 0.5) from a scene file in f64 under velocity Verlet, 10
/// periods: the position error is within 1e-4 at dt = T/25,000 and falls as dt² (slope 2 ±
/// 0.2 between T/25,000 and T/50,000); the largest relative energy error stays below 1e-6 and
/// falls as dt² too. (In f32 the same orbit stalls near 1e-5: the rounding floor above.)
#[test]
fn issue_13_kepler_in_f64_from_a_scene_file_converges_as_dt_squared() {
    let dir = std::env::temp_dir().join(format!("motes-kepler-f64-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (e1, de1) = kepler_f64_errors(&dir, 25_000);
    let (e2, de2) = kepler_f64_errors(&dir, 50_000);
    let p = (e1 / e2).log2();
    eprintln!(
        "f64 Kepler, 10 orbits: error {e1:.3e} at T/25,000, {e2:.3e} at T/50,000 (order {p:.3}); energy {de1:.1e}, {de2:.1e}"
    );
    assert!(e1 < 1e-4, "position error {e1} at T/25,000");
    assert!((p - 2.0).abs() <= 0.2, "order {p}");
    assert!(de1 < 1e-6, "energy error {de1}");
    assert!((3.5..4.5).contains(&(de1 / de2)), "the energy error falls as dt² too: {de1}, {de2}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Accelerations of a softened self-gravitating cluster (G = 1), by direct summation in f64.
fn cluster_accelerations(x: &[glam::DVec3], m: &[f64], eps: f64, a: &mut [glam::DVec3]) {
    a.fill(glam::DVec3::ZERO);
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let d = x[j] - x[i];
            let r2 = d.length_squared() + eps * eps;
            let f = d / (r2 * r2.sqrt());
            a[i] += f * m[j];
            a[j] -= f * m[i];
        }
    }
}

/// The cluster's positions at t = 1 by classical RK4 at dt = 2⁻¹⁴, written here from the
/// formula alone (not motes' code): the reference.
fn cluster_reference(x0: &[glam::DVec3], m: &[f64], eps: f64) -> Vec<glam::DVec3> {
    use glam::DVec3;
    let n = x0.len();
    let (mut x, mut v) = (x0.to_vec(), vec![DVec3::ZERO; n]);
    let h = 1.0 / 16384.0;
    let mut a = vec![DVec3::ZERO; n];
    let mut xs = vec![DVec3::ZERO; n];
    let mut vs = vec![DVec3::ZERO; n];
    let (mut kx, mut kv) = (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n]);
    for _ in 0..16384 {
        kx.fill(DVec3::ZERO);
        kv.fill(DVec3::ZERO);
        xs.copy_from_slice(&x);
        vs.copy_from_slice(&v);
        for (c, w) in [(0.5, 1.0), (0.5, 2.0), (1.0, 2.0), (0.0, 1.0)] {
            cluster_accelerations(&xs, m, eps, &mut a);
            for i in 0..n {
                let (dx, dv) = (vs[i], a[i]);
                kx[i] += dx * w;
                kv[i] += dv * w;
                xs[i] = x[i] + dx * (c * h);
                vs[i] = v[i] + dv * (c * h);
            }
        }
        for i in 0..n {
            x[i] += kx[i] * (h / 6.0);
            v[i] += kv[i] * (h / 6.0);
        }
    }
    x
}

/// Issue 13: a softened 64-body cluster (a Plummer sphere at rest, G = 1, ε = 0.1) from a
/// scene file in f64, integrated to t = 1 at dt = 2⁻¹²: every body within 1e-6 of an
/// independent RK4 reference under RK4 and under velocity Verlet.
#[test]
fn issue_13_softened_cluster_in_f64_matches_the_reference() {
    let dir = std::env::temp_dir().join(format!("motes-cluster-f64-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (x0, m) = motes_interact::lattice::plummer(64, 5);
    let eps = 0.1;
    let mut csv = String::from("x,y,z,mass,id\n");
    for (k, (x, m)) in x0.iter().zip(&m).enumerate() {
        csv += &format!("{:e},{:e},{:e},{:e},{k}\n", x.x, x.y, x.z, m);
    }
    std::fs::write(dir.join("cluster.csv"), csv).unwrap();
    let reference = cluster_reference(&x0, &m, eps);
    for integrator in ["rk4", "velocity-verlet"] {
        let text = format!(
            "[simulation]\nprecision = \"f64\"\ndt = 2.44140625e-4\nintegrator = \"{integrator}\"\ncapacity = 64\n\n\
             [initial]\nfile = \"cluster.csv\"\n\n[[interaction]]\npair = {{ law = {{ gravity = {{ g = 1, softening = {eps} }} }} }}\n"
        );
        let mut scene = motes_scene::load_str("cluster.toml", &text, Some(dir.clone())).unwrap();
        let sys = &mut scene.system;
        for _ in 0..4096 {
            sys.step().unwrap();
        }
        assert_eq!(sys.time(), 1.0, "the f64 clock lands on t = 1 exactly");
        let p = sys.particles();
        let worst = (0..64)
            .map(|k| {
                let i = p.index_of(motes::ParticleId(k as u64)).unwrap();
                (p.positions64().unwrap()[i] - reference[k]).length()
            })
            .fold(0.0f64, f64::max);
        eprintln!("{integrator}: largest position error at t = 1: {worst:.3e}");
        assert!(worst < 1e-6, "{integrator}: a body is {worst} from the reference");
    }
    std::fs::remove_dir_all(&dir).ok();
}
