//! Snapshots resume bit for bit, and bad ones are refused.

mod common;
use common::Fnv;
use motes::SnapshotError;
use motes::prelude::*;
use std::hash::Hasher;

fn scene() -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 1.0 / 120.0, seed: 11, capacity: 5000, ..Default::default() });
    sys.emitters.push(Emitter {
        shape: Shape::Cone { angle: 0.3 },
        rate: 600.0.into(),
        speed: Distribution::uniform(4.0, 1.0),
        lifetime: Distribution::normal(1.5, 0.2),
        spin: Distribution::uniform(0.0, 2.0),
        bursts: vec![Burst { time: 0.2, count: 40, interval: 0.5, cycles: 0 }],
        over_life: OverLife { size: Some(Curve::keys([(0.0, 1.0), (1.0, 3.0)])), ..Default::default() },
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
    sys.forces.push(ForceKind::Spiral(Spiral::default()).into());
    sys.colliders.push(Collider {
        resilience: 0.4,
        ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
    });
    sys.particles_mut().enable_history(4);
    sys
}

fn hash(sys: &ParticleSystem) -> u64 {
    let mut h = Fnv::default();
    sys.particles().hash_bits(&mut h);
    h.write_u64(sys.time().to_bits());
    h.finish()
}

#[test]
fn issue_3_resumed_run_is_bit_identical() {
    let mut straight = scene();
    for _ in 0..400 {
        straight.step().unwrap();
    }
    let mut first = scene();
    for _ in 0..170 {
        first.step().unwrap();
    }
    let snap = first.snapshot();
    let mut resumed = scene();
    resumed.restore(&snap).unwrap();
    for _ in 170..400 {
        resumed.step().unwrap();
    }
    assert!(straight.particles().len() > 500);
    assert_eq!(hash(&straight), hash(&resumed));
    assert_eq!(straight.emitter_state(0).unwrap().emitted, resumed.emitter_state(0).unwrap().emitted);
}

#[test]
fn issue_3_corrupt_truncated_or_foreign_snapshots_are_refused() {
    let mut sys = scene();
    for _ in 0..50 {
        sys.step().unwrap();
    }
    let snap = sys.snapshot();
    let mut target = scene();
    let mut flipped = snap.clone();
    flipped[snap.len() / 2] ^= 0x10;
    assert_eq!(target.restore(&flipped), Err(SnapshotError::Corrupt));
    assert!(matches!(
        target.restore(&snap[..snap.len() - 100]),
        Err(SnapshotError::Corrupt | SnapshotError::Truncated)
    ));
    assert_eq!(target.restore(b"not a checkpoint at all"), Err(SnapshotError::NotASnapshot));
    let mut other = ParticleSystem::new(Settings { capacity: 10, ..Default::default() });
    assert!(matches!(other.restore(&snap), Err(SnapshotError::Mismatch(_))));
    // The failed attempts left the target untouched and usable.
    assert_eq!(target.particles().len(), 0);
    target.restore(&snap).unwrap();
    assert_eq!(hash(&target), hash(&sys));
}
