use motes::prelude::*;
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let drag = args.iter().any(|a| a == "drag");
    let plane = args.iter().any(|a| a == "plane");
    let emit = args.iter().any(|a| a == "emit");
    let alive = 1_000_000.0f64;
    let dt = 1.0f32 / 240.0;
    let lifetime = 4.0f32;
    let mut sys = ParticleSystem::new(Settings { dt, seed: 3, capacity: (alive * 1.2) as usize, ..Default::default() });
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
    if drag { sys.forces.push(ForceKind::LinearDrag(LinearDrag { b: 0.05 }).into()); }
    if plane { sys.colliders.push(Collider { resilience: 0.5, friction: 0.1, ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y }) }); }
    for _ in 0..(lifetime / dt) as usize + 60 { sys.step().unwrap(); }
    if !emit { sys.emitters[0].rate = 0.0.into(); for l in sys.particles_mut().columns_mut().lifetime.iter_mut() { *l = f32::INFINITY; } }
    let t = Instant::now();
    let mut n = 0.0;
    for _ in 0..100 { n += sys.step().unwrap().alive as f64; }
    println!("{:?}: {:.3e} particle-steps/s", &args[1..], n / t.elapsed().as_secs_f64());
}
