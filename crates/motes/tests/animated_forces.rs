//! Animated force parameters (issue 19): a force's parameters follow keyframed curves, with the
//! motion they drive checked against the integral of the curve.

mod common;
use common::{run, single};
use motes::animate::{Animation, Track};
use motes::prelude::*;
use motes::{Curve, Ease};

/// An acceleration ramped by a slow-in/slow-out curve from 0 to A over T gives
/// v(t) = A·T·(s³ − s⁴/2), s = t/T (the integral of s²(3 − 2s)), to within the A·Δt of sampling
/// the curve at each step's start.
#[test]
fn eased_acceleration_gives_the_integral_of_its_curve() {
    let (a, big_t, dt) = (4.0f32, 2.0f32, 0.001f32);
    let mut sys =
        single(Vec3::ZERO, Vec3::ZERO, 1.0, dt, Integrator::SymplecticEuler, vec![ForceKind::Acceleration(Vec3::ZERO)]);
    sys.forces[0].animate.push(Animation {
        param: "value".into(),
        track: Track::Vector(Curve::eased([(0.0, Vec3::ZERO), (big_t, Vec3::new(a, 0.0, 0.0))], Ease::Smooth)),
    });
    for (steps, t) in [(500, 0.5f32), (1000, 1.5), (500, 2.0)] {
        run(&mut sys, steps);
        let s = t / big_t;
        let expected = a * big_t * (s.powi(3) - s.powi(4) / 2.0);
        let v = sys.particles().velocities()[0].x;
        assert!((v - expected).abs() < 1.5 * a * dt, "v({t}) = {v}, expected {expected}");
    }
    // After the last key the curve holds its value: a constant acceleration A.
    let v0 = sys.particles().velocities()[0].x;
    run(&mut sys, 1000);
    assert!((sys.particles().velocities()[0].x - v0 - a).abs() < 1e-3);
}

/// A vortex whose strength rises linearly from 0 to ω over 1 s turns a particle by ω·f(r)/2.
#[test]
fn a_vortex_turns_by_the_integral_of_its_animated_strength() {
    let (omega, dt) = (3.0f64, 0.001f32);
    let vortex = Vortex {
        center: Vec3::ZERO,
        axis: Vec3::Y,
        strength: 100.0,
        radius: 2.0,
        falloff: Falloff::Polynomial { d: 0.0 },
    };
    let mut sys =
        single(Vec3::new(1.0, 0.0, 0.0), Vec3::ZERO, 1.0, dt, Integrator::Rk4, vec![ForceKind::Vortex(vortex)]);
    sys.forces[0].animate.push(Animation {
        param: "strength".into(),
        track: Track::Number(Curve::keys([(0.0, 0.0), (1.0, omega as f32)])),
    });
    run(&mut sys, 1000);
    let f = 0.5625f64; // r = 0.5 of the radius: r⁴ − 2r² + 1
    let angle = omega * f / 2.0;
    let p = sys.particles().positions()[0].as_dvec3();
    let expected = glam::DVec3::new(angle.cos(), 0.0, -angle.sin());
    assert!((p - expected).length() < 2.0 * omega * f * dt as f64, "at {p}, expected {expected}");
    // The force holds the value of the last step's start, t = 0.999 s.
    let ForceKind::Vortex(v) = &sys.forces[0].kind else { panic!() };
    assert!((v.strength - omega as f32 * 0.999).abs() < 1e-5 && v.radius == 2.0);
}

/// An animated axis is set normalised; where its curve passes through zero the force keeps its
/// last direction instead of becoming NaN.
#[test]
fn an_animated_direction_is_normalised_and_survives_passing_through_zero() {
    let vortex = Vortex {
        center: Vec3::ZERO,
        axis: Vec3::Y,
        strength: 1.0,
        radius: 2.0,
        falloff: Falloff::Polynomial { d: 0.0 },
    };
    let mut sys =
        single(Vec3::new(1.0, 0.0, 0.0), Vec3::ZERO, 1.0, 0.01, Integrator::Rk4, vec![ForceKind::Vortex(vortex)]);
    sys.forces[0].animate.push(Animation {
        param: "axis".into(),
        track: Track::Vector(Curve::keys([(0.0, Vec3::Y * 3.0), (1.0, -Vec3::Y * 3.0)])),
    });
    run(&mut sys, 50); // t = 0.49: still +Y, scaled to length 1
    let ForceKind::Vortex(v) = &sys.forces[0].kind else { panic!() };
    assert!((v.axis - Vec3::Y).length() < 1e-6);
    run(&mut sys, 1); // t = 0.5: the curve is zero, the axis stays
    run(&mut sys, 49);
    let ForceKind::Vortex(v) = &sys.forces[0].kind else { panic!() };
    assert!((v.axis + Vec3::Y).length() < 1e-6);
    assert!(sys.particles().positions()[0].is_finite());
}

/// The spiral's rate on a curve: a particle's velocity turns by the curve's integral.
#[test]
fn a_spirals_animated_rate_turns_velocity_by_its_integral() {
    let spiral = Spiral { axis: Vec3::Y, rate: 0.0, rate_variation: 0.0, axis_variation: 0.0 };
    let mut sys = single(Vec3::ZERO, Vec3::X, 1.0, 0.001, Integrator::SymplecticEuler, vec![ForceKind::Spiral(spiral)]);
    sys.forces[0].animate.push(Animation {
        param: "rate".into(),
        track: Track::Number(Curve::eased([(0.0, 0.0), (1.0, 2.0)], Ease::Smooth)),
    });
    run(&mut sys, 1000);
    let v = sys.particles().velocities()[0];
    let turned = v.z.atan2(v.x).abs(); // ∫₀¹ 2·s²(3 − 2s) ds = 1 rad
    assert!((turned - 1.0).abs() < 5e-3, "turned {turned} rad");
    assert!((v.length() - 1.0).abs() < 1e-4);
}

/// Every kind's listed parameters are the fields it hands out, of the kind it says.
#[test]
fn every_listed_parameter_can_be_set() {
    use motes::animate::{ParamKind, ParamMut};
    let kinds = [
        ForceKind::Gravity(Vec3::ZERO),
        ForceKind::LinearDrag(LinearDrag { b: 1.0 }),
        ForceKind::Vortex(Vortex::default()),
        ForceKind::Spiral(Spiral { axis: Vec3::Y, rate: 1.0, rate_variation: 0.0, axis_variation: 0.0 }),
        ForceKind::CurlNoise(CurlNoise::default()),
    ];
    for mut k in kinds {
        for p in k.params() {
            let fits = matches!(
                (p.kind, k.param_mut(p.name)),
                (ParamKind::Number(_), Some(ParamMut::Number(_)))
                    | (ParamKind::Vector, Some(ParamMut::Vector(_) | ParamMut::Rate { .. }))
                    | (ParamKind::Direction, Some(ParamMut::Direction(_)))
            );
            assert!(fits, "{}.{}", k.name(), p.name);
        }
        assert!(k.param_mut("no such parameter").is_none());
    }
}

/// A curl noise whose scroll follows a curve moves its pattern by the scroll's integral: keyed
/// linearly from 0 to (0, 2, 0) over a second, the pattern has travelled (0, 1, 0) at t = 1 (not
/// rate·t = (0, 2, 0)), and it is the field a steady scroll of (0, 1, 0) gives at that time.
#[test]
fn an_animated_curl_noise_scroll_moves_the_pattern_by_its_integral() {
    let mut f: Force =
        ForceKind::CurlNoise(CurlNoise { amplitude: 1.0, frequency: 0.8, seed: 2, ..Default::default() }).into();
    f.animate.push(Animation {
        param: "scroll".into(),
        track: Track::Vector(Curve::keys([(0.0, Vec3::ZERO), (1.0, Vec3::new(0.0, 2.0, 0.0))])),
    });
    f.animate_to(1.0);
    let ForceKind::CurlNoise(n) = &f.kind else { unreachable!() };
    let (travel, at) = n.travel.unwrap();
    assert_eq!(at, 1.0);
    assert!((travel - Vec3::Y).length() < 1e-6, "{travel}");
    let steady = CurlNoise { amplitude: 1.0, frequency: 0.8, seed: 2, scroll: Vec3::Y, travel: None };
    for x in [Vec3::ZERO, Vec3::new(0.3, -1.2, 2.0), Vec3::new(-4.0, 0.5, 0.1)] {
        let (a, b) = (n.acceleration_at(x, 1.0), steady.acceleration_at(x, 1.0));
        assert!((a - b).length() < 1e-5 * b.length().max(1.0), "{a} vs {b}");
    }
    // Within the step the pattern moves on at the present rate: at t = 1.01, 0.02 further.
    let later = CurlNoise { scroll: Vec3::ZERO, travel: Some((Vec3::new(0.0, 1.02, 0.0), 0.0)), ..steady };
    let (a, b) = (n.acceleration_at(Vec3::ONE, 1.01), later.acceleration_at(Vec3::ONE, 1.01));
    assert!((a - b).length() < 1e-4 * b.length().max(1.0), "{a} vs {b}");
    // An eased curve integrates exactly too: smooth from 0 to 2 over [0, 2] averages 1.
    let c = Curve::eased([(0.0, Vec3::ZERO), (2.0, Vec3::splat(2.0))], Ease::Smooth);
    assert!((c.integral(2.0) - Vec3::splat(2.0)).length() < 1e-5);
    assert!((c.integral(3.0) - Vec3::splat(4.0)).length() < 1e-5, "holds its last value after");
}
