//! Lecture 001's fountain.cpp from its scene file (issue 19): drops on closed-form parabolas,
//! where they are after stepping is where the formula puts them at that time (so any instant
//! can be had without simulating), and they rise as high as the simulated fountain beside them.

use motes_interact::in_system::Parabolas;

#[test]
fn issue_19_closed_form_drops_are_where_their_parabola_puts_them_and_match_the_simulated_fountain() {
    let text = motes_scene::builtin("parabolas").unwrap();
    let mut sys = motes_scene::load_str("parabolas.toml", text, None).unwrap().system;
    let simulated = sys.emitters.iter().position(|e| e.name == "simulated").unwrap() as u32;
    let (mut top_sim, mut top_closed) = (0.0f32, 0.0f32);
    for _ in 0..600 {
        sys.step().unwrap();
        let p = sys.particles();
        for (x, tag) in p.positions().iter().zip(p.tags()) {
            if *tag == simulated {
                top_sim = top_sim.max(x.y);
            } else {
                top_closed = top_closed.max(x.y);
            }
        }
    }
    let fountain = sys.interactions[0].as_any().and_then(|a| a.downcast_ref::<Parabolas>()).expect("parabolas");
    let t = sys.time() as f32;
    let p = sys.particles();
    let mut checked = 0;
    let first = p.ids().iter().zip(p.tags()).filter(|(_, t)| **t != simulated).map(|(id, _)| *id).min().unwrap();
    for (i, (&id, &tag)) in p.ids().iter().zip(p.tags()).enumerate() {
        if tag == simulated {
            continue;
        }
        // Seeking: the formula at t, with no history, gives the stepped state exactly.
        let (x, v) = fountain.state_at(id - first, t);
        assert_eq!((p.positions()[i], p.velocities()[i]), (x, v));
        assert!(x.y >= -1e-4, "below the basin: {x}");
        checked += 1;
    }
    assert_eq!(checked, 3000);
    // Both rise to the fastest vertical launch's apex, 0.3 m + v²/2g with v ≤ 5 m/s: 1.574 m.
    let apex = 0.3 + 25.0 / (2.0 * 9.81);
    assert!((top_closed - apex).abs() < 0.02, "closed form tops at {top_closed}, apex {apex}");
    assert!((top_sim - apex).abs() < 0.03, "simulated tops at {top_sim}, apex {apex}");
}
