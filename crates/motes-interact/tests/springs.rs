//! Springs and implicit integration (issue 5), stepped as particles of the one
//! `ParticleSystem` (issue 13): a network joined into a double-precision system, explicit under
//! the system's integrator or backward Euler.

use glam::DVec3;
use motes::prelude::*;
use motes_interact::in_system::SpringInteraction;
use motes_interact::scientific::Bodies;
use motes_interact::springs::SpringNet;

/// `net` as the particles of a double-precision system stepped at `h` by `integrator`, its
/// gravity a force of the system; `implicit`: backward Euler for the springs.
fn network(net: &SpringNet, h: f64, integrator: Integrator, implicit: bool) -> ParticleSystem {
    let settings = Settings {
        dt: h,
        integrator,
        precision: Precision::F64,
        capacity: net.pos.len(),
        parallel: false,
        ..Default::default()
    };
    let mut sys = ParticleSystem::new(settings);
    if net.gravity != DVec3::ZERO {
        sys.forces.push(ForceKind::Gravity(net.gravity.as_vec3()).into());
    }
    let (mut springs, ids) = SpringInteraction::join(&mut sys, net, NewParticle::default()).expect("room");
    assert!(ids.iter().enumerate().all(|(k, &id)| id == k as u64), "a fresh system numbers them in order");
    springs.implicit = implicit;
    sys.interactions.push(Box::new(springs));
    sys
}

/// The springs the network still has.
fn springs_left(sys: &ParticleSystem) -> usize {
    let any = sys.interactions[0].as_any().expect("in-tree interactions can be read");
    any.downcast_ref::<SpringInteraction>().expect("a spring network").springs.len()
}

/// One spring hanging under gravity settles at extension m·g/k, explicitly (symplectic Euler)
/// and implicitly.
#[test]
fn issue_5_hanging_spring_settles_at_mg_over_k() {
    let (m, k, rest) = (0.3, 40.0, 1.0);
    for implicit in [false, true] {
        let mut net = SpringNet::default();
        let top = net.add(DVec3::ZERO, 1.0);
        let bob = net.add(DVec3::new(0.0, -rest, 0.0), m);
        net.join(top, bob, k, 0.8);
        net.pinned[0] = true;
        net.gravity = DVec3::new(0.0, -9.81, 0.0);
        let mut sys = network(&net, 1e-3, Integrator::SymplecticEuler, implicit);
        for _ in 0..20_000 {
            sys.step().unwrap();
        }
        let b = Bodies::of(&sys);
        let extension = (b.pos[1] - b.pos[0]).length() - rest;
        // The system's gravity is f32: 9.81 as it rounds.
        let want = m * f64::from(9.81f32) / k;
        assert!((extension - want).abs() < 1e-6 * want, "implicit {implicit}: extension {extension}, m·g/k = {want}");
        assert!(b.vel[1].length() < 1e-6, "implicit {implicit}: at rest");
    }
}

/// A cloth at a stiffness and step where explicit Euler explodes (the system stops it with a
/// blow-up, or it leaves the box) stays bounded with backward Euler (both halves asserted), and
/// its energy does not grow.
#[test]
fn issue_5_stiff_cloth_explodes_explicitly_and_stays_bounded_implicitly() {
    let mut cloth = SpringNet::cloth(DVec3::ZERO, 12, 12, 0.1, 0.5, 2000.0, 0.5);
    cloth.gravity = DVec3::new(0.0, -9.81, 0.0);
    let h = 0.01;
    let bounded = |s: &ParticleSystem| Bodies::of(s).pos.iter().all(|x| x.is_finite() && x.length() < 10.0);
    let mut explicit = network(&cloth, h, Integrator::Euler, false);
    let blew = (0..500).any(|_| explicit.step().is_err() || !bounded(&explicit));
    assert!(blew, "explicit Euler was expected to explode at k = 2000 N/m, h = 10 ms");
    let mut implicit = network(&cloth, h, Integrator::SymplecticEuler, true);
    let e0 = implicit.diagnostics().total();
    for step in 0..500 {
        implicit.step().unwrap();
        assert!(bounded(&implicit), "implicit cloth left the box at step {step}");
        assert!(implicit.diagnostics().total() <= e0 + 1e-9, "backward Euler only loses energy");
    }
    // It hangs: the loose top edge between the pins sags, the cloth stretches down, the pinned
    // corners have not moved.
    let pos = Bodies::of(&implicit).pos;
    assert!(pos[12 * 11 + 6].y < 1.1 - 1e-3, "top edge at {}", pos[12 * 11 + 6].y);
    assert!(pos[0].y < -1e-3, "bottom corner at {}", pos[0].y);
    assert_eq!(pos[12 * 11], DVec3::new(0.0, 1.1, 0.0));
}

/// The builders: a rope's springs are at rest length, the jelly lattice joins 26 neighbours in
/// the interior, and a free jelly cube keeps its momentum (springs are internal forces).
#[test]
fn issue_5_spring_networks_are_built_at_rest_and_conserve_momentum() {
    let rope = SpringNet::rope(DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0), 11, 1.0, 100.0, 0.1);
    assert_eq!(rope.springs.len(), 10);
    assert!(rope.springs.iter().all(|s| (s.rest - 0.2).abs() < 1e-12));
    let mut jelly = SpringNet::lattice(DVec3::ZERO, 4, 0.25, 1.0, 500.0, 0.5);
    // Edges 3·(n − 1)·n², face diagonals 6·(n − 1)²·n, body diagonals 4·(n − 1)³.
    assert_eq!(jelly.springs.len(), 3 * 3 * 16 + 6 * 9 * 4 + 4 * 27);
    jelly.vel.iter_mut().enumerate().for_each(|(i, v)| *v = DVec3::new((i % 3) as f64, 1.0, -((i % 5) as f64)) * 0.3);
    let p0: DVec3 = jelly.vel.iter().zip(&jelly.mass).map(|(v, m)| *v * *m).sum();
    // Explicitly at a step it is stable at (h·ω ≈ 0.45), and by backward Euler at ten times it.
    for (implicit, h, steps) in [(false, 0.0005, 2000), (true, 0.005, 200)] {
        let mut sys = network(&jelly, h, Integrator::SymplecticEuler, implicit);
        for _ in 0..steps {
            sys.step().unwrap();
        }
        let p1 = sys.momentum();
        assert!((p1 - p0).length() < 1e-9 * p0.length().max(1.0), "implicit {implicit}: momentum {p0} → {p1}");
    }
}

/// Aerodynamic drag on a flat plate square to the wind is ½·ρ·C_d·A·|w|² along the wind, and
/// nothing edge-on; a flag pinned along one edge is pushed downstream by the wind.
#[test]
fn issue_5_flag_in_wind_feels_plate_drag_and_streams_downstream() {
    use motes_interact::springs::{Air, triangle_drag};
    let air = Air { wind: DVec3::new(0.0, 0.0, 8.0), density: 1.2, drag_coefficient: 1.1 };
    let tri = [DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 2.0, 0.0)];
    let f = triangle_drag(tri, [DVec3::ZERO; 3], &air);
    let want = 0.5 * 1.2 * 1.1 * 1.0 * 64.0;
    assert!((f - DVec3::new(0.0, 0.0, want)).length() < 1e-9 * want, "{f} vs {want}");
    let edge_on = triangle_drag([DVec3::ZERO, DVec3::X, DVec3::Z], [DVec3::ZERO; 3], &air);
    assert!(edge_on.length() < 1e-12);
    // The flag: 16 × 10 in the xy plane, pinned along its left edge, wind along +z.
    let mut flag = SpringNet::cloth(DVec3::ZERO, 16, 10, 0.1, 0.3, 800.0, 0.2);
    flag.pinned.iter_mut().enumerate().for_each(|(i, p)| *p = i % 16 == 0);
    flag.gravity = DVec3::new(0.0, -9.81, 0.0);
    flag.air = air;
    let mut sys = network(&flag, 1.0 / 200.0, Integrator::SymplecticEuler, true);
    for _ in 0..300 {
        sys.step().unwrap();
    }
    let pos = Bodies::of(&sys).pos;
    let mean_z = pos.iter().map(|x| x.z).sum::<f64>() / pos.len() as f64;
    assert!(mean_z > 0.2, "the flag streams downstream: mean z {mean_z}");
    assert!(pos.iter().enumerate().filter(|(i, _)| i % 16 == 0).all(|(_, x)| x.z == 0.0), "the pole holds");
}

/// A rope loaded past its tear strain breaks, and what hangs below the break falls freely.
#[test]
fn issue_5_overstretched_rope_tears() {
    let mut rope = SpringNet::rope(DVec3::ZERO, DVec3::new(0.0, -1.0, 0.0), 6, 0.05, 50.0, 0.1);
    rope.gravity = DVec3::new(0.0, -9.81, 0.0);
    rope.mass[5] = 5.0; // a heavy weight: 49 N on springs that stretch 0.2 m per 10 N
    rope.tear_strain = Some(0.5);
    let mut sys = network(&rope, 1e-3, Integrator::SymplecticEuler, true);
    let mut broke_at = None;
    for step in 0..400 {
        sys.step().unwrap();
        if broke_at.is_none() && springs_left(&sys) < 5 {
            broke_at = Some(step);
        }
    }
    let broke_at = broke_at.expect("the rope should have torn");
    // The weight is in free fall since the break: its speed grew by g per second.
    let v = Bodies::of(&sys).vel[5].y;
    let fall = (400 - broke_at) as f64 * 1e-3 * 9.81;
    assert!(v < -0.9 * fall, "weight falling at {v} m/s, {fall} m/s gained since the break at step {broke_at}");
}

/// A cloth torn across: the springs that span the cut break, and so do the triangles along
/// them (no air pushes across the gap), while the triangles on either side stay.
#[test]
fn issue_5_torn_cloth_loses_the_triangles_along_the_tear() {
    let (w, h) = (6usize, 6usize);
    let mut cloth = SpringNet::cloth(DVec3::ZERO, w, h, 0.1, 0.5, 100.0, 0.0);
    let triangles = cloth.triangles.len();
    assert_eq!(triangles, 2 * (w - 1) * (h - 1));
    // Rows 0..3 pulled 0.5 m down: every spring between row 2 and row 3 (and the bend springs
    // across) is stretched far past the tear strain; none within the two halves is.
    for x in cloth.pos.iter_mut().take(3 * w) {
        x.y -= 0.5;
    }
    cloth.tear_strain = Some(0.5);
    let broken = cloth.tear();
    let row = |i: u32| i as usize / w;
    let spans = |a: u32, b: u32| (row(a) < 3) != (row(b) < 3);
    assert!(cloth.springs.iter().all(|s| !spans(s.a, s.b)), "no spring spans the cut");
    // Per column pair across rows 2–3: vertical (w), diagonals (2·(w − 1)), bend springs from
    // rows 1 and 2 (2·w).
    assert_eq!(broken, w + 2 * (w - 1) + 2 * w);
    // The row of squares between rows 2 and 3 lost both its triangles; the rest remain.
    assert_eq!(cloth.triangles.len(), triangles - 2 * (w - 1));
    assert!(cloth.triangles.iter().all(|t| t.iter().all(|&k| row(k) < 3) || t.iter().all(|&k| row(k) >= 3)));
}
