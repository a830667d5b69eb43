use super::*;
use glam::{Vec3, Vec3Swizzles, Vec4};

/// Evaluates `text` (of type `ty`) for one particle with these attributes.
fn eval1(text: &str, ty: Type, pos: Vec3, vel: Vec3) -> Vec<f32> {
    let p = compile(text, Context::Particle, &[("k".into(), 2.5)], ty).unwrap_or_else(|e| panic!("{text}: {e}"));
    let inputs = Inputs {
        time: 3.0,
        dt: 0.01,
        seed: 1,
        pos: &[pos],
        vel: &[vel],
        mass: &[2.0],
        size: &[0.5],
        base_size: &[0.25],
        color: &[Vec4::new(0.1, 0.2, 0.3, 0.4)],
        base_color: &[Vec4::ONE],
        birth: &[1.0],
        lifetime: &[4.0],
        rotation: &[0.0],
        spin: &[1.0],
        id: &[7],
        at_birth: false,
    };
    let mut out = [[0.0; LANES]; 4];
    p.eval_block(&inputs, &mut out);
    (0..ty.width()).map(|c| out[c][0]).collect()
}

fn num(text: &str) -> f32 {
    eval1(text, Type::Scalar, Vec3::new(1.0, 2.0, 3.0), Vec3::new(-1.0, 0.5, 0.0))[0]
}

#[test]
fn arithmetic_follows_the_usual_precedence() {
    assert_eq!(num("1 + 2 * 3"), 7.0);
    assert_eq!(num("(1 + 2) * 3"), 9.0);
    assert_eq!(num("-2 ^ 2"), -4.0);
    assert_eq!(num("2 ^ 3 ^ 2"), 512.0);
    assert_eq!(num("10 - 4 - 3"), 3.0);
    assert_eq!(num("8 / 4 / 2"), 1.0);
    assert_eq!(num("-7 % 3"), 2.0, "% is the floored mod");
    assert_eq!(num("1 < 2 && 3 >= 3"), 1.0);
    assert_eq!(num("1 > 2 || !(1 == 1)"), 0.0);
    assert_eq!(num("0 ? 5 : 1 ? 6 : 7"), 6.0);
    assert_eq!(num(".5e1 + 2E-1"), 5.2);
}

#[test]
fn names_read_the_particle_and_the_parameters() {
    assert_eq!(num("age"), 2.0);
    assert_eq!(num("life"), 0.5);
    assert_eq!(num("y + k"), 4.5);
    assert_eq!(num("mass * size + base_size"), 1.25);
    assert_eq!(num("color.a + base_color.g"), 1.4);
    assert_eq!(num("speed"), (1.25f32).sqrt());
    assert_eq!(num("t - dt"), 2.99);
    let r = num("rand");
    assert!((0.0..1.0).contains(&r));
    assert_eq!(num("rand(0)"), r, "rand is rand(0)");
    assert_ne!(num("rand(1)"), r);
}

#[test]
fn vectors_broadcast_scalars_and_take_components() {
    let v = eval1("vec3(-pos.y, pos.x, 0) * 2", Type::Vec3, Vec3::new(1.0, 2.0, 3.0), Vec3::ZERO);
    assert_eq!(v, vec![-4.0, 2.0, 0.0]);
    let v = eval1("pos.zyx + 1", Type::Vec3, Vec3::new(1.0, 2.0, 3.0), Vec3::ZERO);
    assert_eq!(v, vec![4.0, 3.0, 2.0]);
    let c = eval1("vec4(color.rgb * 2, 1)", Type::Vec4, Vec3::ZERO, Vec3::ZERO);
    assert_eq!(c, vec![0.2, 0.4, 0.6, 1.0]);
    let n = eval1("normalize(pos)", Type::Vec3, Vec3::new(3.0, 0.0, 4.0), Vec3::ZERO);
    assert_eq!(n, Vec3::new(3.0, 0.0, 4.0).normalize().to_array().to_vec());
    let x = eval1("cross(pos, vel)", Type::Vec3, Vec3::new(1.0, 2.0, 3.0), Vec3::new(-1.0, 0.5, 0.0));
    assert_eq!(x, Vec3::new(1.0, 2.0, 3.0).cross(Vec3::new(-1.0, 0.5, 0.0)).to_array().to_vec());
    assert_eq!(num("dot(pos, vec3(1))"), 6.0);
    assert_eq!(num("length(pos - pos)"), 0.0);
    assert_eq!(num("distance(vec3(0), vec3(3, 4, 0))"), 5.0);
    let s = eval1("sin(vec3(0, pi / 2, 0)) * vec3(1, 2, 3)", Type::Vec3, Vec3::ZERO, Vec3::ZERO);
    assert_eq!(s, vec![0.0, 2.0, 0.0]);
    assert_eq!(num("mix(2, 4, 0.25)"), 2.5);
    assert_eq!(num("clamp(5, 0, 1) + smoothstep(0, 1, 0.5) + step(1, 0.5)"), 1.5);
}

#[test]
fn constants_fold_to_no_instructions() {
    let p = compile("sin(pi / 2) * 2 + tau", Context::Particle, &[], Type::Scalar).unwrap();
    assert!(p.is_empty());
    let p = compile("vec3(1, 2, 3) * age", Context::Particle, &[], Type::Vec3).unwrap();
    assert_eq!(p.len(), 4, "one load and three multiplies: {p:?}");
    // A name used twice is loaded once.
    let p = compile("age * age", Context::Particle, &[], Type::Scalar).unwrap();
    assert_eq!(p.len(), 2);
}

#[test]
fn blocks_of_any_length_give_the_same_bits() {
    let n = 1000;
    let pos: Vec<Vec3> = (0..n).map(|i| Vec3::new(i as f32 * 0.37, (i as f32).sin(), -(i as f32) * 0.01)).collect();
    let vel: Vec<Vec3> = pos.iter().map(|p| p.zxy() * 0.5).collect();
    let p =
        compile("normalize(cross(pos, vel) + 1) * sin(x * 3) ^ 2 + vel / (1 + speed)", Context::Force, &[], Type::Vec3)
            .unwrap();
    let run = |block: usize| {
        let inputs = Inputs { time: 0.5, pos: &pos, vel: &vel, ..Default::default() };
        let mut all = Vec::new();
        let mut out = [[0.0; LANES]; 4];
        for s in (0..n).step_by(block) {
            let e = (s + block).min(n);
            p.eval_block(&inputs.block(s, e), &mut out);
            all.extend((0..e - s).map(|j| [out[0][j], out[1][j], out[2][j]].map(f32::to_bits)));
        }
        all
    };
    let whole = run(LANES);
    assert_eq!(run(7), whole);
    assert_eq!(run(1), whole);
    // And the same bits as the formula written in Rust with glam.
    for i in (0..n).step_by(97) {
        let (x, v) = (pos[i], vel[i]);
        let s = (x.x * 3.0).sin();
        let want = (x.cross(v) + 1.0).normalize() * s.powf(2.0) + v / (1.0 + v.length());
        assert_eq!(whole[i], want.to_array().map(f32::to_bits), "particle {i}");
    }
}

/// The message and the text the span covers.
fn error(text: &str, ctx: Context, ty: Type) -> (String, String, Option<String>) {
    let e = compile(text, ctx, &[("wobble".into(), 0.3)], ty).expect_err(text);
    (e.message, text[e.span.clone()].to_string(), e.help)
}

#[test]
fn errors_point_inside_the_formula() {
    let (m, at, help) = error("0.1 + 0.05 * sin(6.28 * agee)", Context::Particle, Type::Scalar);
    assert_eq!((m.as_str(), at.as_str()), ("unknown name `agee`", "agee"));
    assert_eq!(help.as_deref(), Some("did you mean `age`?"));
    let (m, at, _) = error("1 + wobbel", Context::Particle, Type::Scalar);
    assert_eq!((m.as_str(), at.as_str()), ("unknown name `wobbel`", "wobbel"));
    let (m, at, help) = error("sine(age)", Context::Particle, Type::Scalar);
    assert_eq!(
        (m.as_str(), at.as_str(), help.as_deref()),
        ("unknown function `sine`", "sine", Some("did you mean `sin`?"))
    );
    let (m, at, _) = error("pos + color", Context::Particle, Type::Vec3);
    assert_eq!((m.as_str(), at.as_str()), ("cannot add a vec3 and a vec4", "pos + color"));
    let (m, _, _) = error("1 + (2 * 3", Context::Particle, Type::Scalar);
    assert_eq!(m, "expected `)` to close the `(`, but the formula ends");
    let (m, at, _) = error("1 + * 2", Context::Particle, Type::Scalar);
    assert_eq!((m.as_str(), at.as_str()), ("expected a value, found `*`", "*"));
    let (m, at, _) = error("age 2", Context::Particle, Type::Scalar);
    assert_eq!((m.as_str(), at.as_str()), ("expected an operator or the end of the formula, found `2`", "2"));
    let (m, at, help) = error("age = 2", Context::Particle, Type::Scalar);
    assert_eq!((m.as_str(), at.as_str(), help.as_deref()), ("unexpected character `=`", "=", Some("compare with ==")));
    let (m, _, _) = error("age", Context::Particle, Type::Vec3);
    assert_eq!(m, "this formula is a number, but a vec3 is wanted here");
    let (m, at, help) = error("vel * age", Context::Force, Type::Vec3);
    assert_eq!((m.as_str(), at.as_str()), ("`age` is not known here", "age"));
    assert!(help.unwrap().contains("a force sees"));
    let (m, at, _) = error("vec3(1, 2)", Context::Particle, Type::Vec3);
    assert_eq!((m.as_str(), at.as_str()), ("vec3 needs 3 numbers, these make 2", "(1, 2)"));
    let (m, at, _) = error("pos.xy", Context::Particle, Type::Vec3);
    assert_eq!((m.as_str(), at.as_str()), ("`.xy` would make a vector of 2 components", "xy"));
    let (m, at, _) = error("1 < 2 < 3", Context::Particle, Type::Scalar);
    assert_eq!((m.as_str(), at.as_str()), ("comparisons do not chain", "<"));
    let (m, at, _) = error("rand(age)", Context::Particle, Type::Scalar);
    assert_eq!((m.as_str(), at.as_str()), ("rand(k) needs a whole number k written in the formula", "age"));
    let (m, at, _) = error("1 + 1e99", Context::Particle, Type::Scalar);
    assert_eq!((m.as_str(), at.as_str()), ("`1e99` is too large for an f32", "1e99"));
}

#[test]
fn hostile_formulas_give_errors_not_panics() {
    for text in [
        "", "(", ")", "((((", "1..2", "pos.", "pos.q", ".", "1 ?", "1 ? 2", "a(", "sin(", "sin(1,", "vec3(", "é", "1 +",
    ] {
        assert!(compile(text, Context::Particle, &[], Type::Scalar).is_err(), "{text:?}");
    }
    // Deep nesting and long formulas end in a result or an error, never a stack overflow.
    let deep = format!("{}1{}", "(".repeat(30), ")".repeat(30));
    assert!(compile(&deep, Context::Particle, &[], Type::Scalar).is_ok());
    let long = vec!["age"; 10_000].join(" * sin(") + &")".repeat(9_999);
    let _ = compile(&long, Context::Particle, &[], Type::Scalar);
}

#[test]
fn nesting_is_bounded() {
    let deep = format!("{}1{}", "(".repeat(5000), ")".repeat(5000));
    let e = compile(&deep, Context::Particle, &[], Type::Scalar).unwrap_err();
    assert!(e.message.contains("nest more than"), "{}", e.message);
}

#[test]
fn long_chains_of_signs_and_powers_are_bounded() {
    for text in [format!("{}1", "-".repeat(100_000)), vec!["2"; 100_000].join("^"), vec!["!"; 100_000].join("") + "1"] {
        assert!(compile(&text, Context::Particle, &[], Type::Scalar).is_err());
    }
    // A long flat sum is fine: it loops, it does not recurse.
    let sum = vec!["age"; 2000].join(" + ");
    assert!(compile(&sum, Context::Particle, &[], Type::Scalar).is_ok());
}
