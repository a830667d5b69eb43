//! Births beyond the room there is cost O(room), whatever the rate or burst count (issue 15).

use motes::prelude::*;
use motes::{Burst, Curve};
use std::time::Instant;

fn system(capacity: usize) -> ParticleSystem {
    ParticleSystem::new(Settings { dt: 0.01, capacity, parallel: false, ..Default::default() })
}

/// A rate of 10¹² per second fills a store of 1000 in one step, quickly, and counts the rest
/// as dropped; the births made are the earliest of the step (the order statistics of n
/// uniforms, drawn directly), so they lie in its first sliver.
#[test]
fn issue_15_a_huge_rate_fills_the_store_in_constant_time() {
    let mut sys = system(1000);
    sys.emitters.push(Emitter { rate: Curve::Constant(1e12), lifetime: 10.0.into(), ..Default::default() });
    let t = Instant::now();
    sys.step().unwrap();
    assert!(t.elapsed().as_secs_f64() < 2.0, "one step took {:?}", t.elapsed());
    assert_eq!(sys.particles().len(), 1000);
    let s = sys.emitter_state(0).unwrap();
    let asked = 1e12 * 0.01;
    assert!(((s.dropped + s.emitted) as f64 / asked - 1.0).abs() < 1e-4, "{} + {}", s.dropped, s.emitted);
    // The earliest 1000 of 10¹⁰ uniform times in [0, 0.01): all below about 1000/10¹⁰ × 0.01 × 2.
    let latest = sys.particles().births().iter().copied().fold(0.0f32, f32::max);
    assert!(latest < 1e-8 * 0.01 * 1000.0 * 3.0 + 1e-7, "latest birth {latest}");
    // Steps at capacity stay cheap.
    let t = Instant::now();
    for _ in 0..10 {
        sys.step().unwrap();
    }
    assert!(t.elapsed().as_secs_f64() < 2.0, "ten steps took {:?}", t.elapsed());
}

/// A rate beyond the Poisson sampler's range (10²² per second) still emits.
#[test]
fn issue_15_a_rate_of_1e22_still_emits() {
    let mut sys = system(100);
    sys.emitters.push(Emitter { rate: Curve::Constant(1e22), lifetime: 10.0.into(), ..Default::default() });
    sys.step().unwrap();
    assert_eq!(sys.particles().len(), 100);
}

/// A burst of 4 294 967 295 into a store of 100 makes 100 and drops the rest at once.
#[test]
fn issue_15_a_burst_of_u32_max_costs_only_the_room() {
    let mut sys = system(100);
    sys.emitters.push(Emitter {
        rate: Curve::Constant(0.0),
        bursts: vec![Burst { time: 0.0, count: u32::MAX, interval: 1.0, cycles: 1 }],
        lifetime: 10.0.into(),
        ..Default::default()
    });
    let t = Instant::now();
    sys.step().unwrap();
    assert!(t.elapsed().as_secs_f64() < 2.0, "one step took {:?}", t.elapsed());
    assert_eq!(sys.particles().len(), 100);
    assert_eq!(sys.emitter_state(0).unwrap().dropped, u32::MAX as u64 - 100);
}

/// A sub-emitter firing 4 294 967 295 children per parent's death into a store of 1000 costs
/// only the room (the fuzzer's hang: every collision of a rain drew 4e9 particles).
#[test]
fn issue_15_a_sub_emitter_of_u32_max_children_costs_only_the_room() {
    let mut sys = system(1000);
    sys.emitters.push(Emitter { rate: Curve::Constant(2000.0), lifetime: 0.005.into(), ..Default::default() });
    sys.emitters.push(Emitter { rate: Curve::Constant(0.0), lifetime: 10.0.into(), ..Default::default() });
    sys.sub_emitters.push(motes::SubEmitter {
        parent: 0,
        child: 1,
        trigger: motes::Trigger::Death,
        count: u32::MAX,
        ..Default::default()
    });
    let t = Instant::now();
    for _ in 0..5 {
        sys.step().unwrap();
    }
    assert!(t.elapsed().as_secs_f64() < 2.0, "five steps took {:?}", t.elapsed());
    assert_eq!(sys.particles().len(), 1000);
    assert!(sys.emitter_state(1).unwrap().dropped > u32::MAX as u64);
}
