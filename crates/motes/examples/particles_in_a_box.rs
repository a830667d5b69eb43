//! particles.c from lecture 001: particles bouncing in the box [-1, 1]³, with gravity and
//! restitution switchable as in the original's menu.
//!
//! ```text
//! cargo run --release --example particles_in_a_box -- [--particles N] [--steps N]
//!     [--no-gravity] [--restitution E] [--seed S]
//! ```

use motes::prelude::*;

fn main() {
    let mut n = 1000usize;
    let mut steps = 2000u32;
    let mut gravity = true;
    let mut restitution = 0.9f32;
    let mut seed = 1u64;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().unwrap_or_else(|| fail(&format!("{name} needs a value")));
        match a.as_str() {
            "--particles" => n = value("--particles").parse().unwrap_or_else(|_| fail("--particles takes a count")),
            "--steps" => steps = value("--steps").parse().unwrap_or_else(|_| fail("--steps takes a count")),
            "--restitution" => {
                restitution = value("--restitution").parse().unwrap_or_else(|_| fail("--restitution takes a number"))
            }
            "--seed" => seed = value("--seed").parse().unwrap_or_else(|_| fail("--seed takes an integer")),
            "--no-gravity" => gravity = false,
            "-h" | "--help" => {
                println!(
                    "usage: particles_in_a_box [--particles N] [--steps N] [--no-gravity] [--restitution E] [--seed S]"
                );
                return;
            }
            other => fail(&format!("unknown argument {other:?} (try --help)")),
        }
    }

    // The original's time step is the frame time; a fixed 1 ms keeps runs repeatable.
    let mut sys = ParticleSystem::new(Settings { dt: 1e-3, seed, capacity: n, ..Default::default() });
    // All particles start at once, anywhere in the box, with random velocities.
    sys.emitters.push(Emitter {
        name: "box".into(),
        shape: Shape::Box { half: Vec3::splat(1.0), surface: false },
        speed: Distribution::uniform(1.0, 0.5),
        lifetime: Distribution::Constant(f32::INFINITY),
        bursts: vec![Burst { time: 0.0, count: n as u32, interval: 1.0, cycles: 1 }],
        ..Default::default()
    });
    if gravity {
        // particles.c: force = -1 in y for unit mass.
        sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -1.0, 0.0)).into());
    }
    sys.colliders.push(Collider {
        resilience: restitution,
        friction: 0.0,
        ..Collider::new(ColliderShape::Box { min: Vec3::splat(-1.0), max: Vec3::splat(1.0), container: true })
    });

    println!("{:>8} {:>8} {:>10} {:>14} {:>10}", "time", "alive", "collisions", "kinetic (J)", "mean y");
    let mut collisions = 0usize;
    let start = std::time::Instant::now();
    for k in 1..=steps {
        let stats = sys.step().unwrap_or_else(|e| fail(&e.to_string()));
        collisions += stats.collisions;
        if k % (steps / 10).max(1) == 0 {
            let ys = sys.particles().positions();
            let mean_y = ys.iter().map(|p| p.y as f64).sum::<f64>() / ys.len().max(1) as f64;
            println!(
                "{:>8.3} {:>8} {:>10} {:>14.6} {:>10.4}",
                stats.time,
                stats.alive,
                collisions,
                sys.kinetic_energy(),
                mean_y
            );
            collisions = 0;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    let inside = sys.particles().positions().iter().all(|p| p.abs().max_element() <= 1.0);
    println!(
        "{} particle-steps in {:.3} s ({:.3e} particle-steps/s); all inside the box: {inside}",
        n as u64 * steps as u64,
        secs,
        n as f64 * steps as f64 / secs
    );
}

fn fail(msg: &str) -> ! {
    eprintln!("particles_in_a_box: {msg}");
    std::process::exit(2)
}
