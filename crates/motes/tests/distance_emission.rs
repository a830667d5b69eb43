//! Emission over distance (issue 18): births every 1/ρ metres of the emitter's path, the same
//! spacing at any speed, resumable without state.

use motes::prelude::*;

/// The birth places of an emitter keyed along +x at `speed` m/s, ρ births per metre, no rate.
fn trail(speed: f32, rho: f32, dt: f64, steps: usize) -> Vec<Vec3> {
    let mut sys =
        ParticleSystem::new(Settings { dt, seed: 3, capacity: 100_000, parallel: false, ..Default::default() });
    sys.emitters.push(Emitter {
        transform: AnimatedTransform {
            translation: Curve::keys([(0.0, Vec3::ZERO), (100.0, Vec3::new(100.0 * speed, 0.0, 0.0))]),
            ..Default::default()
        },
        per_metre: rho,
        speed: 0.0.into(),
        lifetime: f32::INFINITY.into(),
        ..Default::default()
    });
    let mut births = Vec::new();
    for _ in 0..steps {
        sys.step().unwrap();
        births.extend(sys.events().births.iter().map(|b| b.position));
    }
    births
}

#[test]
fn issue_18_a_distance_emitted_trail_has_the_same_spacing_at_1_and_20_metres_per_second() {
    for (speed, steps) in [(1.0f32, 2020), (20.0, 101)] {
        // 2.02 m of path at either speed (2.02 s at 1 m/s, 0.101 s at 20 m/s): 40 births at
        // ρ = 20 per metre, against ≈ 2 and 40 a time rate would give.
        let b = trail(speed, 20.0, 1e-3, steps);
        assert_eq!(b.len(), 40, "{speed} m/s: {} births over 2.02 m", b.len());
        for w in b.windows(2) {
            let gap = w[1].x - w[0].x;
            assert!((gap - 0.05).abs() < 0.05 * 0.05, "{speed} m/s: a gap of {gap} m, not 5 cm");
        }
    }
    // At 20 m/s with big steps (a metre per step), still one every 5 cm.
    let b = trail(20.0, 20.0, 0.05, 3);
    assert!(b.len() == 59 || b.len() == 60, "{} births over 3 m", b.len());
    assert!(b.windows(2).all(|w| ((w[1].x - w[0].x) - 0.05).abs() < 0.0025));
}
