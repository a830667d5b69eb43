//! `ParticleSystem::diagnostics` (issue 5): the conserved quantities of a system, checked on
//! configurations worked out by hand and on motions that conserve them.

use motes::prelude::*;
use motes::{AnchorSpring, PointAttractor};

fn one_particle(forces: Vec<ForceKind>, x: Vec3, v: Vec3, m: f32, integrator: Integrator) -> ParticleSystem {
    let mut sys =
        ParticleSystem::new(Settings { dt: 1e-3, integrator, capacity: 4, parallel: false, ..Default::default() });
    sys.forces.extend(forces.into_iter().map(Force::from));
    sys.add_particle(NewParticle { position: x, velocity: v, mass: m, ..Default::default() }).unwrap();
    sys
}

/// Each field's potential, by hand: gravity −m·g·x, an attractor m·(−k/√(r² + ε²)) (constant
/// beyond its radius), an anchor spring ½k|x − a|²; kinetic ½mv², momentum mv, angular
/// momentum m·x × v.
#[test]
fn issue_5_diagnostics_of_a_particle_by_hand() {
    let x = Vec3::new(1.0, 2.0, 0.0);
    let v = Vec3::new(0.0, 0.0, 3.0);
    let d = |f: ForceKind| one_particle(vec![f], x, v, 0.5, Integrator::SymplecticEuler).diagnostics();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-5 * b.abs().max(1.0);
    let g = d(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)));
    assert!(close(g.potential, 0.5 * 9.81 * 2.0), "{}", g.potential);
    assert!(close(g.kinetic, 0.5 * 0.5 * 9.0) && close(g.total(), g.kinetic + g.potential));
    assert!((g.momentum - glam::DVec3::new(0.0, 0.0, 1.5)).length() < 1e-6);
    // m·x × v = 0.5·(2·3, −1·3, 0).
    assert!((g.angular_momentum - glam::DVec3::new(3.0, -1.5, 0.0)).length() < 1e-6, "{}", g.angular_momentum);
    let a =
        d(ForceKind::PointAttractor(PointAttractor { center: Vec3::ZERO, strength: 3.0, softening: 0.0, radius: 0.0 }));
    assert!(close(a.potential, -0.5 * 3.0 / 5f64.sqrt()), "{}", a.potential);
    let far =
        d(ForceKind::PointAttractor(PointAttractor { center: Vec3::ZERO, strength: 3.0, softening: 0.0, radius: 1.0 }));
    assert!(close(far.potential, -0.5 * 3.0), "beyond the radius: the value at it, {}", far.potential);
    let s = d(ForceKind::AnchorSpring(AnchorSpring { anchor: Vec3::new(1.0, 0.0, 0.0), stiffness: 2.0, damping: 0.0 }));
    assert!(close(s.potential, 0.5 * 2.0 * 4.0), "{}", s.potential);
    assert!(close(d(ForceKind::LinearDrag(motes::LinearDrag { b: 1.0 })).potential, 0.0));
}

/// A particle on an anchor spring, in a uniform field and around an attractor, under velocity
/// Verlet: the total energy the diagnostics report is conserved (bounded error, second order:
/// about 4× smaller when Δt is halved), and an attractor's orbit keeps its angular momentum.
#[test]
fn issue_5_diagnostics_energy_is_conserved_by_conservative_fields() {
    let worst = |dt: f32| {
        let forces = vec![
            ForceKind::AnchorSpring(AnchorSpring { anchor: Vec3::ZERO, stiffness: 4.0, damping: 0.0 }),
            ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)),
        ];
        let mut sys =
            one_particle(forces, Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.5), 1.0, Integrator::VelocityVerlet);
        sys.settings.dt = dt as f64;
        let e0 = sys.diagnostics().total();
        let mut worst = 0.0f64;
        for _ in 0..(5.0 / dt) as usize {
            sys.step().unwrap();
            worst = worst.max((sys.diagnostics().total() - e0).abs());
        }
        worst
    };
    let (coarse, fine) = (worst(0.01), worst(0.005));
    assert!(coarse < 1e-2 && (3.0..5.0).contains(&(coarse / fine)), "energy error {coarse:e} then {fine:e}");
    let attractor =
        ForceKind::PointAttractor(PointAttractor { center: Vec3::ZERO, strength: 1.0, softening: 0.0, radius: 0.0 });
    let mut orbit = one_particle(
        vec![attractor],
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, 0.8, 0.0),
        2.0,
        Integrator::VelocityVerlet,
    );
    let (l0, e0) = (orbit.diagnostics().angular_momentum, orbit.diagnostics().total());
    for _ in 0..5000 {
        orbit.step().unwrap();
    }
    let now = orbit.diagnostics();
    assert!((now.angular_momentum - l0).length() < 1e-4 * l0.length(), "{l0} → {}", now.angular_momentum);
    assert!((now.total() - e0).abs() < 1e-4 * e0.abs(), "{e0} → {}", now.total());
}
