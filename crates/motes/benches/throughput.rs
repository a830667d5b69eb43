//! Throughput benchmarks, in particle-steps per second, each beside a naive array-of-structs
//! baseline timed in the same run.
//!
//! ```text
//! cargo bench -p motes                 # all three
//! cargo bench -p motes -- bounce       # one of: bounce, free, effect, world
//! MOTES_BENCH_SCALE=0.1 cargo bench    # smaller populations, for a quick look
//! ```

use motes::prelude::*;
use std::hint::black_box;
use std::time::Instant;

/// The naive baseline: one struct per particle, one loop doing everything.
#[derive(Clone, Copy)]
struct AosParticle {
    pos: [f32; 3],
    vel: [f32; 3],
    force: [f32; 3],
    mass: f32,
    birth: f32,
    life: f32,
    color: [f32; 4],
    size: f32,
}

fn aos_from(sys: &ParticleSystem) -> Vec<AosParticle> {
    let p = sys.particles();
    (0..p.len())
        .map(|i| AosParticle {
            pos: p.positions()[i].to_array(),
            vel: p.velocities()[i].to_array(),
            force: [0.0; 3],
            mass: p.masses()[i],
            birth: p.births()[i],
            life: p.lifetimes()[i],
            color: p.colors()[i].to_array(),
            size: p.sizes()[i],
        })
        .collect()
}

/// Gravity, optional linear drag, symplectic Euler, optional box or floor, per particle.
fn aos_step(ps: &mut [AosParticle], dt: f32, g: f32, drag: f32, bounds: Option<(f32, f32, f32)>, floor: Option<f32>) {
    for p in ps.iter_mut() {
        p.force = [0.0, -g * p.mass, 0.0];
        for k in 0..3 {
            p.force[k] -= drag * p.vel[k];
            p.vel[k] += p.force[k] / p.mass * dt;
            p.pos[k] += p.vel[k] * dt;
        }
        if let Some((lo, hi, e)) = bounds {
            for k in 0..3 {
                if p.pos[k] > hi {
                    p.pos[k] = hi - e * (p.pos[k] - hi);
                    p.vel[k] *= -e;
                }
                if p.pos[k] < lo {
                    p.pos[k] = lo - e * (p.pos[k] - lo);
                    p.vel[k] *= -e;
                }
            }
        }
        if let Some(y0) = floor
            && p.pos[1] < y0
        {
            p.pos[1] = y0 - 0.5 * (p.pos[1] - y0);
            p.vel[1] *= -0.5;
        }
    }
}

fn rate(particles: f64, steps: usize, secs: f64) -> f64 {
    particles * steps as f64 / secs
}

fn report(name: &str, ours: f64, baseline: f64, target: f64) {
    println!(
        "{name:<8} motes {ours:>10.3e} particle-steps/s | AoS baseline {baseline:>10.3e} | ratio {:>5.2}x | target {target:.1e} ({})",
        ours / baseline,
        if ours >= target { "met" } else { "not met" }
    );
}

/// Best of three runs of `steps` steps (the machines are shared and noisy): seconds per run, and
/// the mean number alive.
fn time_steps(sys: &mut ParticleSystem, steps: usize) -> (f64, f64) {
    let mut alive = 0.0;
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        for _ in 0..steps {
            let s = sys.step().expect("stable");
            alive += s.alive as f64;
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    (best, alive / (3 * steps) as f64)
}

/// Best of three runs of the baseline, seconds per run.
fn time_aos(ps: &mut [AosParticle], steps: usize, f: impl Fn(&mut [AosParticle])) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        for _ in 0..steps {
            f(ps);
            black_box(&ps[0]);
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    best
}

fn filled(n: usize, seed: u64, shape: Shape, speed: f32) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 1e-3, seed, capacity: n, ..Default::default() });
    sys.emitters.push(Emitter {
        shape,
        speed: Distribution::uniform(speed, 0.5 * speed),
        lifetime: f32::INFINITY.into(),
        bursts: vec![Burst { time: 0.0, count: n as u32, interval: 1.0, cycles: 1 }],
        ..Default::default()
    });
    sys.step().unwrap();
    sys.emitters.clear();
    sys
}

fn bounce(scale: f64) {
    let n = (1_000_000.0 * scale) as usize;
    let steps = 100;
    let mut sys = filled(n, 1, Shape::Box { half: Vec3::splat(0.5), surface: false }, 1.0);
    sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
    sys.colliders.push(Collider {
        resilience: 0.8,
        friction: 0.0,
        ..Collider::new(ColliderShape::Box { min: Vec3::splat(-0.5), max: Vec3::splat(0.5), container: true })
    });
    let mut aos = aos_from(&sys);
    time_steps(&mut sys, 10);
    let (secs, _) = time_steps(&mut sys, steps);
    let base = time_aos(&mut aos, steps, |ps| aos_step(ps, 1e-3, 9.81, 0.0, Some((-0.5, 0.5, 0.8)), None));
    report("bounce", rate(n as f64, steps, secs), rate(n as f64, steps, base), 2.0e9);
}

fn free(scale: f64) {
    let n = (10_000_000.0 * scale) as usize;
    let steps = 30;
    let mut sys = filled(n, 2, Shape::Sphere { radius: 1.0, surface: false }, 1.0);
    let mut aos = aos_from(&sys);
    time_steps(&mut sys, 3);
    let (secs, _) = time_steps(&mut sys, steps);
    let base = time_aos(&mut aos, steps, |ps| {
        for p in ps.iter_mut() {
            for k in 0..3 {
                p.pos[k] += p.vel[k] * 1e-3;
            }
        }
    });
    report("free", rate(n as f64, steps, secs), rate(n as f64, steps, base), 0.9e9);
}

fn effect(scale: f64) {
    let alive = 1_000_000.0 * scale;
    let dt = 1.0f32 / 240.0;
    let lifetime = 4.0f32;
    let mut sys = ParticleSystem::new(Settings {
        dt: dt as f64,
        seed: 3,
        capacity: (alive * 1.2) as usize,
        ..Default::default()
    });
    sys.emitters.push(Emitter {
        shape: Shape::Disk { radius: 0.5 },
        direction: Direction::Axis(Vec3::Y),
        spread: 0.5,
        speed: Distribution::uniform(6.0, 2.0),
        lifetime: Distribution::uniform(lifetime, 0.5),
        rate: ((alive / lifetime as f64) as f32).into(),
        ..Default::default()
    });
    sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
    sys.forces.push(ForceKind::LinearDrag(LinearDrag { b: 0.05 }).into());
    sys.colliders.push(Collider {
        resilience: 0.5,
        friction: 0.1,
        ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
    });
    // Warm up to the steady state: one full lifetime.
    for _ in 0..(lifetime / dt) as usize + 60 {
        sys.step().unwrap();
    }
    let steps = 60;
    let mut aos = aos_from(&sys);
    let (secs, mean_alive) = time_steps(&mut sys, steps);
    let base = time_aos(&mut aos, steps, |ps| {
        aos_step(ps, dt, 9.81, 0.05, None, Some(0.0));
        // Kill by age the naive way (one pass with a retain), no emission: flattering to AoS.
        let now = 10.0;
        let keep: Vec<bool> =
            ps.iter().map(|p| now - p.birth <= p.life + 1e9 || p.color[0] < 0.0 || p.size < 0.0).collect();
        black_box(keep);
    });
    report("effect", rate(mean_alive, steps, secs), rate(aos.len() as f64, steps, base), 1.0e9);
    println!("         (mean alive {mean_alive:.0}, born per step ≈ {:.0})", alive / (lifetime / dt) as f64);
}

/// Issue 17's colliders at scale: particles raining onto terrain (a 512² height field, and the
/// same hills as a mesh of about 100,000 triangles), beside a solid box in the same run.
fn world(scale: f64) {
    use motes::{HeightField, TriMesh, Vec2};
    use std::sync::Arc;
    let n = (1_000_000.0 * scale) as usize;
    let hills = |x: f32, z: f32| 0.5 + 0.5 * HeightField::fbm(x, z, 0.4, 4, 0.5, 7);
    let field = Arc::new(HeightField::from_fn(Vec3::new(-6.0, 0.0, -6.0), Vec2::new(12.0, 12.0), 512, 512, hills));
    // The same hills as a grid mesh of 224 × 224 cells, two triangles each (100,352 triangles).
    let cells = 224;
    let mut verts = Vec::new();
    for j in 0..=cells {
        for i in 0..=cells {
            let (x, z) = (-6.0 + 12.0 * i as f32 / cells as f32, -6.0 + 12.0 * j as f32 / cells as f32);
            verts.push(Vec3::new(x, hills(x, z), z));
        }
    }
    let w = cells + 1;
    let mut tris = Vec::new();
    for j in 0..cells {
        for i in 0..cells {
            let (a, b, c, d) = (j * w + i, j * w + i + 1, (j + 1) * w + i + 1, (j + 1) * w + i);
            tris.push([a as u32, c as u32, b as u32]);
            tris.push([a as u32, d as u32, c as u32]);
        }
    }
    let t = Instant::now();
    let mesh = Arc::new(TriMesh::new(verts, tris, false).expect("a valid sheet"));
    let build = t.elapsed().as_secs_f64();
    let cases = [
        (
            "box",
            ColliderShape::Box { min: Vec3::new(-6.0, -1.0, -6.0), max: Vec3::new(6.0, 0.5, 6.0), container: false },
        ),
        ("field512", ColliderShape::HeightField(field)),
        ("mesh100k", ColliderShape::Mesh(mesh)),
    ];
    let mut box_rate = 0.0;
    for (name, shape) in cases {
        let mut sys = filled(n, 4, Shape::Box { half: Vec3::new(5.0, 1.0, 5.0), surface: false }, 1.0);
        for p in sys.particles_mut().columns_mut().pos.iter_mut() {
            p.y += 2.5;
        }
        sys.settings.dt = 0.01;
        sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
        sys.colliders.push(Collider { resilience: 0.3, friction: 0.2, ..Collider::new(shape) });
        // Warm up until the first particles land; then most of the timed steps see impacts and
        // resting contact.
        time_steps(&mut sys, 40);
        let (secs, alive) = time_steps(&mut sys, 20);
        let r = rate(alive, 20, secs);
        if name == "box" {
            box_rate = r;
        }
        println!("{name:<8} motes {r:>10.3e} particle-steps/s | against the box in this run {:>5.2}x", r / box_rate);
    }
    println!("         (BVH of 100,352 triangles built in {:.1} ms)", build * 1e3);
}

/// Issue 18's formulas against the built-in modifiers they replace, on 1M particles in one
/// run: each stage's cost is a step's time less the bare step's.
fn formula(scale: f64) {
    use motes::{Attribute, ExprForce, Formula, Meaning};
    let n = (1_000_000.0 * scale) as usize;
    let base = || {
        let mut sys = filled(n, 5, Shape::Sphere { radius: 1.0, surface: false }, 1.0);
        for l in sys.particles_mut().columns_mut().lifetime.iter_mut() {
            *l = 1000.0;
        }
        sys
    };
    let time = |sys: &mut ParticleSystem| {
        time_steps(sys, 3);
        time_steps(sys, 10).0 / 10.0
    };
    let bare = time(&mut base());
    let mut ramp = base();
    ramp.emitters.push(Emitter { rate: 0.0.into(), ..Default::default() });
    ramp.emitters[0].over_life.size = Some(Curve::keys([(0.0, 1.0), (1.0, 0.0)]));
    let mut by_formula = base();
    by_formula.emitters.push(Emitter { rate: 0.0.into(), ..Default::default() });
    let f = Formula::new(Attribute::Size, "base_size * (1 - life)", &[]).expect("compiles");
    by_formula.emitters[0].formulas.update.push(f);
    let (ramp_t, formula_t) = (time(&mut ramp) - bare, time(&mut by_formula) - bare);
    let mut drag = base();
    drag.forces.push(ForceKind::LinearDrag(LinearDrag { b: 0.5 }).into());
    let mut drag_formula = base();
    let f = ExprForce::new("-0.5 * vel", Meaning::Force, &[]).expect("compiles");
    drag_formula.forces.push(ForceKind::Formula(f).into());
    let (drag_t, drag_formula_t) = (time(&mut drag) - bare, time(&mut drag_formula) - bare);
    // Quadratic drag has no fused kernel: both go through the force accumulator.
    let mut quad = base();
    quad.forces.push(ForceKind::QuadraticDrag(QuadraticDrag::default()).into());
    let mut quad_formula = base();
    let f = ExprForce::new("-vel * (0.5 * 0.47 * 1.2 * pi * 0.25 * size * size * speed)", Meaning::Force, &[])
        .expect("compiles");
    quad_formula.forces.push(ForceKind::Formula(f).into());
    let (quad_t, quad_formula_t) = (time(&mut quad) - bare, time(&mut quad_formula) - bare);
    let per = |t: f64| n as f64 / t.max(1e-9);
    println!("bare     motes {:>10.3e} particle-steps/s (a step of {n} particles)", per(bare));
    println!(
        "size     ramp {:>10.3e} | formula {:>10.3e} particle-steps/s of the stage | formula / ramp time {:>5.2}x",
        per(ramp_t),
        per(formula_t),
        formula_t / ramp_t
    );
    println!(
        "drag     built-in {:>10.3e} | formula {:>10.3e} particle-steps/s of the force | formula / built-in time {:>5.2}x (the built-in fused into the integration)",
        per(drag_t),
        per(drag_formula_t),
        drag_formula_t / drag_t
    );
    println!(
        "qdrag    built-in {:>10.3e} | formula {:>10.3e} particle-steps/s of the force | formula / built-in time {:>5.2}x",
        per(quad_t),
        per(quad_formula_t),
        quad_formula_t / quad_t
    );
}

fn main() {
    let scale: f64 = std::env::var("MOTES_BENCH_SCALE").ok().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let which: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with('-')).collect();
    let want = |name: &str| which.is_empty() || which.iter().any(|w| w == name);
    println!("threads: {}, vector unit: {}", rayon::current_num_threads(), motes::simd_level());
    if want("bounce") {
        bounce(scale);
    }
    if want("free") {
        free(scale);
    }
    if want("effect") {
        effect(scale);
    }
    if want("world") {
        world(scale);
    }
    if want("formula") {
        formula(scale);
    }
}
