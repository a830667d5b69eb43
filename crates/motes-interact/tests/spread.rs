//! Spreading points evenly over a surface by repulsion (Turk; issue 19): random points on a
//! sphere end with nearest-neighbour distances whose coefficient of variation is below 0.1,
//! every point on the surface.

use motes::prelude::*;
use motes_interact::in_system::{Spread, Surface};

fn cv_of_nearest(x: &[Vec3]) -> f32 {
    let d: Vec<f32> = (0..x.len())
        .map(|i| (0..x.len()).filter(|&j| j != i).map(|j| x[i].distance(x[j])).fold(f32::INFINITY, f32::min))
        .collect();
    let mean = d.iter().sum::<f32>() / d.len() as f32;
    let var = d.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / d.len() as f32;
    var.sqrt() / mean
}

#[test]
fn issue_19_repulsion_spreads_random_points_evenly_over_a_sphere() {
    let n = 400;
    let surface = Surface::Sphere { center: Vec3::ZERO, radius: 1.0 };
    let mut sys = ParticleSystem::new(Settings { dt: 0.01, seed: 2, capacity: n, ..Default::default() });
    let mut rng = motes::rng::Stream::new(8, 8);
    for _ in 0..n {
        sys.add_particle(NewParticle { position: rng.unit_vector(), lifetime: f32::INFINITY, ..Default::default() });
    }
    let before = cv_of_nearest(sys.particles().positions());
    let r = Spread::turk_radius(&surface, n);
    sys.interactions.push(Box::new(Spread::new(surface, r, 20.0)));
    sys.forces.push(ForceKind::LinearDrag(LinearDrag { b: 4.0 }).into());
    for _ in 0..1500 {
        sys.step().unwrap();
    }
    let after = cv_of_nearest(sys.particles().positions());
    eprintln!("coefficient of variation of the nearest-neighbour distance: {before:.3} → {after:.3} (r = {r:.3} m)");
    assert!(before > 0.3, "random points are uneven: {before}");
    assert!(after < 0.1, "spread evenly: {after}");
    assert!(sys.particles().positions().iter().all(|x| (x.length() - 1.0).abs() < 1e-5), "on the sphere");
}
