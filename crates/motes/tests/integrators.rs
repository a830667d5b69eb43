//! Integrators against closed forms: projectiles, orders of convergence, energy behaviour.

mod common;
use common::{run, single, slope};
use motes::prelude::*;

const G: Vec3 = Vec3::new(0.0, -9.81, 0.0);

/// A projectile under gravity against x(t) = x0 + v0·t + ½·g·t². Schemes of order ≥ 2 (and
/// the lecture's midpoint rule) are exact for constant acceleration up to rounding; the
/// first-order ones are off by exactly ½·|g|·T·Δt.
#[test]
fn projectile_matches_closed_form_for_every_integrator() {
    let (x0, v0) = (Vec3::new(0.0, 1.0, 0.0), Vec3::new(3.0, 12.0, -1.0));
    let dt = 1.0 / 64.0;
    let steps = 128;
    let t = dt * steps as f32;
    let exact = x0 + v0 * t + 0.5 * G * t * t;
    for integ in Integrator::ALL {
        let mut sys = single(x0, v0, 2.0, dt, integ, vec![ForceKind::Gravity(G)]);
        run(&mut sys, steps);
        let err = (sys.particles().positions()[0] - exact).length();
        let first_order_err = 0.5 * G.length() * t * dt;
        match integ {
            Integrator::Euler | Integrator::SymplecticEuler => {
                assert!(
                    (err / first_order_err - 1.0).abs() < 0.01,
                    "{integ:?}: error {err}, expected {first_order_err}"
                );
            }
            _ => assert!(err < 2e-4 * exact.length(), "{integ:?}: error {err} for an exact scheme"),
        }
        let v_err = (sys.particles().velocities()[0] - (v0 + G * t)).length();
        assert!(v_err < 1e-4, "{integ:?}: velocity error {v_err}");
    }
}

/// Error at time T of a unit harmonic oscillator (k = m = 1, x(0) = 1, v(0) = 0).
fn oscillator_error(integ: Integrator, dt: f64, t_end: f64) -> f64 {
    let steps = (t_end / dt).round() as usize;
    let spring = ForceKind::AnchorSpring(AnchorSpring { anchor: Vec3::ZERO, stiffness: 1.0, damping: 0.0 });
    let mut sys = single(Vec3::X, Vec3::ZERO, 1.0, dt as f32, integ, vec![spring]);
    run(&mut sys, steps);
    let t = steps as f64 * dt;
    let x = sys.particles().positions()[0].x as f64;
    let v = sys.particles().velocities()[0].x as f64;
    ((x - t.cos()).powi(2) + (v + t.sin()).powi(2)).sqrt()
}

/// Measured orders of convergence on the oscillator are the orders the integrators declare
/// ([`Integrator::order`]: Euler, symplectic Euler and the lecture's midpoint 1, Heun and
/// velocity Verlet 2, RK4 4; slopes within ±0.2), for every integrator there is.
#[test]
fn orders_of_convergence_on_a_harmonic_oscillator() {
    let steps = |integ: Integrator| -> &'static [f64] {
        match integ.order() {
            1 => &[0.02, 0.01, 0.005, 0.0025],
            2 => &[0.1, 0.05, 0.025, 0.0125],
            _ => &[0.4, 0.2, 0.1],
        }
    };
    for integ in Integrator::ALL {
        let (order, dts) = (f64::from(integ.order()), steps(integ));
        let errs: Vec<f64> = dts.iter().map(|&dt| oscillator_error(integ, dt, 4.0)).collect();
        let p = slope(dts, &errs);
        eprintln!("{integ:?}: measured order {p:.3}");
        assert!((p - order).abs() <= 0.2, "{integ:?}: measured order {p:.3}, expected {order} (errors {errs:?})");
    }
}

/// Energy of an oscillator over 10⁵ steps: bounded for the symplectic schemes, growing
/// without bound for explicit Euler.
#[test]
fn oscillator_energy_over_1e5_steps() {
    let spring = ForceKind::AnchorSpring(AnchorSpring { anchor: Vec3::ZERO, stiffness: 1.0, damping: 0.0 });
    let energy = |s: &ParticleSystem| {
        let (x, v) = (s.particles().positions()[0], s.particles().velocities()[0]);
        0.5 * (x.length_squared() + v.length_squared()) as f64
    };
    let symplectic: Vec<Integrator> = Integrator::ALL.into_iter().filter(|i| i.is_symplectic()).collect();
    assert_eq!(symplectic, [Integrator::SymplecticEuler, Integrator::VelocityVerlet]);
    for (integ, bound) in [(Integrator::SymplecticEuler, 0.01), (Integrator::VelocityVerlet, 1e-3)] {
        let mut sys = single(Vec3::X, Vec3::ZERO, 1.0, 0.01, integ, vec![spring.clone()]);
        let e0 = energy(&sys);
        let mut worst = 0.0f64;
        for _ in 0..100_000 {
            sys.step().unwrap();
            worst = worst.max((energy(&sys) / e0 - 1.0).abs());
        }
        assert!(worst < bound, "{integ:?}: energy drifted by {worst:.2e}");
    }
    let mut sys = single(Vec3::X, Vec3::ZERO, 1.0, 0.01, Integrator::Euler, vec![spring]);
    let e0 = energy(&sys);
    let mut e_mid = 0.0;
    for k in 0..100_000 {
        sys.step().unwrap();
        if k == 50_000 {
            e_mid = energy(&sys);
        }
    }
    // (1 + Δt²)^N: e^5 at the midpoint, e^10 at the end.
    let (r_mid, r_end) = (e_mid / e0, energy(&sys) / e0);
    assert!(r_end > 1e4 && r_end > 100.0 * r_mid, "explicit Euler should gain energy: {r_mid:.3e} then {r_end:.3e}");
    assert!(((r_end).ln() / 10.0 - 1.0).abs() < 0.02, "growth rate e^(NΔt²) expected, got {r_end:.3e}");
}

/// The solver interface is usable on its own: a custom system, integrated by RK4.
#[test]
fn custom_ode_system_through_the_solver_interface() {
    struct Decay {
        x: Vec<Vec3>,
        v: Vec<Vec3>,
    }
    impl OdeSystem for Decay {
        fn len(&self) -> usize {
            self.x.len()
        }
        fn state_mut(&mut self) -> (&mut [Vec3], &mut [Vec3]) {
            (&mut self.x, &mut self.v)
        }
        fn derivative(&mut self, _t: f32, dx: &mut [Vec3], dv: &mut [Vec3]) {
            // x' = -x (first order), v unused.
            for (d, x) in dx.iter_mut().zip(&self.x) {
                *d = -*x;
            }
            dv.fill(Vec3::ZERO);
        }
    }
    let mut sys = Decay { x: vec![Vec3::ONE; 3], v: vec![Vec3::ZERO; 3] };
    let mut scratch = Scratch::default();
    for _ in 0..100 {
        Integrator::Rk4.step(&mut sys, 0.0, 0.01, 0.01f32, &mut scratch);
    }
    assert!((sys.x[0].x as f64 - (-1.0f64).exp()).abs() < 1e-6);
    assert_eq!(sys.dim(), 18);
}
