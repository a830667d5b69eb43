//! n-body gravitation (issue 5): a two-body Kepler orbit with velocity Verlet, Barnes–Hut against
//! direct summation, and the f32 vector kernel against the f64 reference.

use glam::DVec3;
use motes::ParticleSystem;
use motes_interact::barnes_hut::Octree;
use motes_interact::gravity::{Bodies32, Rsqrt, accelerations_f32, accelerations_f32_with, accelerations_f64};
use motes_interact::in_system::PairInteraction;
use motes_interact::lattice::plummer;
use motes_interact::scientific::Bodies;
use motes_interact::{PairForce, PairKind};

/// Two bodies of mass ½ (G = 1, so μ = 1) on an orbit with a = 1, e = 0.5, starting at apoapsis,
/// in a double-precision system under velocity Verlet.
fn kepler(steps_per_orbit: f64) -> ParticleSystem {
    let (a, e) = (1.0f64, 0.5f64);
    let r = a * (1.0 + e);
    let v = ((1.0 - e) / (a * (1.0 + e))).sqrt();
    let pos = vec![DVec3::new(-0.5 * r, 0.0, 0.0), DVec3::new(0.5 * r, 0.0, 0.0)];
    let vel = vec![DVec3::new(0.0, -0.5 * v, 0.0), DVec3::new(0.0, 0.5 * v, 0.0)];
    let mut bodies = Bodies::new(pos, vel);
    bodies.mass = vec![0.5, 0.5];
    let mut sys = bodies.into_system(std::f64::consts::TAU / steps_per_orbit);
    let g = PairForce::new(PairKind::Gravity { g: 1.0, softening: 0.0 });
    sys.interactions.push(Box::new(PairInteraction::new(g, 0.0)));
    sys
}

/// Kepler's third law: T = 2π√(a³/μ) = 2π. Measured between successive periapsis passages (the
/// radial velocity changing sign, interpolated); the energy error stays bounded over 1000 orbits
/// (its last-100-orbit maximum no larger than 1.1× its first-100 maximum: no secular drift), and
/// its amplitude (over ten orbits at 10⁴ and 2·10⁴ steps per orbit) falls about 4× when Δt is
/// halved. Run in release (1.03·10⁷ steps).
#[test]
#[cfg_attr(debug_assertions, ignore = "10⁷ steps: run with --release")]
fn issue_5_kepler_orbit_period_and_bounded_energy_error() {
    let mut sys = kepler(1e4);
    let dt = sys.settings.dt;
    // The energy from the state (the pair law's potential at the state the step's last force
    // pass was at: no second pass).
    let energy = |s: &mut ParticleSystem| s.diagnostics().total();
    let e0 = energy(&mut sys);
    let radial = |s: &ParticleSystem| {
        let p = s.particles();
        let ((x0, v0, _), (x1, v1, _)) = (p.state64(0), p.state64(1));
        (x1 - x0).dot(v1 - v0)
    };
    let mut last = radial(&sys);
    let mut passages = Vec::new();
    let (mut first100, mut last100) = (0.0f64, 0.0f64);
    for step in 1..=10_000_000u64 {
        sys.step().unwrap();
        let now = radial(&sys);
        if last < 0.0 && now >= 0.0 {
            // Linear interpolation of the zero crossing within the step.
            passages.push((step as f64 - now / (now - last)) * dt);
        }
        last = now;
        // The energy every tenth step (the diagnostics sum in f64 over the system).
        if step % 10 == 0 {
            let err = (energy(&mut sys) - e0).abs() / e0.abs();
            if step <= 1_000_000 {
                first100 = first100.max(err);
            }
            if step > 9_000_000 {
                last100 = last100.max(err);
            }
        }
    }
    let periods: Vec<f64> = passages.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(periods.len() >= 998, "{} orbits", periods.len());
    let mean = periods.iter().sum::<f64>() / periods.len() as f64;
    let rel = (mean - std::f64::consts::TAU).abs() / std::f64::consts::TAU;
    assert!(rel < 1e-4, "period {mean}, Kepler 2π: relative error {rel:e}");
    assert!(last100 <= 1.1 * first100, "energy error grew: {first100:e} → {last100:e}");
    assert!(first100 < 1e-5, "energy error {first100:e}");
    // Halving Δt: the amplitude over ten orbits falls about 4× (second order).
    let amplitude = |steps: f64| {
        let mut sys = kepler(steps);
        let e0 = energy(&mut sys);
        let mut worst = 0.0f64;
        for _ in 0..(10.0 * steps) as usize {
            sys.step().unwrap();
            worst = worst.max((energy(&mut sys) - e0).abs());
        }
        worst
    };
    let ratio = amplitude(1e4) / amplitude(2e4);
    assert!((3.5..4.5).contains(&ratio), "amplitude ratio {ratio} when Δt halves");
}

/// Velocity Verlet on `pos`, `vel` with accelerations from `acc`, 1000 steps of `dt`; the
/// relative change of the total momentum (boosted so that it is not near zero).
fn momentum_drift(mut acc: impl FnMut(&[DVec3], &[f64], &mut [DVec3]), n: usize, seed: u64) -> f64 {
    let (mut pos, mass) = plummer(n, seed);
    let mut rng = motes::rng::Stream::new(seed, 2);
    let mut vel: Vec<DVec3> = (0..n)
        .map(|_| {
            DVec3::new(rng.signed() as f64, rng.signed() as f64, rng.signed() as f64) * 0.3 + DVec3::new(0.5, -0.2, 0.1)
        })
        .collect();
    let momentum = |vel: &[DVec3]| vel.iter().zip(&mass).map(|(v, m)| *v * *m).sum::<DVec3>();
    let p0 = momentum(&vel);
    let dt = 1e-3;
    let mut a = vec![DVec3::ZERO; n];
    acc(&pos, &mass, &mut a);
    let mut worst = 0.0f64;
    for _ in 0..1000 {
        for i in 0..n {
            vel[i] += 0.5 * dt * a[i];
            pos[i] += dt * vel[i];
        }
        acc(&pos, &mass, &mut a);
        for i in 0..n {
            vel[i] += 0.5 * dt * a[i];
        }
        worst = worst.max(a.iter().map(|a| a.length()).fold(0.0, f64::max));
    }
    assert!(worst > 0.1, "the bodies pulled on each other");
    (momentum(&vel) - p0).length() / p0.length()
}

/// The direct-summation kernels conserve total momentum to 1e-6 (relative) over 1000 steps, as
/// every pairwise law: the f64 reference exactly but for rounding (5e-16 here), the f32 vector
/// kernel to its rounding (each body's sum rounds on its own, so a pair's forces cancel to
/// f32's 6e-8 of each; 4e-9 here). Barnes–Hut is no pairwise law (a body feels a cell's centre
/// of mass, the cell's bodies feel the body one by one): its forces cancel only to the tree's
/// error and their residue partly averages out (7e-8 here), bounded at 1e-5.
#[test]
fn issue_5_gravity_kernels_conserve_momentum() {
    let f64_drift = momentum_drift(|pos, mass, acc| accelerations_f64(pos, mass, 1.0, 0.01, acc), 300, 5);
    let f32_drift = momentum_drift(
        |pos, mass, acc| {
            let b = Bodies32::from_f64(pos, mass);
            let n = pos.len();
            let (mut ax, mut ay, mut az) = (vec![0f32; n], vec![0f32; n], vec![0f32; n]);
            accelerations_f32(&b, 1.0, 0.01, &mut ax, &mut ay, &mut az);
            for i in 0..n {
                acc[i] = DVec3::new(ax[i] as f64, ay[i] as f64, az[i] as f64);
            }
        },
        300,
        5,
    );
    let tree_drift = momentum_drift(
        |pos, mass, acc| {
            let mut tree = Octree::default();
            tree.build(pos, mass);
            tree.accelerations(1.0, 0.5, 0.01, acc);
        },
        300,
        5,
    );
    println!("momentum drift over 1000 steps: f64 {f64_drift:.1e}, f32 {f32_drift:.1e}, Barnes–Hut {tree_drift:.1e}");
    assert!(f64_drift < 1e-6, "f64 direct: {f64_drift:e}");
    assert!(f32_drift < 1e-6, "f32 direct: {f32_drift:e}");
    assert!(tree_drift < 1e-5, "Barnes–Hut: {tree_drift:e}");
}

/// No bodies (an effects scene before its first birth): nothing to do, no panic.
#[test]
fn issue_5_barnes_hut_with_no_bodies() {
    let mut tree = Octree::default();
    tree.build(&[], &[]);
    let mut acc: Vec<DVec3> = Vec::new();
    tree.accelerations(1.0, 0.5, 1e-3, &mut acc);
    assert!(acc.is_empty());
}

/// Barnes–Hut at θ = 0.5 against direct summation: median relative force error below 1 %,
/// maximum below 5 %, and the median falls as θ falls.
#[test]
fn issue_5_barnes_hut_matches_direct_summation() {
    let (pos, mass) = plummer(4000, 7);
    let eps = 1e-3;
    let mut direct = vec![DVec3::ZERO; pos.len()];
    accelerations_f64(&pos, &mass, 1.0, eps, &mut direct);
    let mut tree = Octree::default();
    tree.build(&pos, &mass);
    let mut medians = Vec::new();
    for theta in [0.8, 0.5, 0.3] {
        let mut bh = vec![DVec3::ZERO; pos.len()];
        tree.accelerations(1.0, theta, eps, &mut bh);
        let mut errs: Vec<f64> = bh.iter().zip(&direct).map(|(a, b)| (*a - *b).length() / b.length()).collect();
        errs.sort_by(f64::total_cmp);
        let (median, max) = (errs[errs.len() / 2], errs[errs.len() - 1]);
        println!("θ = {theta}: median relative force error {median:.2e}, max {max:.2e}");
        if theta == 0.5 {
            assert!(median < 0.01 && max < 0.05, "θ = 0.5: median {median:e}, max {max:e}");
        }
        medians.push(median);
    }
    assert!(medians[0] > medians[1] && medians[1] > medians[2], "error falls with θ: {medians:?}");
}

/// The tree's potential energy against the direct sum: within 0.1 % at θ = 0.5 (the sum of
/// many errors of both signs) and closer as θ falls; exact when every cell is opened.
#[test]
fn issue_5_barnes_hut_potential_matches_direct_summation() {
    let (pos, mass) = plummer(3000, 9);
    let eps = 1e-2;
    let exact = motes_interact::gravity::potential_energy_f64(&pos, &mass, 2.0, eps);
    let mut tree = Octree::default();
    tree.build(&pos, &mass);
    let errs: Vec<f64> =
        [0.8, 0.5, 0.3, 0.0].iter().map(|&theta| ((tree.potential(2.0, theta, eps) - exact) / exact).abs()).collect();
    println!("potential: direct {exact:.6}, relative errors at θ = 0.8, 0.5, 0.3, 0: {errs:?}");
    assert!(exact < 0.0);
    assert!(errs[1] < 1e-3, "θ = 0.5: {:e}", errs[1]);
    assert!(errs[0] > errs[2], "error falls with θ: {errs:?}");
    assert!(errs[3] < 1e-12, "θ = 0 opens every cell: {:e}", errs[3]);
}

/// The f32 kernel (AVX2 + FMA where present) agrees with the f64 reference: to 1e-4 refined,
/// to 3e-3 with the bare 12-bit reciprocal square root (and not better than 1e-5 there, so the
/// fast path really is the estimate on machines that have it).
#[test]
fn issue_5_f32_direct_kernel_matches_f64() {
    let (pos, mass) = plummer(1000, 3);
    let mut reference = vec![DVec3::ZERO; pos.len()];
    accelerations_f64(&pos, &mass, 1.0, 0.01, &mut reference);
    let b = Bodies32::from_f64(&pos, &mass);
    let n = pos.len();
    let (mut ax, mut ay, mut az) = (vec![0f32; n], vec![0f32; n], vec![0f32; n]);
    accelerations_f32(&b, 1.0, 0.01, &mut ax, &mut ay, &mut az);
    for i in 0..n {
        let a = DVec3::new(ax[i] as f64, ay[i] as f64, az[i] as f64);
        let err = (a - reference[i]).length() / reference[i].length();
        assert!(err < 1e-4, "body {i}: relative error {err:e}");
    }
    accelerations_f32_with(&b, 1.0, 0.01, Rsqrt::Estimate, &mut ax, &mut ay, &mut az);
    let mut worst = 0.0f64;
    for i in 0..n {
        let a = DVec3::new(ax[i] as f64, ay[i] as f64, az[i] as f64);
        let err = (a - reference[i]).length() / reference[i].length();
        assert!(err < 3e-3, "body {i}: relative error {err:e} with the estimate");
        worst = worst.max(err);
    }
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        assert!(worst > 1e-5, "the estimate path gave {worst:e}: is it refined after all?");
    }
}

/// Barnes–Hut's exact accuracy (issue 13): the f64 sums remove the fast kernel's error floor,
/// so the force error falls with θ far below it, and θ = 0 is the direct sum to rounding.
#[test]
fn issue_13_exact_barnes_hut_has_no_error_floor_and_reaches_the_direct_sum() {
    use motes_interact::barnes_hut::Accuracy;
    let (pos, mass) = plummer(2000, 11);
    let eps = 1e-3;
    let mut direct = vec![DVec3::ZERO; pos.len()];
    accelerations_f64(&pos, &mass, 1.0, eps, &mut direct);
    let mut tree = Octree::default();
    tree.build(&pos, &mass);
    let median = |theta: f64, accuracy: Accuracy| {
        let mut bh = vec![DVec3::ZERO; pos.len()];
        tree.accelerations_with(1.0, theta, eps, accuracy, &mut bh);
        let mut errs: Vec<f64> = bh.iter().zip(&direct).map(|(a, b)| (*a - *b).length() / b.length()).collect();
        errs.sort_by(f64::total_cmp);
        (errs[errs.len() / 2], errs[errs.len() - 1])
    };
    let mut last = f64::INFINITY;
    for theta in [0.5, 0.25, 0.1] {
        let (fast, _) = median(theta, Accuracy::Fast);
        let (exact, _) = median(theta, Accuracy::Exact);
        println!("θ = {theta}: median relative force error fast {fast:.2e}, exact {exact:.2e}");
        assert!(exact < last, "the exact error falls with θ");
        last = exact;
    }
    let (fast_floor, _) = median(0.05, Accuracy::Fast);
    println!("θ = 0.05: fast {fast_floor:.2e} (its floor)");
    assert!(
        last < 0.1 * fast_floor,
        "at θ = 0.1 the exact sums ({last:e}) are far below the fast floor ({fast_floor:e})"
    );
    let (zero, zero_max) = median(0.0, Accuracy::Exact);
    println!("θ = 0, exact: median {zero:.2e}, max {zero_max:.2e}");
    assert!(zero_max < 1e-12, "θ = 0 is the direct sum to rounding: {zero_max:e}");
}
