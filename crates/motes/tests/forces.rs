//! Every force against physics: closed forms and conserved quantities.

mod common;
use common::{run, single};
use motes::prelude::*;
use std::f64::consts::TAU;

/// Linear drag against v(t) = v0·e^{−bt/m}, x(t) = x0 + v0·(m/b)(1 − e^{−bt/m}).
#[test]
fn linear_drag_matches_its_exponential() {
    let (m, b, v0) = (2.0f64, 0.8f64, 5.0f64);
    let mut sys = single(
        Vec3::ZERO,
        Vec3::new(v0 as f32, 0.0, 0.0),
        m as f32,
        0.01,
        Integrator::Rk4,
        vec![ForceKind::LinearDrag(LinearDrag { b: b as f32 })],
    );
    run(&mut sys, 300);
    let t = 3.0f64;
    let decay = (-b * t / m).exp();
    let (x, v) = (sys.particles().positions()[0].x as f64, sys.particles().velocities()[0].x as f64);
    assert!((v - v0 * decay).abs() < 1e-5 * v0, "v = {v}, expected {}", v0 * decay);
    assert!((x - v0 * m / b * (1.0 - decay)).abs() < 1e-5 * v0 * t);
}

/// Stokes drag relaxes towards the wind: v(t) = w + (v0 − w)·e^{−kt/m}, k = 6πηr.
#[test]
fn stokes_drag_relaxes_to_the_wind() {
    let wind = Vec3::new(2.0, 0.0, -1.0);
    let eta = 0.5f32;
    let size = 0.1f32; // diameter, r = 0.05
    let k = 6.0 * std::f64::consts::PI * eta as f64 * 0.05;
    let m = 0.3f64;
    let mut sys = single(
        Vec3::ZERO,
        Vec3::ZERO,
        m as f32,
        0.005,
        Integrator::Rk4,
        vec![ForceKind::StokesDrag(StokesDrag { viscosity: eta, fluid_velocity: wind })],
    );
    sys.particles_mut().columns_mut().size[0] = size;
    run(&mut sys, 200);
    let expected = wind.as_dvec3() * (1.0 - (-k * 1.0 / m).exp());
    let v = sys.particles().velocities()[0].as_dvec3();
    assert!((v - expected).length() < 1e-5, "v = {v}, expected {expected}");
}

/// Quadratic drag in one dimension: v(t) = v0 / (1 + (k·v0/m)·t), k = ½cρA, A = π(d/2)².
#[test]
fn quadratic_drag_matches_its_closed_form() {
    let d = QuadraticDrag { c: 1.0, density: 2.0, fluid_velocity: Vec3::ZERO };
    let size = 0.4f64;
    let k = 0.5 * 1.0 * 2.0 * std::f64::consts::PI * (size / 2.0).powi(2);
    let (m, v0) = (0.5f64, 10.0f64);
    let mut sys = single(
        Vec3::ZERO,
        Vec3::new(0.0, 0.0, v0 as f32),
        m as f32,
        0.001,
        Integrator::Rk4,
        vec![ForceKind::QuadraticDrag(d)],
    );
    sys.particles_mut().columns_mut().size[0] = size as f32;
    run(&mut sys, 2000);
    let expected = v0 / (1.0 + k * v0 / m * 2.0);
    let v = sys.particles().velocities()[0].z as f64;
    assert!((v - expected).abs() < 1e-4 * v0, "v = {v}, expected {expected}");
}

/// A charge in a uniform B field moves on a circle of radius m·v/(q·B) with period 2π·m/(q·B).
#[test]
fn lorentz_circle_radius_and_period() {
    let (q, b, m, speed) = (2.0f32, 0.5f32, 3.0f32, 1.5f32);
    let radius = (m * speed / (q * b)) as f64;
    let period = TAU * (m / (q * b)) as f64;
    let steps = 2000;
    let dt = (period / steps as f64) as f32;
    let lorentz = ForceKind::Lorentz(Lorentz { charge: q, e: Vec3::ZERO, b: Vec3::new(0.0, 0.0, b) });
    let mut sys = single(Vec3::ZERO, Vec3::new(speed, 0.0, 0.0), m, dt, Integrator::Rk4, vec![lorentz]);
    // F = q v × B = q·speed·b·(−y): the centre lies at (0, −R, 0).
    let center = glam::DVec3::new(0.0, -radius, 0.0);
    let mut crossed_at = None;
    let mut prev_x = 0.0f64;
    for k in 1..=steps + steps / 4 {
        sys.step().unwrap();
        let p = sys.particles().positions()[0].as_dvec3();
        assert!(((p - center).length() - radius).abs() < 1e-4 * radius, "off the circle at step {k}: {p}");
        // Back at the start moving +x: x changes sign from − to + near the top of the circle.
        if crossed_at.is_none() && k > steps / 2 && prev_x < 0.0 && p.x >= 0.0 {
            crossed_at = Some(k as f64 - p.x / (p.x - prev_x));
        }
        prev_x = p.x;
    }
    let t_cross = crossed_at.expect("a full turn") * dt as f64;
    assert!((t_cross - period).abs() < 1e-4 * period, "period {t_cross}, expected {period}");
}

/// A circular Kepler orbit around a point attractor: radius and energy kept, period 2π√(r³/k).
#[test]
fn point_attractor_circular_orbit() {
    let k = 4.0f32;
    let r = 2.0f32;
    let v = (k / r).sqrt();
    let period = TAU * ((r * r * r / k) as f64).sqrt();
    let steps = 4000;
    let dt = (period / steps as f64) as f32;
    let attractor =
        ForceKind::PointAttractor(PointAttractor { center: Vec3::ZERO, strength: k, softening: 0.0, radius: 0.0 });
    let mut sys =
        single(Vec3::new(r, 0.0, 0.0), Vec3::new(0.0, 0.0, v), 1.0, dt, Integrator::VelocityVerlet, vec![attractor]);
    let pot = PointAttractor { strength: k, softening: 0.0, ..Default::default() };
    let energy = |s: &ParticleSystem| {
        let (x, u) = (s.particles().positions()[0], s.particles().velocities()[0]);
        0.5 * u.length_squared() as f64 + pot.potential(x) as f64
    };
    let e0 = energy(&sys);
    for _ in 0..steps {
        sys.step().unwrap();
        assert!((energy(&sys) / e0 - 1.0).abs() < 1e-4);
    }
    let p = sys.particles().positions()[0];
    assert!((p - Vec3::new(r, 0.0, 0.0)).length() < 1e-3 * r, "after one period at {p}");
    // Outside its radius the attractor does nothing.
    let limited =
        ForceKind::PointAttractor(PointAttractor { center: Vec3::ZERO, strength: k, softening: 0.0, radius: 1.0 });
    let mut far = single(Vec3::new(r, 0.0, 0.0), Vec3::ZERO, 1.0, dt, Integrator::Rk4, vec![limited]);
    run(&mut far, 10);
    assert_eq!(far.particles().velocities()[0], Vec3::ZERO);
}

/// Gravity is m·g and a constant acceleration is mass-independent: both give every mass the
/// same trajectory; linear drag does not.
#[test]
fn uniform_accelerations_ignore_mass() {
    for f in [ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)), ForceKind::Acceleration(Vec3::new(1.0, 2.0, 3.0))] {
        let mut light = single(Vec3::ZERO, Vec3::X, 0.01, 0.01, Integrator::Rk4, vec![f.clone()]);
        let mut heavy = single(Vec3::ZERO, Vec3::X, 100.0, 0.01, Integrator::Rk4, vec![f]);
        run(&mut light, 50);
        run(&mut heavy, 50);
        assert_eq!(light.particles().positions()[0], heavy.particles().positions()[0]);
    }
}

/// A force with a time window acts only inside it.
#[test]
fn force_time_window() {
    let mut sys = single(Vec3::ZERO, Vec3::ZERO, 1.0, 0.01, Integrator::SymplecticEuler, vec![]);
    sys.forces.push(Force { start: Some(0.5), end: Some(1.0), ..Force::from(ForceKind::Acceleration(Vec3::X)) });
    run(&mut sys, 200);
    let v = sys.particles().velocities()[0].x;
    assert!((v - 0.5).abs() < 1e-4, "Δv = {v}, expected a·0.5 s");
}

/// The vortex turns particles about its axis at a·f(r) rad/s, for both falloffs.
#[test]
fn vortex_rotates_at_a_times_f_of_r() {
    for (falloff, f_expected) in [
        (Falloff::Polynomial { d: 0.0 }, 0.5625f64), // r = 0.5: r⁴ − 2r² + 1
        (Falloff::Polynomial { d: 4.0 }, 0.5625 / 2.0),
        (Falloff::Power { alpha: 1.0 }, 2.0), // 1/r
    ] {
        let vortex = Vortex { center: Vec3::ZERO, axis: Vec3::Y, strength: 1.5, radius: 2.0, falloff };
        let mut sys =
            single(Vec3::new(1.0, 0.0, 0.0), Vec3::ZERO, 1.0, 0.01, Integrator::Rk4, vec![ForceKind::Vortex(vortex)]);
        run(&mut sys, 100);
        let omega = 1.5 * f_expected;
        let p = sys.particles().positions()[0].as_dvec3();
        // Counter-clockwise about +Y: x → −z.
        let expected = glam::DVec3::new(omega.cos(), 0.0, -omega.sin());
        assert!((p - expected).length() < 1e-5, "{falloff:?}: at {p}, expected {expected}");
    }
    let v = Vortex { radius: 1.0, ..Default::default() };
    assert_eq!(v.falloff_at(1.5), 0.0);
}

/// A rotation flow field with strength 1 is pure first-order motion x' = ω × x: RK4 follows the
/// circle, gravity is overridden, and the stored velocity is the field's.
#[test]
fn flow_field_sets_first_order_motion() {
    let flow =
        FlowField { field: Field::Rotation { center: Vec3::ZERO, axis: Vec3::Z, angular_speed: 2.0 }, strength: 1.0 };
    let mut sys = single(
        Vec3::X,
        Vec3::new(0.0, 0.0, 9.0),
        1.0,
        0.01,
        Integrator::Rk4,
        vec![ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)), ForceKind::Flow(flow)],
    );
    run(&mut sys, 100);
    let p = sys.particles().positions()[0].as_dvec3();
    let expected = glam::DVec3::new(2f64.cos(), 2f64.sin(), 0.0);
    assert!((p - expected).length() < 1e-5, "at {p}, expected {expected}");
    let v = sys.particles().velocities()[0];
    let field_v = Vec3::Z.cross(sys.particles().positions()[0]) * 2.0;
    assert!((v - field_v).length() < 1e-6);
}

/// The spiral turns the velocity by σ·Δt per step about its axis and keeps the speed.
#[test]
fn spiral_turns_velocity_at_its_rate() {
    let spiral = Spiral { axis: Vec3::Y, rate: 3.0, rate_variation: 0.0, axis_variation: 0.0 };
    let mut sys = single(Vec3::ZERO, Vec3::X, 1.0, 0.01, Integrator::SymplecticEuler, vec![ForceKind::Spiral(spiral)]);
    run(&mut sys, 50);
    let v = sys.particles().velocities()[0].as_dvec3();
    let expected = glam::DVec3::new(1.5f64.cos(), 0.0, -1.5f64.sin());
    assert!((v - expected).length() < 1e-5, "v = {v}, expected {expected}");
    // With variation, each particle has its own rate in σ(1 ± var) and a tilted axis.
    let varied = Spiral { rate_variation: 0.5, axis_variation: 0.3, ..spiral };
    for id in 0..1000 {
        let (rate, axis) = varied.of_particle(id);
        assert!((1.5..=4.5).contains(&rate));
        assert!(axis.dot(Vec3::Y) >= 0.3f32.cos() - 1e-6);
    }
}

/// Curl-noise turbulence moves particles (it is a real force) and is mass-independent.
#[test]
fn curl_noise_accelerates_by_its_field() {
    let noise = CurlNoise { amplitude: 2.0, frequency: 0.7, scroll: Vec3::ZERO, seed: 3, travel: None };
    let x0 = Vec3::new(0.3, 0.1, -0.2);
    let mut sys = single(x0, Vec3::ZERO, 5.0, 1e-3, Integrator::SymplecticEuler, vec![ForceKind::CurlNoise(noise)]);
    sys.step().unwrap();
    let expected = noise.acceleration_at(x0, 0.0) * 1e-3;
    assert!((sys.particles().velocities()[0] - expected).length() < 1e-6 * (1.0 + expected.length()));
    assert!(expected.length() > 0.0);
}

/// A second-order system (lecture 000): an attractor carried by a particle pulls the others
/// towards wherever its carrier is, while the carrier lives; when it dies the pull stops.
#[test]
fn issue_6_second_order_attractor_follows_its_carrier() {
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, capacity: 16, parallel: false, ..Default::default() });
    // Emitter 0 makes one carrier at (2, 0, 0), moving along +y, living 0.5 s.
    sys.emitters.push(Emitter {
        transform: AnimatedTransform::at(Vec3::new(2.0, 0.0, 0.0)),
        direction: Direction::Axis(Vec3::Y),
        speed: 1.0.into(),
        lifetime: 0.5.into(),
        bursts: vec![Burst { count: 1, ..Default::default() }],
        ..Default::default()
    });
    let k = 3.0;
    sys.forces.push(Force {
        kind: ForceKind::PointAttractor(PointAttractor {
            center: Vec3::ZERO,
            strength: k,
            softening: 0.0,
            radius: 0.0,
        }),
        start: None,
        end: None,
        carrier: Some(0),
        scope: Scope::All,
        frame: None,
        animate: Vec::new(),
    });
    sys.add_particle(NewParticle::default()).unwrap(); // the probe, at rest at the origin
    sys.step().unwrap(); // the carrier is born in this step
    let probe = |s: &ParticleSystem| {
        let i = s.particles().tags().iter().position(|&t| t == motes::particles::NO_EMITTER).unwrap();
        (s.particles().positions()[i], s.particles().velocities()[i])
    };
    for _ in 0..20 {
        let carrier = sys.particles().positions()[sys.particles().tags().iter().position(|&t| t == 0).unwrap()];
        let (x, v0) = probe(&sys);
        sys.step().unwrap();
        let (_, v1) = probe(&sys);
        // Δv = k·d/|d|³·Δt towards the carrier's position at the start of the step.
        let d = carrier - x;
        let expected = d * (k / d.length().powi(3)) * 0.01;
        assert!(((v1 - v0) - expected).length() < 1e-5, "Δv {} vs {expected}", v1 - v0);
    }
    for _ in 0..40 {
        sys.step().unwrap();
    }
    // The carrier has died: the probe coasts.
    assert!(sys.particles().tags().iter().all(|&t| t != 0));
    let (_, v0) = probe(&sys);
    sys.step().unwrap();
    assert_eq!(probe(&sys).1, v0);
}

/// Two emitters' worth of particles (tags 0 and 1), each thrown at 4 m/s along +x from the
/// origin, in a system with the given forces and colliders.
fn two_layers(forces: Vec<Force>, colliders: Vec<Collider>) -> ParticleSystem {
    let mut sys = ParticleSystem::new(Settings { dt: 1e-3, capacity: 4000, ..Default::default() });
    for k in 0..3000u32 {
        let tag = k % 2;
        let y = 1.0 + (k / 2) as f32 * 1e-4;
        sys.add_particle(NewParticle {
            position: Vec3::new(0.0, y, 0.0),
            velocity: Vec3::new(4.0, 0.0, 0.0),
            tag,
            ..Default::default()
        })
        .unwrap();
    }
    sys.forces = forces;
    sys.colliders = colliders;
    sys
}

/// Layers (issue 14): a drag scoped to emitter 1 slows its particles as a drag on a system of
/// them alone does, bit for bit, and leaves emitter 0's at their speed (a system spanning
/// several tiles, in parallel); a gravity scoped to emitter 0 pulls only those down; a floor
/// scoped to emitter 1 stops those while the others fall through it.
#[test]
fn issue_14_scoped_forces_and_colliders_act_on_their_emitters_only() {
    let drag = ForceKind::LinearDrag(LinearDrag { b: 2.0 });
    let gravity = ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0));
    let floor = Collider {
        scope: Scope::of([1]).unwrap(),
        resilience: 0.0,
        ..Collider::new(ColliderShape::Plane { point: Vec3::new(0.0, 0.5, 0.0), normal: Vec3::Y })
    };
    let scoped = |kind: ForceKind, tag: u32| Force { scope: Scope::of([tag]).unwrap(), ..Force::from(kind) };
    let mut layered = two_layers(vec![scoped(drag.clone(), 1), scoped(gravity.clone(), 0)], vec![floor]);
    // The reference: everything acting on everything, then only the particles of each tag read.
    let mut everything = two_layers(vec![drag.clone().into()], vec![]);
    let mut falling = two_layers(vec![gravity.clone().into()], vec![]);
    for _ in 0..1000 {
        layered.step().unwrap();
        everything.step().unwrap();
        falling.step().unwrap();
    }
    let (p, e, f) = (layered.particles(), everything.particles(), falling.particles());
    for i in 0..p.len() {
        let k = e.ids().iter().position(|&id| id == p.ids()[i]).unwrap();
        let j = f.ids().iter().position(|&id| id == p.ids()[i]).unwrap();
        if p.tags()[i] == 1 {
            // Dragged as in a system where drag acts on all; no gravity; the floor is not met.
            assert_eq!(p.velocities()[i], e.velocities()[k], "particle {i} of the dragged layer");
            assert_eq!(p.positions()[i], e.positions()[k]);
        } else {
            // Thrown at 4 m/s with no drag, falling as under gravity alone, through the floor.
            assert_eq!(p.velocities()[i], f.velocities()[j], "particle {i} of the falling layer");
            assert!(p.positions()[i].y < 0.5 - 1.0, "it fell through the other layer's floor");
        }
    }
    // The diagnostics' potential counts the scoped gravity on its layer only.
    let u = layered.clone().diagnostics().potential;
    let want: f64 = (0..p.len())
        .filter(|&i| p.tags()[i] == 0)
        .map(|i| 9.81f32 as f64 * p.masses()[i] as f64 * p.positions()[i].y as f64)
        .sum();
    assert!((u - want).abs() < 1e-6 * want.abs(), "potential {u}, the falling layer's m·g·y {want}");
}

/// A floor scoped to one emitter stops that emitter's falling particles and no other's, and a
/// kill rule scoped to the other removes only its particles.
#[test]
fn issue_14_scoped_floor_and_kill_rule() {
    let gravity: Force = ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into();
    let floor = Collider {
        scope: Scope::of([1]).unwrap(),
        resilience: 0.0,
        ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
    };
    let mut sys = two_layers(vec![gravity], vec![floor]);
    sys.kill_rules.push(KillRule {
        scope: Scope::of([0]).unwrap(),
        ..KillWhen::Leave(Region::Box { min: Vec3::splat(-100.0), max: Vec3::new(100.0, 100.0, 100.0) }).into()
    });
    // The kill box reaches down to y = −100: the unstopped layer falls out of it within 5 s.
    for _ in 0..5000 {
        sys.step().unwrap();
    }
    let p = sys.particles();
    assert_eq!(p.len(), 1500, "the falling layer left the box and died; the stopped one lives");
    assert!(p.tags().iter().all(|&t| t == 1));
    assert!(p.positions().iter().all(|x| x.y.abs() < 1e-4), "the floor's layer rests on it");
}

/// Radial acceleration (issue 14): a particle at rest 2 m from the centre under a_r = 3 m/s²
/// moves straight out as x = 2 + a_r·t²/2 (RK4 is exact for it), whatever its mass. Tangential
/// acceleration starts it moving around the axis (counter-clockwise), at a_t·Δt after a step,
/// and its angular momentum about the axis grows at m·r·a_t.
#[test]
fn issue_14_radial_and_tangential_acceleration_match_their_motion() {
    for m in [0.5f32, 4.0] {
        let radial = ForceKind::Radial(RadialAcceleration { radial: 3.0, tangential: 0.0, ..Default::default() });
        let mut sys = single(Vec3::new(2.0, 0.0, 0.0), Vec3::ZERO, m, 1e-3, Integrator::Rk4, vec![radial]);
        run(&mut sys, 1000);
        let x = sys.particles().positions()[0];
        assert!((x - Vec3::new(3.5, 0.0, 0.0)).length() < 1e-4, "mass {m}: {x}, want (3.5, 0, 0)");
    }
    let swirl = ForceKind::Radial(RadialAcceleration { radial: 0.0, tangential: 1.5, ..Default::default() });
    let dt = 1e-3f32;
    let mut sys = single(Vec3::new(2.0, 0.0, 0.0), Vec3::ZERO, 2.0, dt, Integrator::Rk4, vec![swirl]);
    sys.step().unwrap();
    let v = sys.particles().velocities()[0];
    // Y × (2, 0, 0) points along −z.
    assert!((v - Vec3::new(0.0, 0.0, -1.5 * dt)).length() < 1e-6, "first step's velocity {v}");
    let momentum = |s: &ParticleSystem| {
        let (x, v) = (s.particles().positions()[0], s.particles().velocities()[0]);
        2.0 * x.cross(v).y as f64
    };
    let (start, mut expected) = (momentum(&sys), 0.0f64);
    for _ in 0..2000 {
        let r = sys.particles().positions()[0].length() as f64;
        sys.step().unwrap();
        let r1 = sys.particles().positions()[0].length() as f64;
        // dL/dt = m·r·a_t (a ⊥ r, in the plane normal to the axis), by the trapezoid rule.
        expected += 2.0 * 1.5 * 0.5 * (r + r1) * dt as f64;
    }
    let grown = momentum(&sys) - start;
    assert!((grown - expected).abs() < 1e-3 * expected, "angular momentum grew {grown}, ∫m·r·a_t dt = {expected}");
}

/// The speed limit (issue 14): a hard limit clamps a fast particle to the limit in one step
/// and holds a falling one at it; a finite rate lets the excess decay as e^(−rate·t), the same
/// at Δt = 0.1 s and 0.01 s.
#[test]
fn issue_14_speed_limit_clamps_or_lets_the_excess_decay_whatever_the_step() {
    let hard = ForceKind::SpeedLimit(SpeedLimit { max: 5.0, rate: f32::INFINITY });
    let mut sys =
        single(Vec3::ZERO, Vec3::new(6.0, 8.0, 0.0), 1.0, 0.01, Integrator::SymplecticEuler, vec![hard.clone()]);
    sys.step().unwrap();
    let v = sys.particles().velocities()[0];
    assert!((v.length() - 5.0).abs() < 1e-5 && (v.normalize() - Vec3::new(0.6, 0.8, 0.0)).length() < 1e-6, "{v}");
    let mut falling = single(
        Vec3::ZERO,
        Vec3::ZERO,
        1.0,
        0.01,
        Integrator::SymplecticEuler,
        vec![ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)), hard],
    );
    run(&mut falling, 300);
    assert!((falling.particles().velocities()[0].length() - 5.0).abs() < 1e-5, "held at the limit");
    for dt in [0.1f32, 0.01] {
        let soft = ForceKind::SpeedLimit(SpeedLimit { max: 5.0, rate: 2.0 });
        let mut sys = single(Vec3::ZERO, Vec3::new(10.0, 0.0, 0.0), 1.0, dt, Integrator::SymplecticEuler, vec![soft]);
        run(&mut sys, (1.0 / dt).round() as usize);
        let s = sys.particles().velocities()[0].length();
        let want = 5.0 + 5.0 * (-2.0f32).exp();
        assert!((s - want).abs() < 1e-4, "Δt = {dt}: speed {s} after 1 s, 5 + 5e^(−2) = {want}");
    }
}

/// Gusts (issue 14): under a constant wind w a particle relaxes as v = w + (v0 − w)e^(−bt/m);
/// under a wind ramping as w = k·t (keyframes) it follows with the lag of its time constant
/// τ = m/b: v = k(t − τ) + kτ·e^(−t/τ).
#[test]
fn issue_14_gust_follows_its_keyframed_wind() {
    let (m, b) = (1.0f32, 2.0f32);
    let steady = ForceKind::Gust(Gust { wind: Curve::from(Vec3::new(3.0, 0.0, 0.0)), drag: b });
    let mut sys = single(Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0), m, 1e-3, Integrator::Rk4, vec![steady]);
    run(&mut sys, 1000);
    let v = sys.particles().velocities()[0];
    let e = (-b / m).exp();
    let want = Vec3::new(3.0 * (1.0 - e), e, 0.0);
    assert!((v - want).length() < 1e-4, "steady wind: {v}, want {want}");
    let (k, b) = (4.0f32, 20.0f32);
    let ramp = Curve::keys([(0.0, Vec3::ZERO), (1.0, Vec3::new(k, 0.0, 0.0))]);
    let mut sys =
        single(Vec3::ZERO, Vec3::ZERO, m, 1e-3, Integrator::Rk4, vec![ForceKind::Gust(Gust { wind: ramp, drag: b })]);
    run(&mut sys, 500);
    let tau = m / b;
    let want = k * (0.5 - tau) + k * tau * (-0.5 / tau).exp();
    let v = sys.particles().velocities()[0].x;
    assert!((v - want).abs() < 1e-4, "ramping wind at t = 0.5: {v}, want {want}");
}
