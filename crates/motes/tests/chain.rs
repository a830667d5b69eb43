//! Kinematic chains (issue 19, lecture 002's robot arm): link frames, the tip's velocity dQ/dt
//! from the joint rates, and a ball thrown from the tip on the parabola that dQ/dt gives.

use motes::chain::{Chain, ChainLink, Joint};
use motes::prelude::*;
use motes::{Ease, Shape};
use std::sync::Arc;

/// A three-joint arm with joints about different axes and eased angle keys.
fn arm() -> Chain {
    Chain {
        base: AnimatedTransform::at(Vec3::new(0.5, 0.2, -0.3)),
        joints: vec![
            Joint {
                axis: Vec3::Y,
                angle: Curve::eased([(0.0, 0.0), (2.0, 1.2)], Ease::Smooth),
                offset: Vec3::new(0.0, 0.8, 0.0),
            },
            Joint { axis: Vec3::Z, angle: Curve::keys([(0.0, 0.3), (2.0, -0.9)]), offset: Vec3::new(1.0, 0.0, 0.0) },
            Joint {
                axis: Vec3::new(1.0, 1.0, 0.0).normalize(),
                angle: Curve::eased([(0.0, -0.5), (1.0, 0.4), (2.0, 0.1)], Ease::Spline),
                offset: Vec3::new(0.6, 0.1, 0.0),
            },
        ],
    }
}

/// Every link's velocity (and the tip's) is the derivative of its position, and a point fixed
/// on a link moves at v_link + ω × r: the analytic rates agree with central differences.
#[test]
fn issue_19_link_velocities_are_the_derivatives_of_their_positions() {
    let chain = Arc::new(arm());
    for link in 0..=3 {
        let on = AnimatedTransform {
            translation: Curve::Constant(Vec3::new(0.1, 0.2, 0.05)),
            on: Some(ChainLink { chain: chain.clone(), link, time_offset: 0.0 }),
            ..Default::default()
        };
        for t in [0.3f32, 0.9, 1.4, 1.8] {
            let h = 1e-3;
            let numeric = (on.pose(t + h).translation - on.pose(t - h).translation) / (2.0 * h);
            let analytic = on.pose(t).velocity;
            assert!(
                (numeric - analytic).length() < 2e-3 * analytic.length().max(1.0),
                "link {link} at {t}: {numeric} vs {analytic}"
            );
        }
    }
    // The tip sits at the end of the last offset.
    let tip = chain.link(0.0, 3).pose.translation;
    let r = |axis: Vec3, a: f32| Quat::from_axis_angle(axis, a);
    let (q0, q1, q2) = (r(Vec3::Y, 0.0), r(Vec3::Z, 0.3), r(Vec3::new(1.0, 1.0, 0.0).normalize(), -0.5));
    let expected = Vec3::new(0.5, 0.2, -0.3)
        + q0 * (Vec3::new(0.0, 0.8, 0.0) + q1 * (Vec3::new(1.0, 0.0, 0.0) + q2 * Vec3::new(0.6, 0.1, 0.0)));
    assert!((tip - expected).length() < 1e-5, "{tip} vs {expected}");
}

/// A planar two-link arm swings up (θ and φ linear in time); a ball released from its tip at
/// t_r = 0.5 s, inheriting the tip's velocity, follows Q(t_r) + Q̇(t_r)·τ + ½gτ², with
/// Q̇ = L₁θ̇(−sin θ, cos θ) + L₂(θ̇ + φ̇)(−sin(θ + φ), cos(θ + φ)) from the chain's own formula.
#[test]
fn issue_19_a_ball_thrown_from_the_arm_follows_the_parabola_of_the_tip_velocity() {
    let (l1, l2) = (1.0f64, 0.7f64);
    let (th0, th_rate, ph0, ph_rate) = (-0.4f64, 2.0f64, 0.2f64, 3.0f64);
    let chain = Arc::new(Chain {
        base: AnimatedTransform::default(),
        joints: vec![
            Joint {
                axis: Vec3::Z,
                angle: Curve::keys([(0.0, th0 as f32), (1.0, (th0 + th_rate) as f32)]),
                offset: Vec3::new(l1 as f32, 0.0, 0.0),
            },
            Joint {
                axis: Vec3::Z,
                angle: Curve::keys([(0.0, ph0 as f32), (1.0, (ph0 + ph_rate) as f32)]),
                offset: Vec3::new(l2 as f32, 0.0, 0.0),
            },
        ],
    });
    let t_r = 0.5f64;
    let mut sys = ParticleSystem::new(Settings {
        dt: 0.001,
        seed: 1,
        integrator: Integrator::VelocityVerlet,
        ..Default::default()
    });
    sys.emitters.push(Emitter {
        shape: Shape::Point,
        transform: AnimatedTransform { on: Some(ChainLink { chain, link: 2, time_offset: 0.0 }), ..Default::default() },
        speed: 0.0.into(),
        lifetime: 10.0.into(),
        inherit_velocity: 1.0,
        bursts: vec![Burst { time: t_r as f32, count: 1, ..Default::default() }],
        ..Default::default()
    });
    let g = -9.81f64;
    sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, g as f32, 0.0)).into());
    let (th, ph) = (th0 + th_rate * t_r, ph0 + ph_rate * t_r);
    let q = glam::DVec2::new(l1 * th.cos() + l2 * (th + ph).cos(), l1 * th.sin() + l2 * (th + ph).sin());
    let dq = glam::DVec2::new(
        -l1 * th_rate * th.sin() - l2 * (th_rate + ph_rate) * (th + ph).sin(),
        l1 * th_rate * th.cos() + l2 * (th_rate + ph_rate) * (th + ph).cos(),
    );
    for _ in 0..1500 {
        sys.step().unwrap();
    }
    let p = sys.particles();
    assert_eq!(p.len(), 1);
    let tau = sys.time() - t_r;
    let x = p.positions()[0].as_dvec3();
    let expected = glam::DVec3::new(q.x + dq.x * tau, q.y + dq.y * tau + 0.5 * g * tau * tau, 0.0);
    assert!((x - expected).length() < 2e-3, "at {x}, the parabola is at {expected} (τ = {tau})");
    // Without ω × r (only the base's translation keys) the ball would drop from rest: far off.
    let dropped = glam::DVec3::new(q.x, q.y + 0.5 * g * tau * tau, 0.0);
    assert!((x - dropped).length() > 1.0);
}
