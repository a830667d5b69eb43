//! Steady-state steps do not allocate: a counting allocator watches 200 steps of an effect
//! (emission, deaths, forces, a collider, over-life ramps, trails) after a warm-up.

use motes::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn steady_state_steps_do_not_allocate() {
    let mut sys = ParticleSystem::new(Settings { dt: 1.0 / 240.0, seed: 4, capacity: 20_000, ..Default::default() });
    sys.emitters.push(Emitter {
        shape: Shape::Disk { radius: 0.5 },
        direction: Direction::Axis(Vec3::Y),
        spread: 0.4,
        speed: Distribution::uniform(5.0, 1.0),
        lifetime: Distribution::uniform(1.0, 0.2),
        rate: 8000.0.into(),
        bursts: vec![Burst { time: 0.0, count: 300, interval: 0.25, cycles: 0 }],
        over_life: OverLife { alpha: Some(Curve::keys([(0.0, 1.0), (1.0, 0.0)])), ..Default::default() },
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
    sys.forces.push(ForceKind::QuadraticDrag(QuadraticDrag::default()).into());
    sys.forces.push(ForceKind::Spiral(Spiral::default()).into());
    sys.colliders.push(Collider {
        resilience: 0.4,
        ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
    });
    sys.colliders.push(Collider::new(ColliderShape::Sphere {
        center: Vec3::new(0.0, 0.5, 0.0),
        radius: 0.2,
        container: false,
    }));
    sys.kill_rules.push(KillWhen::Leave(Region::Sphere { center: Vec3::ZERO, radius: 30.0 }).into());
    sys.particles_mut().enable_history(3);
    // Warm up past one lifetime, so buffers have reached their steady sizes.
    for _ in 0..600 {
        sys.step().unwrap();
    }
    // Stepping from inside the pool (as `motes run` does): a call from outside would hand each
    // step to rayon's injector queue, which allocates a block every 63 hand-overs.
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let (during, alive) = pool.install(|| {
        for _ in 0..100 {
            sys.step().unwrap();
        }
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        let mut alive = 0;
        for _ in 0..200 {
            alive += sys.step().unwrap().alive;
        }
        (ALLOCATIONS.load(Ordering::Relaxed) - before, alive)
    });
    assert!(alive > 200 * 5000, "the effect should be busy");
    assert_eq!(during, 0, "{during} allocations in 200 steady-state steps");
}
