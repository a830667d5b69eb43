//! Springs and implicit integration (issue 5).

use glam::DVec3;
use motes_interact::implicit::Implicit;
use motes_interact::springs::SpringNet;

/// One spring hanging under gravity settles at extension m·g/k, with every integrator.
#[test]
fn issue_5_hanging_spring_settles_at_mg_over_k() {
    let (m, g, k, rest) = (0.3, 9.81, 40.0, 1.0);
    for method in ["symplectic", "implicit"] {
        let mut net = SpringNet::default();
        let top = net.add(DVec3::ZERO, 1.0);
        let bob = net.add(DVec3::new(0.0, -rest, 0.0), m);
        net.join(top, bob, k, 0.8);
        net.pinned[0] = true;
        net.gravity = DVec3::new(0.0, -g, 0.0);
        let (mut scratch, mut imp) = (Vec::new(), Implicit::default());
        for _ in 0..20_000 {
            match method {
                "symplectic" => net.step_symplectic_euler(1e-3, &mut scratch),
                _ => imp.step(&mut net, 1e-3),
            }
        }
        let extension = (net.pos[1] - net.pos[0]).length() - rest;
        let want = m * g / k;
        assert!((extension - want).abs() < 1e-6 * want, "{method}: extension {extension}, m·g/k = {want}");
        assert!(net.vel[1].length() < 1e-6, "{method}: at rest");
    }
}

/// A cloth at a stiffness and step where explicit Euler explodes stays bounded with backward
/// Euler (both halves asserted), and its energy does not grow.
#[test]
fn issue_5_stiff_cloth_explodes_explicitly_and_stays_bounded_implicitly() {
    let make = || {
        let mut c = SpringNet::cloth(DVec3::ZERO, 12, 12, 0.1, 0.5, 2000.0, 0.5);
        c.gravity = DVec3::new(0.0, -9.81, 0.0);
        c
    };
    let h = 0.01;
    let bounded = |c: &SpringNet| c.pos.iter().all(|x| x.is_finite() && x.length() < 10.0);
    let mut explicit = make();
    let mut scratch = Vec::new();
    let mut blew = false;
    for _ in 0..500 {
        explicit.step_explicit_euler(h, &mut scratch);
        if !bounded(&explicit) {
            blew = true;
            break;
        }
    }
    assert!(blew, "explicit Euler was expected to explode at k = 2000 N/m, h = 10 ms");
    let mut implicit = make();
    let mut imp = Implicit::default();
    let e0 = implicit.energy();
    for step in 0..500 {
        imp.step(&mut implicit, h);
        assert!(bounded(&implicit), "implicit cloth left the box at step {step}");
        assert!(implicit.energy() <= e0 + 1e-9, "backward Euler only loses energy");
    }
    // It hangs: the loose top edge between the pins sags, the cloth stretches down, the pinned
    // corners have not moved.
    assert!(implicit.pos[12 * 11 + 6].y < 1.1 - 1e-3, "top edge at {}", implicit.pos[12 * 11 + 6].y);
    assert!(implicit.pos[0].y < -1e-3, "bottom corner at {}", implicit.pos[0].y);
    assert_eq!(implicit.pos[12 * 11], DVec3::new(0.0, 1.1, 0.0));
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
    let mut imp = Implicit::default();
    for _ in 0..200 {
        imp.step(&mut jelly, 0.005);
    }
    let p1: DVec3 = jelly.vel.iter().zip(&jelly.mass).map(|(v, m)| *v * *m).sum();
    assert!((p1 - p0).length() < 1e-9 * p0.length().max(1.0), "momentum {p0} → {p1}");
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
    let mut imp = Implicit::default();
    imp.tolerance = 1e-6;
    for _ in 0..300 {
        imp.step(&mut flag, 1.0 / 200.0);
    }
    let mean_z = flag.pos.iter().map(|x| x.z).sum::<f64>() / flag.pos.len() as f64;
    assert!(mean_z > 0.2, "the flag streams downstream: mean z {mean_z}");
    assert!(flag.pos.iter().enumerate().filter(|(i, _)| i % 16 == 0).all(|(_, x)| x.z == 0.0), "the pole holds");
}

/// A rope loaded past its tear strain breaks, and what hangs below the break falls freely.
#[test]
fn issue_5_overstretched_rope_tears() {
    let mut rope = SpringNet::rope(DVec3::ZERO, DVec3::new(0.0, -1.0, 0.0), 6, 0.05, 50.0, 0.1);
    rope.gravity = DVec3::new(0.0, -9.81, 0.0);
    rope.mass[5] = 5.0; // a heavy weight: 49 N on springs that stretch 0.2 m per 10 N
    rope.tear_strain = Some(0.5);
    let mut imp = Implicit::default();
    let mut broke_at = None;
    for step in 0..400 {
        imp.step(&mut rope, 1e-3);
        if broke_at.is_none() && rope.springs.len() < 5 {
            broke_at = Some(step);
        }
    }
    assert!(broke_at.is_some(), "the rope should have torn");
    // The weight is in free fall since the break: its speed grew by g per second.
    assert!(rope.vel[5].y < -1.0, "weight falling at {}", rope.vel[5].y);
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
