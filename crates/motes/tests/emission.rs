//! Emitters: birth statistics, bursts, limits, sub-step emission, inherited velocity.

use motes::prelude::*;

fn system(dt: f32, seed: u64, capacity: usize) -> ParticleSystem {
    ParticleSystem::new(Settings { dt: dt as f64, seed, capacity, parallel: false, ..Default::default() })
}

/// Births per step are Poisson: over 10⁴ steps the counts have mean and variance rate·Δt,
/// within three standard errors.
#[test]
fn births_per_step_are_poisson() {
    let (rate, dt) = (1000.0f32, 0.01f32);
    let mut sys = system(dt, 5, 1000);
    sys.emitters.push(Emitter { rate: rate.into(), lifetime: Distribution::Constant(1e-4), ..Default::default() });
    let counts: Vec<f64> = (0..10_000).map(|_| sys.step().unwrap().born as f64).collect();
    let n = counts.len() as f64;
    let lambda = (rate * dt) as f64;
    let mean = counts.iter().sum::<f64>() / n;
    let var = counts.iter().map(|c| (c - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let se_mean = (lambda / n).sqrt();
    // Var(s²) for a Poisson sample: (μ₄ − σ⁴)/n with μ₄ = λ + 3λ².
    let se_var = ((lambda + 2.0 * lambda * lambda) / n).sqrt();
    assert!((mean - lambda).abs() < 3.0 * se_mean, "mean {mean} vs {lambda} (se {se_mean})");
    assert!((var - lambda).abs() < 3.0 * se_var, "variance {var} vs {lambda} (se {se_var})");
}

/// Counts per whole second at Δt = 1/30 and 1/240 of the same rate.
fn counts_per_second(dt_inv: u32, seconds: usize, seed: u64) -> Vec<f64> {
    let mut sys = system(1.0 / dt_inv as f32, seed, 1000);
    sys.emitters.push(Emitter { rate: 50.0.into(), lifetime: Distribution::Constant(1e-4), ..Default::default() });
    (0..seconds).map(|_| (0..dt_inv).map(|_| sys.step().unwrap().born as f64).sum()).collect()
}

/// The number emitted over one second does not depend on the step: at Δt = 1/30 and 1/240 the
/// counts have the Poisson mean and variance, and a two-sample Kolmogorov–Smirnov test does not
/// tell them apart.
#[test]
fn one_second_counts_do_not_depend_on_the_step() {
    let seconds = 1500;
    let a = counts_per_second(30, seconds, 1);
    let b = counts_per_second(240, seconds, 2);
    let lambda = 50.0f64;
    let n = seconds as f64;
    for c in [&a, &b] {
        let mean = c.iter().sum::<f64>() / n;
        let var = c.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        assert!((mean - lambda).abs() < 3.0 * (lambda / n).sqrt(), "mean {mean}");
        assert!((var - lambda).abs() < 3.0 * ((lambda + 2.0 * lambda * lambda) / n).sqrt(), "variance {var}");
    }
    // KS statistic on the empirical distributions; the 1 % critical value is 1.63·√(2/n).
    let cdf = |c: &[f64], x: f64| c.iter().filter(|&&v| v <= x).count() as f64 / c.len() as f64;
    let d = (0..120).map(|k| (cdf(&a, k as f64) - cdf(&b, k as f64)).abs()).fold(0.0, f64::max);
    assert!(d < 1.63 * (2.0 / n).sqrt(), "KS distance {d}");
}

/// Bursts emit exactly their count, at their times, for their number of cycles.
#[test]
fn bursts_emit_their_counts() {
    let mut sys = system(0.01, 3, 10_000);
    sys.emitters.push(Emitter {
        bursts: vec![Burst { time: 0.05, count: 100, interval: 0.25, cycles: 3 }],
        lifetime: Distribution::Constant(10.0),
        ..Default::default()
    });
    let mut born_at = vec![];
    for k in 0..100 {
        let born = sys.step().unwrap().born;
        if born > 0 {
            born_at.push((k, born));
        }
    }
    assert_eq!(born_at, vec![(5, 100), (30, 100), (55, 100)]);
    // Burst particles are born at the burst time exactly.
    assert!(sys.particles().births().iter().take(100).all(|&b| (b - 0.05).abs() < 1e-6));
}

/// An emitter never has more than its maximum alive; the system never more than its capacity.
#[test]
fn max_alive_and_capacity_are_limits() {
    let mut sys = system(0.01, 4, 300);
    sys.emitters.push(Emitter {
        rate: 10_000.0.into(),
        max_alive: Some(120),
        lifetime: 0.5.into(),
        ..Default::default()
    });
    sys.emitters.push(Emitter { rate: 10_000.0.into(), lifetime: 0.5.into(), ..Default::default() });
    for _ in 0..200 {
        sys.step().unwrap();
        let of_first = sys.particles().tags().iter().filter(|&&t| t == 0).count();
        assert!(of_first <= 120);
        assert!(sys.particles().len() <= 300);
        assert_eq!(sys.emitter_state(0).unwrap().alive, of_first);
    }
    assert!(sys.emitter_state(1).unwrap().dropped > 0);
}

/// Sub-step emission: a fast-moving emitter leaves each particle where the emitter was at its
/// birth time (a continuous stream, not a clump per step), and a newborn is advanced only for
/// the rest of the step.
#[test]
fn fast_emitter_leaves_a_continuous_stream() {
    let speed = 120.0f32; // m/s along x
    let mut sys = system(1.0 / 30.0, 9, 10_000);
    sys.emitters.push(Emitter {
        transform: AnimatedTransform {
            translation: Curve::keys([(0.0, Vec3::ZERO), (10.0, Vec3::new(10.0 * speed, 0.0, 0.0))]),
            ..Default::default()
        },
        speed: 0.0.into(),
        rate: 3000.0.into(),
        lifetime: 100.0.into(),
        ..Default::default()
    });
    for _ in 0..10 {
        sys.step().unwrap();
    }
    let p = sys.particles();
    for (x, b) in p.positions().iter().zip(p.births()) {
        assert!((x.x - speed * b).abs() < 1e-3, "particle at {} born at {b} (emitter at {})", x.x, speed * b);
    }
    // The stream has no gaps: sorted positions are spaced far less than one step of travel.
    let mut xs: Vec<f32> = p.positions().iter().map(|x| x.x).collect();
    xs.sort_by(f32::total_cmp);
    let widest = xs.windows(2).map(|w| w[1] - w[0]).fold(0.0, f32::max);
    assert!(widest < 0.5 * speed / 30.0, "gap of {widest} m in the stream");
}

/// Newborns inherit the emitter's velocity and move with it for the rest of their birth step.
#[test]
fn inherited_velocity_and_partial_step() {
    let speed = 30.0f32;
    let mut sys = system(0.05, 2, 10_000);
    sys.emitters.push(Emitter {
        transform: AnimatedTransform {
            translation: Curve::keys([(0.0, Vec3::ZERO), (100.0, Vec3::new(100.0 * speed, 0.0, 0.0))]),
            ..Default::default()
        },
        speed: 0.0.into(),
        inherit_velocity: 1.0,
        rate: 2000.0.into(),
        ..Default::default()
    });
    sys.step().unwrap();
    let p = sys.particles();
    assert!(p.len() > 50);
    for (x, v) in p.positions().iter().zip(p.velocities()) {
        assert!((v.x - speed).abs() < 1e-4);
        // Born at the emitter, then carried with it: all at the emitter's position now.
        assert!((x.x - speed * 0.05).abs() < 1e-4, "at {}", x.x);
    }
}

/// Initial attributes follow their distributions, and colour over emitter time follows its
/// curve ("average and variance functions over time").
#[test]
fn attributes_follow_distributions_and_curves() {
    let mut sys = system(0.01, 8, 100_000);
    sys.emitters.push(Emitter {
        rate: 20_000.0.into(),
        speed: Distribution::uniform(5.0, 1.0),
        lifetime: Distribution::normal(3.0, 0.25),
        size: Distribution::Uniform { mean: Curve::keys([(0.0, 0.1), (1.0, 0.3)]), range: 0.0.into() },
        ..Default::default()
    });
    for _ in 0..100 {
        sys.step().unwrap();
    }
    let p = sys.particles();
    let n = p.len() as f64;
    let speeds: Vec<f64> = p.velocities().iter().map(|v| v.length() as f64).collect();
    assert!(speeds.iter().all(|&s| (4.0 - 1e-4..=6.0 + 1e-4).contains(&s)));
    let mean_life = p.lifetimes().iter().map(|&l| l as f64).sum::<f64>() / n;
    assert!((mean_life - 3.0).abs() < 3.0 * 0.25 / n.sqrt());
    for (s, b) in p.sizes().iter().zip(p.births()) {
        assert!((s - (0.1 + 0.2 * b)).abs() < 1e-5, "size {s} at birth {b}");
    }
}
