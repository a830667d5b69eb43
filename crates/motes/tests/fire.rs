//! Lamorlette and Foster's fire as a running system (issue 6): spine motion against its closed
//! form, break-aways only above H with α³ lifespans, fire particles that follow the density,
//! smoke above the smoke height, none inside obstacles, and resuming from a snapshot.

use motes::prelude::*;
use motes::{FireSource, Flame, SpineMotion};

fn fire_system(src: FireSource, dt: f32) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: dt as f64, seed: 9, capacity: 200_000, ..Default::default() });
    sys.fires.push(src);
    sys
}

/// Without diffusion, a spine particle of age T sits at base + w·T + b·c·(1 − e^(−T/c)) up to
/// the first-order error of the stepping, which halves with Δt.
#[test]
fn issue_6_spine_particles_follow_wind_and_cooling_buoyancy() {
    let motion = SpineMotion { wind: Vec3::new(0.2, 0.0, -0.1), buoyancy: 1.5, cooling: 0.8, diffusion: 0.0 };
    let mut errs = Vec::new();
    for dt in [0.01f32, 0.005] {
        let src =
            FireSource { flames: 1, spread: 0.0, spine_lifetime: 10.0, height: 100.0, motion, ..Default::default() };
        let mut sys = fire_system(src, dt);
        for _ in 0..(1.0 / dt).round() as usize {
            sys.step().unwrap();
        }
        let now = sys.time() as f32;
        let (base, spine) = &sys.fire_state(0).unwrap().flames[0];
        assert!(spine.points.len() > 5);
        let mut worst = 0.0f32;
        for (x, b) in spine.points.iter().zip(&spine.births) {
            let t = now - b;
            let c = motion.cooling;
            let want = *base + motion.wind * t + Vec3::Y * (motion.buoyancy * c * (1.0 - (-t / c).exp()));
            worst = worst.max((*x - want).length());
        }
        errs.push(worst);
    }
    assert!(errs[0] < 0.02, "error {} m after 1 s", errs[0]);
    assert!(errs[1] < 0.6 * errs[0], "first order: {errs:?}");
}

/// Pieces break away only from flames taller than H, they begin above H, and their lifespans
/// are α³: mean 1/4, and P(lifespan < x) = x^(1/3) (Kolmogorov–Smirnov at the 1 % level).
#[test]
fn issue_6_tops_break_away_above_h_with_alpha_cubed_lifespans() {
    let src = FireSource { flames: 12, height: 0.5, break_rate: 20.0, samples: 10, ..Default::default() };
    let h = src.height;
    let mut sys = fire_system(src, 1.0 / 60.0);
    let mut seen = std::collections::HashSet::new();
    let mut lifespans = Vec::new();
    for _ in 0..3000 {
        sys.step().unwrap();
        let now = sys.time() as f32;
        let state = sys.fire_state(0).unwrap();
        for p in &state.pieces {
            if (p.broke_at - now).abs() < 1e-6 {
                assert!(seen.insert((p.broke_at.to_bits(), p.spine.births[0].to_bits())));
                // It broke this step: every point of it is higher than H above the fire's base
                // (or it is the single top point that made the flame too tall).
                let lowest = p.spine.points.iter().map(|x| x.y).fold(f32::INFINITY, f32::min);
                assert!(lowest > h - 0.05 || p.spine.points.len() == 1, "piece from {lowest} m");
                lifespans.push(p.lifespan as f64);
            }
        }
        for (base, spine) in &state.flames {
            assert!(spine.points.iter().all(|x| x.y - base.y < 3.0), "flames stay bounded");
        }
    }
    let n = lifespans.len();
    assert!(n > 500, "only {n} break-aways");
    let mean = lifespans.iter().sum::<f64>() / n as f64;
    let se = (1.0f64 / 7.0 - 1.0 / 16.0).sqrt() / (n as f64).sqrt();
    assert!((mean - 0.25).abs() < 4.0 * se, "mean lifespan {mean}, want 1/4 ± {se}");
    lifespans.sort_by(f64::total_cmp);
    let ks = lifespans
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = x.cbrt();
            (f - i as f64 / n as f64).abs().max((f - (i + 1) as f64 / n as f64).abs())
        })
        .fold(0.0, f64::max);
    assert!(ks < 1.63 / (n as f64).sqrt(), "KS distance {ks} over {n} lifespans");
}

/// The fire's particles: fresh every step (never more than one step's worth), alpha E = k·D/n
/// clamped to 1, flame colours below the smoke height and smoke above it, none inside a solid.
#[test]
fn issue_6_fire_particles_are_density_samples_with_smoke_above_its_height() {
    let src = FireSource { flames: 4, samples: 2000, smoke_height: 0.9, ..Default::default() };
    let (k, n, smoke_h, smoke) = (src.brightness, src.samples as f32, src.smoke_height, src.smoke_color);
    let mut sys = fire_system(src.clone(), 1.0 / 30.0);
    let stone = ColliderShape::Sphere { center: Vec3::new(0.1, 0.3, 0.0), radius: 0.2, container: false };
    sys.colliders.push(Collider::new(stone.clone()));
    let (mut flame, mut smoky) = (0usize, 0usize);
    let mut last_id = None;
    for step in 0..60 {
        let stats = sys.step().unwrap();
        // The flames and pieces the samples were drawn from (sampling ends the step).
        let now = sys.time() as f32;
        let state = sys.fire_state(0).unwrap();
        let profile = |spine: &motes::Spine, scale: f32| {
            let radius = match &src.radius {
                Curve::Keys(keys) => Curve::keys(keys.iter().map(|k| (k.t, k.value * scale))),
                Curve::Constant(r) => Curve::Constant(r * scale),
            };
            Flame { spine: spine.points.iter().rev().copied().collect(), radius, unit: src.falloff }
        };
        let flames: Vec<Flame> = state
            .flames
            .iter()
            .filter(|(_, s)| !s.points.is_empty())
            .map(|(_, s)| profile(s, 1.0))
            .chain(state.pieces.iter().map(|p| profile(&p.spine, (p.broke_at + p.lifespan - now) / p.lifespan)))
            .collect();
        assert_eq!(stats.born, 0, "fire particles are not births");
        let p = sys.particles();
        assert!(p.len() <= 5 * 2000, "at most one step's samples are alive");
        let newest = p.ids().iter().copied().max();
        for i in 0..p.len() {
            assert_eq!(p.tags()[i], FireSource::tag(0));
            // Fresh: made after every particle of the step before (their births tell their
            // spine's age, not when they were sampled).
            assert!(last_id.is_none_or(|l| p.ids()[i] > l), "step {step}: a stale fire particle");
            let x = p.positions()[i];
            assert!(stone.signed_distance(x) >= 0.0, "a fire particle inside the stone at {x}");
            let c = p.colors()[i];
            // E = k·D/n for the flame it sampled (one of them), times the colour's own alpha.
            let base_alpha = if x.y > smoke_h { smoke.w } else { 1.0 };
            let e = c.w / base_alpha;
            let fits = flames.iter().any(|f| ((k * f.density(x) / n).min(1.0) - e).abs() < 1e-4 * e.max(1e-3));
            assert!(fits, "step {step}: alpha {e} is k·D/n for no flame");
            if x.y > smoke_h {
                assert_eq!(c.truncate(), smoke.truncate());
                smoky += 1;
            } else {
                assert!(c.x > c.z, "flame colours are warm below the smoke height");
                flame += 1;
            }
        }
        last_id = newest.or(last_id);
    }
    assert!(flame > 3 * smoky && smoky > 0, "{flame} flame and {smoky} smoke particles");
}

/// Resuming a fire from a snapshot continues it bit for bit (spines, pieces and random stream
/// are part of the state).
#[test]
fn issue_6_fire_resumes_from_a_snapshot() {
    let mut a = fire_system(FireSource::default(), 1.0 / 30.0);
    for _ in 0..50 {
        a.step().unwrap();
    }
    let snap = a.snapshot();
    let mut b = fire_system(FireSource::default(), 1.0 / 30.0);
    b.restore(&snap).unwrap();
    for _ in 0..30 {
        a.step().unwrap();
        b.step().unwrap();
    }
    assert_eq!(a.particles().positions(), b.particles().positions());
    assert_eq!(a.particles().colors(), b.particles().colors());
}

/// The lecture's temperature T = age carried to the fire particles (issue 16's volumes read
/// it): a sample is born as old as its flame's spine where it is, so samples near the base are
/// young and those near the tip old, every age within the spine particles' lifetime.
#[test]
fn issue_16_fire_particles_are_as_old_as_their_spine() {
    let src = FireSource { flames: 3, spread: 0.2, height: 100.0, samples: 3000, ..Default::default() };
    let life = src.spine_lifetime;
    let mut sys = fire_system(src, 1.0 / 30.0);
    for _ in 0..60 {
        sys.step().unwrap();
    }
    let p = sys.particles();
    let now = sys.time() as f32;
    assert!(p.len() > 500, "{} fire particles", p.len());
    let (mut low, mut high) = (Vec::new(), Vec::new());
    for i in 0..p.len() {
        let age = now - p.births()[i];
        assert!((-1e-4..=life + 1e-4).contains(&age) && p.lifetimes()[i] == life, "age {age}");
        let y = p.positions()[i].y;
        if y < 0.15 {
            low.push(age);
        } else if y > 0.6 {
            high.push(age);
        }
    }
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len().max(1) as f32;
    assert!(!low.is_empty() && !high.is_empty());
    assert!(mean(&low) < 0.5 * mean(&high), "base {} s, top {} s", mean(&low), mean(&high));
}
