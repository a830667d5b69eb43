//! The robot arm of lecture 002 from its scene file (issue 19): a `[[chain]]` with eased joint
//! keys, an emitter on its tip whose ball leaves with dQ/dt, and the errors for chains.

use glam::{DVec2, DVec3};

/// The ball the arm lets go at t = 1 s, half way through the smooth swing from 0.6 s to 1.4 s,
/// leaves with the analytic tip velocity, every joint's rate (1.5 × its mean rate at the middle
/// of a smooth segment) with its ω × r, and then follows the parabola from there.
#[test]
fn issue_19_the_arms_ball_leaves_with_the_analytic_tip_velocity_and_follows_its_parabola() {
    let text = motes_scene::builtin("arm").unwrap();
    let mut sys = motes_scene::load_str("arm.toml", text, None).unwrap().system;
    let ball = sys.emitters.iter().position(|e| e.name == "ball").unwrap() as u32;
    let (base, lengths) = (DVec2::new(-2.0, 0.3), [1.2f64, 1.0, 0.45]);
    // Angles at t = 1 s (half way) and their rates, degrees and degrees per second.
    let mid = [(50.0 - 20.0) / 2.0, (50.0 - 10.0) / 2.0, (30.0 - 30.0) / 2.0f64];
    let rate = [-70.0, -60.0, -60.0f64].map(|d| 1.5 * d / 0.8);
    let (mut q, mut dq, mut angle, mut omega) = (base, DVec2::ZERO, 0.0f64, 0.0f64);
    for k in 0..3 {
        angle += mid[k].to_radians();
        omega += rate[k].to_radians();
        // R(α)·(0, L) = L·(−sin α, cos α); its derivative L·α̇·(−cos α, −sin α).
        q += lengths[k] * DVec2::new(-angle.sin(), angle.cos());
        dq += lengths[k] * omega * DVec2::new(-angle.cos(), -angle.sin());
    }
    let mut born = None;
    while sys.time() < 1.6 {
        sys.step().unwrap();
        if let Some(b) = sys.events().births.iter().find(|b| b.emitter == ball) {
            born = Some((b.position, b.velocity, sys.time()));
        }
    }
    let (x0, v0, _) = born.expect("the ball is thrown");
    assert!((x0.as_dvec3() - DVec3::new(q.x, q.y, 0.0)).length() < 1e-4, "released at {x0}, the tip is at {q}");
    assert!((v0.as_dvec3() - DVec3::new(dq.x, dq.y, 0.0)).length() < 1e-3 * dq.length(), "v = {v0}, dQ/dt = {dq}");
    let p = sys.particles();
    let i = (0..p.len()).find(|&i| p.tags()[i] == ball).unwrap();
    let tau = sys.time() - 1.0;
    let expected = DVec3::new(q.x + dq.x * tau, q.y + dq.y * tau - 0.5 * 9.81 * tau * tau, 0.0);
    let x = p.positions()[i].as_dvec3();
    assert!(x.y > 0.3, "still in the air");
    // Symplectic Euler with dt = 2 ms: off the parabola by about g·τ·dt/2.
    assert!((x - expected).length() < 9.81 * tau * 0.002, "at {x}, the parabola is at {expected}");
}

#[test]
fn issue_19_chain_mistakes_are_errors_at_the_line() {
    let text = motes_scene::builtin("arm").unwrap();
    for (find, replace, expect) in [
        ("name = \"ball\"\nchain = \"arm\"", "name = \"ball\"\nchain = \"amr\"", "no chain is named \"amr\""),
        ("link = 2", "link = 9", "link 9 is past its tip"),
    ] {
        assert!(text.contains(find), "{find}");
        let bad = text.replacen(find, replace, 1);
        let Err(err) = motes_scene::load_str("arm.toml", &bad, None) else { panic!("{replace}: loads") };
        assert!(err.plain().contains(expect), "{replace}: {}", err.plain());
        let line = bad.lines().position(|l| replace.lines().last().is_some_and(|r| l.contains(r))).unwrap() + 1;
        assert!(err.to_string().contains(&format!("arm.toml:{line}:")), "{replace}: {err}");
    }
    // A chain without joints, and a joint's axis of zero length.
    let start = text.find("joints = [").unwrap();
    let end = text[start..].find("\n]\n").unwrap() + start + 3;
    let bare = format!("{}joints = []\n{}", &text[..start], &text[end..]);
    let Err(err) = motes_scene::load_str("arm.toml", &bare, None) else { panic!("no joints loads") };
    assert!(err.plain().contains("a chain needs at least one joint"), "{}", err.plain());
    let flat = text.replacen("axis = [0, 0, 1]", "axis = [0, 0, 0]", 1);
    let Err(err) = motes_scene::load_str("arm.toml", &flat, None) else { panic!("a zero axis loads") };
    assert!(err.plain().contains("axis"), "{}", err.plain());
}
