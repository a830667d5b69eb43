//! Attribute formulas and formula forces (issue 18): the same bits as the built-in modifiers
//! they can replace, the same bits at any thread count, spawn values that the birth events
//! report, and a formula velocity field that moves particles as the built-in one does.

use motes::prelude::*;
use motes::{Attribute, ExprForce, Formula, Meaning};
use std::hash::Hasher;

fn hash(sys: &ParticleSystem) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    sys.particles().hash_bits(&mut h);
    h.finish()
}

/// A spray with random sizes, colours and lifetimes, `n` particles a second.
fn spray(n: f32, parallel: bool) -> ParticleSystem {
    let mut sys =
        ParticleSystem::new(Settings { dt: 1.0 / 60.0, seed: 11, capacity: 200_000, parallel, ..Default::default() });
    sys.emitters.push(Emitter {
        shape: Shape::Sphere { radius: 1.0, surface: false },
        rate: n.into(),
        speed: Distribution::uniform(2.0, 1.0),
        lifetime: Distribution::uniform(1.5, 1.0),
        size: Distribution::uniform(0.1, 0.05),
        color: ColorDistribution { mean: Vec4::new(0.6, 0.5, 0.6, 0.75).into(), range: Vec4::new(0.4, 0.0, 0.4, 0.15) },
        ..Default::default()
    });
    sys
}

fn formula(attribute: Attribute, text: &str) -> Formula {
    Formula::new(attribute, text, &[]).unwrap_or_else(|e| panic!("{text}: {e}"))
}

/// Runs `a` and `b` side by side and asserts the same bits in every column after every step.
fn same_bits(mut a: ParticleSystem, mut b: ParticleSystem, steps: usize) {
    for s in 0..steps {
        a.step().unwrap();
        b.step().unwrap();
        assert_eq!(hash(&a), hash(&b), "columns differ after step {s}");
    }
    assert!(a.particles().len() > 100, "a test of {} particles proves little", a.particles().len());
}

#[test]
fn issue_18_a_size_formula_gives_the_bits_of_the_size_ramp() {
    let mut ramp = spray(3000.0, false);
    ramp.emitters[0].over_life.size = Some(Curve::keys([(0.0, 1.0), (1.0, 0.0)]));
    let mut formula_sys = spray(3000.0, false);
    formula_sys.emitters[0].formulas.update.push(formula(Attribute::Size, "base_size * (1 - life)"));
    same_bits(ramp, formula_sys, 90);
}

#[test]
fn issue_18_an_alpha_formula_gives_the_bits_of_the_alpha_ramp() {
    let mut ramp = spray(3000.0, false);
    ramp.emitters[0].over_life.alpha = Some(Curve::keys([(0.0, 1.0), (1.0, 0.0)]));
    let mut formula_sys = spray(3000.0, false);
    formula_sys.emitters[0].formulas.update.push(formula(Attribute::Alpha, "base_color.a * (1 - life)"));
    same_bits(ramp, formula_sys, 90);
}

#[test]
fn issue_18_a_formula_force_gives_the_bits_of_linear_drag() {
    let mut drag = spray(3000.0, false);
    drag.forces.push(ForceKind::LinearDrag(LinearDrag { b: 0.5 }).into());
    drag.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
    let mut formula_sys = spray(3000.0, false);
    let f = ExprForce::new("-0.5 * vel", Meaning::Force, &[]).unwrap();
    formula_sys.forces.push(ForceKind::Formula(f).into());
    formula_sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
    same_bits(drag, formula_sys, 90);
}

#[test]
fn formulas_give_the_same_bits_on_one_thread_and_many() {
    let build = |parallel| {
        let mut sys = spray(60_000.0, parallel);
        let e = &mut sys.emitters[0];
        e.formulas.spawn.push(formula(Attribute::Size, "size * (1 + rand(3))"));
        e.formulas.spawn.push(formula(Attribute::Velocity, "vel + vec3(0, 2 * rand(4), 0)"));
        e.formulas.update.push(formula(Attribute::Color, "vec4(color.rgb * (1 - 0.5 * life), sin(age * 6.28) ^ 2)"));
        e.formulas.update.push(formula(Attribute::Velocity, "vel * 0.995 + vec3(-pos.z, 0, pos.x) * dt"));
        let f = ExprForce::new("vec3(0, -9.81, 0) - vel * speed * 0.05", Meaning::Acceleration, &[]).unwrap();
        sys.forces.push(ForceKind::Formula(f).into());
        sys
    };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
    let (mut one, mut many) = (build(false), build(true));
    for _ in 0..40 {
        one.step().unwrap();
        pool.install(|| many.step().unwrap());
    }
    assert!(one.particles().len() > 20 * motes::expr::LANES, "{} particles: too few blocks", one.particles().len());
    assert_eq!(hash(&one), hash(&many));
}

#[test]
fn spawn_formulas_set_birth_values_and_the_birth_events_report_them() {
    let mut sys = spray(2000.0, false);
    let e = &mut sys.emitters[0];
    e.formulas.spawn.push(formula(Attribute::Size, "0.1 + 0.05 * rand"));
    e.formulas.spawn.push(formula(Attribute::Velocity, "vec3(0, 3, 0) + pos"));
    e.formulas.spawn.push(formula(Attribute::Color, "vec3(t, age, 1)"));
    e.formulas.spawn.push(formula(Attribute::Lifetime, "2 + x"));
    sys.over_life.alpha = Some(Curve::keys([(0.0, 1.0), (1.0, 0.5)]));
    sys.step().unwrap();
    sys.step().unwrap();
    let p = sys.particles();
    let births = &sys.events().births;
    assert!(!births.is_empty());
    let mut sizes = Vec::new();
    for b in births {
        let i = p.index_of(b.id).unwrap();
        let (born, x) = (p.births()[i], b.position);
        // The step's newborns: the velocity was set at birth, then the step integrated it.
        assert_eq!(b.velocity, Vec3::new(0.0, 3.0, 0.0) + x);
        assert_eq!(b.color.truncate(), Vec3::new(born, 0.0, 1.0), "t is the birth time, age 0");
        assert_eq!(p.lifetimes()[i], (2.0 + x.x).max(0.0));
        assert_eq!(p.base_colors().unwrap()[i].truncate(), Vec3::new(born, 0.0, 1.0));
        sizes.push(p.base_sizes().unwrap()[i]);
    }
    assert!(sizes.iter().all(|s| (0.1..0.15).contains(s)));
    let mean = sizes.iter().sum::<f32>() / sizes.len() as f32;
    let sd = 0.05 / 12f32.sqrt() / (sizes.len() as f32).sqrt();
    assert!((mean - 0.125).abs() < 4.0 * sd, "the mean of 0.1 + 0.05·rand is {mean}");
}

#[test]
fn a_formula_velocity_field_moves_particles_as_the_built_in_rotation_does() {
    let run = |kind: ForceKind| {
        let mut sys = spray(3000.0, false);
        sys.forces.push(kind.into());
        for _ in 0..60 {
            sys.step().unwrap();
        }
        sys
    };
    let built_in = run(ForceKind::Flow(FlowField {
        field: Field::Rotation { center: Vec3::ZERO, axis: Vec3::Z, angular_speed: 2.0 },
        strength: 1.0,
    }));
    let f = ExprForce::new("vec3(-y, x, 0) * 2", Meaning::Velocity, &[]).unwrap();
    let by_formula = run(ForceKind::Formula(f));
    let (a, b) = (built_in.particles(), by_formula.particles());
    assert_eq!(a.ids(), b.ids());
    for (p, q) in a.positions().iter().zip(b.positions()) {
        assert!((*p - *q).length() < 1e-5 * (1.0 + p.length()), "{p} against {q}");
    }
    // And a velocity field may read only the position and time.
    let e = ExprForce::new("vel", Meaning::Velocity, &[]).unwrap_err();
    assert_eq!(e.message, "`vel` is not known here");
}

#[test]
fn update_formulas_act_only_on_their_emitters_particles() {
    let mut sys = spray(2000.0, false);
    let mut other = sys.emitters[0].clone();
    other.name = "other".into();
    sys.emitters.push(other);
    sys.emitters[0].formulas.update.push(formula(Attribute::Size, "0.5"));
    for _ in 0..20 {
        sys.step().unwrap();
    }
    let p = sys.particles();
    let (mut a, mut b) = (0, 0);
    for (tag, size) in p.tags().iter().zip(p.sizes()) {
        if *tag == 0 {
            assert_eq!(*size, 0.5);
            a += 1;
        } else {
            assert!(*size < 0.2);
            b += 1;
        }
    }
    assert!(a > 100 && b > 100);
}

#[test]
fn an_update_formula_may_read_birth_values_with_no_ramp_anywhere() {
    // Regression (review of issue 18): the birth columns were kept only for ramps.
    let mut sys = spray(2000.0, false);
    sys.emitters[0].formulas.update.push(formula(Attribute::Spin, "base_size * 3 + base_color.r"));
    for _ in 0..10 {
        sys.step().unwrap();
    }
    let p = sys.particles();
    let (b, c) = (p.base_sizes().unwrap(), p.base_colors().unwrap());
    for i in 0..p.len() {
        assert_eq!(p.spins()[i], b[i] * 3.0 + c[i].x);
    }
}
