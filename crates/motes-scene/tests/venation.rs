//! Lecture 000's plants from particles (issue 19), from the scene files: the leaf's veins reach
//! the stem and sum their flows at every junction; the tree by a wall grows fewer branches on its
//! shaded side, by the ratio of the irradiance its light grid measured.

use motes::{DVec3, DeathCause};
use motes_interact::in_system::Venation;

fn load(name: &str, text: &str) -> motes_scene::Scene {
    motes_scene::load_str(&format!("{name}.toml"), text, None).unwrap()
}

/// Steps until every walker is gone (at most `limit` steps); returns the walkers' deaths.
fn grow(sys: &mut motes::ParticleSystem, limit: usize) -> usize {
    let mut deaths = 0;
    for _ in 0..limit {
        sys.step().unwrap();
        let ev = sys.events();
        assert!(ev.deaths.iter().all(|d| d.cause == DeathCause::Interaction(0)));
        deaths += ev.deaths.len();
        if sys.particles().is_empty() {
            return deaths;
        }
    }
    panic!("walkers left after {limit} steps: {}", sys.particles().len());
}

fn venation(sys: &motes::ParticleSystem) -> &Venation {
    sys.interactions[0].as_any().and_then(|a| a.downcast_ref::<Venation>()).expect("a venation")
}

#[test]
fn issue_19_the_leafs_veins_all_reach_the_stem_and_sum_their_flows_at_every_junction() {
    let mut sys = load("leaf", motes_scene::builtin("leaf").unwrap()).system;
    assert_eq!(sys.particles().len(), 1500);
    let deaths = grow(&mut sys, 2000);
    assert_eq!(deaths, 1500, "every walker dies once: merged, joined or at the stem");
    let net = sys.interactions[0].network().unwrap();
    assert!((0..net.len() as u32).all(|n| net.reaches_root(n)), "every path reaches the stem");
    // At every node, the flow out is the flow in plus what starts there: at each junction the
    // downstream cross-section is the sum of the upstream ones.
    assert!(net.worst_imbalance() < 1e-9, "{}", net.worst_imbalance());
    let into = net.inflows();
    let junctions: Vec<usize> = (0..net.len()).filter(|&n| into[n] >= 2).collect();
    assert!(junctions.len() > 300, "{} junctions", junctions.len());
    assert_eq!(net.flow[net.root as usize], 1500.0, "all 1,500 unit sizes arrive at the stem");
    // The walkers started on the blade.
    let v = venation(&sys);
    assert!(v.seeds().iter().all(|s| s.z == 0.0 && s.y > 0.0 && s.y < 1.6 && s.x.abs() < 0.5));
}

/// Fraction of the crown's irradiance (∫E over its volume) on its east side (x > 0), by
/// Monte Carlo over points uniform in the ellipsoid.
fn east_share_of_light(v: &Venation, centre: DVec3, radii: DVec3) -> f64 {
    let light = v.light.as_ref().expect("the tree's light grid");
    let mut rng = motes::rng::Stream::new(99, 1);
    let (mut east, mut all) = (0.0, 0.0);
    let mut n = 0;
    while n < 200_000 {
        let u = DVec3::new(rng.unit64(), rng.unit64(), rng.unit64()) * 2.0 - DVec3::ONE;
        if u.length_squared() > 1.0 {
            continue;
        }
        n += 1;
        let x = centre + u * radii;
        let e = light.at(x);
        all += e;
        if x.x > 0.0 {
            east += e;
        }
    }
    east / all
}

#[test]
fn issue_19_the_tree_grows_fewer_branches_on_the_side_its_wall_shades_by_the_irradiance_ratio() {
    let text = motes_scene::builtin("tree").unwrap();
    let (centre, radii) = (DVec3::new(0.0, 3.2, 0.0), DVec3::new(1.8, 1.4, 1.8));
    for walled in [true, false] {
        let text = if walled {
            text.to_string()
        } else {
            let start = text.find(", walls = [").unwrap();
            let end = text[start..].find("}] }").unwrap() + start + 2;
            format!("{}{}", &text[..start], &text[end..])
        };
        let mut sys = load("tree", &text).system;
        let n = sys.particles().len();
        let expected = east_share_of_light(venation(&sys), centre, radii);
        grow(&mut sys, 5000);
        let net = sys.interactions[0].network().unwrap();
        assert!((0..net.len() as u32).all(|k| net.reaches_root(k)));
        assert!(net.worst_imbalance() < 1e-9);
        // The trunk, at the root, is the thickest.
        assert!((0..net.len() as u32).all(|k| net.radius_at(k) <= net.radius_at(net.root)));
        // Branches: the twig ends, one per walker that no other merged into at its start.
        let tips = net.tips();
        assert!(tips.len() > n * 9 / 10, "{} tips of {n} walkers", tips.len());
        let east = tips.iter().filter(|&&k| net.positions[k as usize].x > 0.0).count() as f64 / tips.len() as f64;
        // Binomial deviation of the share over the tips.
        let sigma = (expected * (1.0 - expected) / tips.len() as f64).sqrt();
        assert!(
            (east - expected).abs() < 4.0 * sigma,
            "walled {walled}: east share of branches {east:.4}, of light {expected:.4} (σ {sigma:.4})"
        );
        // What the growth made: junctions (where walkers merged or joined) and the length of
        // the branches on each side.
        let into = net.inflows();
        let junctions: Vec<usize> = (0..net.len()).filter(|&k| into[k] >= 2).collect();
        let junctions_east =
            junctions.iter().filter(|&&k| net.positions[k].x > 0.0).count() as f64 / junctions.len() as f64;
        let (mut len_east, mut len_all) = (0.0, 0.0);
        for (k, &d) in net.down.iter().enumerate() {
            if d != motes::network::NONE {
                let (a, b) = (net.positions[k], net.positions[d as usize]);
                let l = a.distance(b);
                len_all += l;
                if 0.5 * (a.x + b.x) > 0.0 {
                    len_east += l;
                }
            }
        }
        let length_east = len_east / len_all;
        eprintln!(
            "walled {walled}: east share of light {expected:.4}, of twig ends {east:.4}, of junctions {junctions_east:.4}, of branch length {length_east:.4}"
        );
        // The light itself, read off the grid's nodes in the crown: darker on the wall's side.
        let light = venation(&sys).light.clone().unwrap();
        let (mut e, mut w) = ((0.0, 0), (0.0, 0));
        for (i, v) in light.values.iter().enumerate() {
            let [nx, ny, nz] = light.dims;
            let f = DVec3::new(
                (i % nx) as f64 / (nx - 1) as f64,
                ((i / nx) % ny) as f64 / (ny - 1) as f64,
                (i / (nx * ny)) as f64 / (nz - 1) as f64,
            );
            let x = light.min + (light.max - light.min) * f;
            if ((x - centre) / radii).length() <= 1.0 && x.x.abs() > 0.2 {
                let side = if x.x > 0.0 { &mut e } else { &mut w };
                side.0 += v;
                side.1 += 1;
            }
        }
        let node_ratio = (e.0 / f64::from(e.1)) / (w.0 / f64::from(w.1));
        if walled {
            assert!(expected < 0.45, "the wall shades the east side: {expected}");
            assert!(node_ratio < 0.85, "grid nodes east of the trunk get {node_ratio:.3} of the light of those west");
            // The growth follows: fewer junctions and less branch length on the shaded side.
            assert!(junctions_east < 0.47 && (junctions_east - expected).abs() < 0.05, "{junctions_east}");
            assert!(length_east < 0.47 && (length_east - expected).abs() < 0.06, "{length_east}");
        } else {
            assert!((expected - 0.5).abs() < 0.01, "without the wall the light is even: {expected}");
            assert!((node_ratio - 1.0).abs() < 0.03, "{node_ratio}");
            assert!((junctions_east - 0.5).abs() < 0.05 && (length_east - 0.5).abs() < 0.05);
        }
    }
}
