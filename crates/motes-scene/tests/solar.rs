//! A solar system from orbital elements (issue 19): bodies set on Keplerian orbits about the Sun
//! in a scene file, integrated in f64 with velocity Verlet under direct gravity, go round in the
//! periods Kepler's third law gives, to 1e-4.

const SCENE: &str = r#"
[simulation]
dt = 0.001            # years
duration = 12.0
precision = "f64"
integrator = "velocity-verlet"
capacity = 10

# Units: astronomical units, years, solar masses, so G = 4π².
[[interaction]]
tree_gravity = { g = 39.47841760435743, theta = 0.0, softening = 0.0, accuracy = "exact", orbits = { central_mass = 1.0, bodies = [
    { mass = 3.0035e-6, a = 1.0, e = 0.0167, node_deg = -11.26, peri_deg = 114.2, anomaly_deg = 358.6 },
    { mass = 3.227e-7, a = 1.5237, e = 0.0934, i_deg = 1.85, node_deg = 49.6, peri_deg = 286.5, anomaly_deg = 19.4 },
    { mass = 9.5479e-4, a = 5.2026, e = 0.0489, i_deg = 1.30, node_deg = 100.5, peri_deg = 273.9, anomaly_deg = 20.0 },
] } }
"#;

#[test]
fn issue_19_planets_set_from_elements_keep_keplers_periods() {
    let scene = motes_scene::load_str("solar.toml", SCENE, None).unwrap_or_else(|e| panic!("{}", e.plain()));
    let mut sys = scene.system;
    let g = 4.0 * std::f64::consts::PI * std::f64::consts::PI;
    let (masses, axes) = ([3.0035e-6, 3.227e-7, 9.5479e-4], [1.0, 1.5237, 5.2026]);
    // Heliocentric angle in the reference plane (xz, +y north) of body k, unwrapped.
    let angle = |sys: &motes::ParticleSystem, k: usize| {
        let x = sys.particles().positions64().unwrap();
        let r = x[k + 1] - x[0];
        (-r.z).atan2(r.x)
    };
    let mut last: [f64; 3] = std::array::from_fn(|k| angle(&sys, k));
    let mut turned = [0.0f64; 3];
    let mut period = [None::<f64>; 3];
    let dt = sys.settings.dt;
    for step in 1..=12_000 {
        sys.step().unwrap();
        for k in 0..3 {
            let a = angle(&sys, k);
            let mut d = a - last[k];
            if d < -std::f64::consts::PI {
                d += std::f64::consts::TAU;
            }
            if d > std::f64::consts::PI {
                d -= std::f64::consts::TAU;
            }
            // The step in which the turn passes 2π: interpolated within it.
            if period[k].is_none() && turned[k] + d >= std::f64::consts::TAU {
                let frac = (std::f64::consts::TAU - turned[k]) / d;
                period[k] = Some((step as f64 - 1.0 + frac) * dt);
            }
            turned[k] += d;
            last[k] = a;
        }
    }
    for k in 0..3 {
        let kepler = motes_interact::orbits::period(g * (1.0 + masses[k]), axes[k]);
        let p = period[k].expect("a whole orbit in 12 years");
        let err = (p - kepler).abs() / kepler;
        eprintln!("body {}: period {p:.6} yr, Kepler {kepler:.6} yr, relative difference {err:.1e}", k + 1);
        assert!(err < 1e-4, "body {}: {p} yr against Kepler's {kepler} yr", k + 1);
    }
}

/// A planet with a moon: the elements given are those of the pair's barycentre, which keeps
/// Kepler's period (the Earth alone does not: it wobbles about the barycentre every month).
#[test]
fn issue_19_a_planet_and_its_moon_go_round_as_their_barycentre() {
    let text = r#"
[simulation]
dt = 0.0001
duration = 1.1
precision = "f64"
integrator = "velocity-verlet"
capacity = 4

[[interaction]]
tree_gravity = { g = 39.47841760435743, theta = 0.0, softening = 0.0, accuracy = "exact", orbits = { central_mass = 1.0, bodies = [
    { mass = 3.003e-6, a = 1.0, e = 0.0167, peri_deg = 114.2, anomaly_deg = 358.6 },
    { mass = 3.694e-8, a = 0.00257, e = 0.0549, i_deg = 5.1, anomaly_deg = 135.3, around = 1 },
] } }
"#;
    let mut sys = motes_scene::load_str("moon.toml", text, None).unwrap_or_else(|e| panic!("{}", e.plain())).system;
    let (me, mm) = (3.003e-6, 3.694e-8);
    let angle = |sys: &motes::ParticleSystem| {
        let x = sys.particles().positions64().unwrap();
        let r = (x[1] * me + x[2] * mm) / (me + mm) - x[0];
        (-r.z).atan2(r.x)
    };
    let (mut last, mut turned, mut period) = (angle(&sys), 0.0, None);
    for step in 1..=11_000 {
        sys.step().unwrap();
        let a = angle(&sys);
        let d = (a - last + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        if period.is_none() && turned + d >= std::f64::consts::TAU {
            period = Some((step as f64 - 1.0 + (std::f64::consts::TAU - turned) / d) * sys.settings.dt);
        }
        turned += d;
        last = a;
    }
    let g = 4.0 * std::f64::consts::PI * std::f64::consts::PI;
    let kepler = motes_interact::orbits::period(g * (1.0 + me + mm), 1.0);
    let err = (period.expect("a year in 1.1") - kepler).abs() / kepler;
    assert!(err < 1e-4, "the Earth–Moon barycentre's year is off by {err:.1e}");
    // And the whole system does not drift: its momentum is zero.
    let p = sys.particles();
    let momentum: motes::DVec3 =
        p.velocities64().unwrap().iter().zip(p.masses64().unwrap()).map(|(v, m)| *v * *m).sum();
    assert!(momentum.length() < 1e-15, "momentum {momentum}");
}
