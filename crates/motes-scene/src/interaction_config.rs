//! `[[interaction]]` tables: forces between particles (pairwise laws, Barnes–Hut gravity,
//! spring networks) as `motes_interact` interactions; disks and spring networks also create
//! their particles.

use crate::checker::{Checker, span_of};
use crate::spec::{InteractionSpec, LawSpec, SpreadSpec, SpringsSpec, TreeGravitySpec};
use glam::{DVec3, Vec3, Vec4};
use motes::particles::NewParticle;
use motes::{Interaction, ParticleSystem};
use motes_interact::in_system::{PairInteraction, SpringInteraction, TreeGravity};
use motes_interact::pair::{PairForce, PairKind};
use motes_interact::springs::{Air, SpringNet};
use toml::Spanned;

/// Tag of the particles of group `group` (a galaxy's disk; 0 for the others) that interaction
/// `k` creates: clear of emitters' and fires' tags, so that each group can be told apart.
pub(crate) fn tag(k: usize, group: usize) -> u32 {
    (u32::MAX / 2).wrapping_add((k as u32).wrapping_mul(4096)).wrapping_add(group.min(4095) as u32)
}

/// What each tag of the scene's particles means, for the exports' tag tables: the emitters by
/// name, the fires, the interactions' particle groups, and the initial state's particles.
pub(crate) fn tag_names(spec: &crate::spec::SceneSpec, sys: &ParticleSystem) -> Vec<(u32, String)> {
    let mut out: Vec<(u32, String)> = sys
        .emitters
        .iter()
        .enumerate()
        .map(|(k, e)| (k as u32, if e.name.is_empty() { format!("emitter {}", k + 1) } else { e.name.clone() }))
        .collect();
    out.extend((0..sys.fires.len()).map(|j| (motes::FireSource::tag(j), format!("fire {}", j + 1))));
    for (k, i) in spec.interactions.iter().enumerate() {
        let i = i.get_ref();
        let n = k + 1;
        if let Some(p) = &i.pair
            && p.fcc.is_some()
        {
            out.push((tag(k, 0), format!("interaction {n}: fcc lattice")));
        }
        if let Some(g) = &i.tree_gravity {
            for d in 0..g.disks.len() {
                out.push((tag(k, d), format!("interaction {n}: disk {}", d + 1)));
            }
        }
        if let Some(s) = &i.springs {
            let what = if s.rope.is_some() {
                "rope"
            } else if s.cloth.is_some() {
                "cloth"
            } else if s.mesh.is_some() {
                "mesh"
            } else {
                "lattice"
            };
            out.push((tag(k, 0), format!("interaction {n}: {what}")));
        }
        if i.parabolas.is_some() {
            out.push((tag(k, 0), format!("interaction {n}: closed-form fountain")));
        }
        if let Some(v) = &i.venation {
            let what = if v.crown.is_some() { "tree" } else { "leaf" };
            out.push((tag(k, 0), format!("interaction {n}: {what} walkers")));
        }
    }
    if spec.initial.is_some() {
        out.push((motes::particles::NO_EMITTER, "initial state".into()));
    }
    out
}

/// Adds the interaction a table describes (and its particles) to `sys`.
pub(crate) fn interaction(
    spec: &Spanned<InteractionSpec>,
    k: usize,
    sys: &mut ParticleSystem,
    looks: &mut crate::venation_config::Looks,
    ck: &mut Checker,
) {
    let at = span_of(spec);
    let s = spec.get_ref();
    let count = s.pair.is_some() as usize
        + s.tree_gravity.is_some() as usize
        + s.springs.is_some() as usize
        + s.boids.is_some() as usize
        + s.spread.is_some() as usize
        + s.parabolas.is_some() as usize
        + s.venation.is_some() as usize;
    if count != 1 {
        ck.error(
            if count == 0 { "an [[interaction]] table needs one interaction" } else { "an [[interaction]] table holds one interaction; this one holds several" },
            at,
            Some("the interactions are pair = { law = { inverse_square = { k, softening } }, cutoff }, tree_gravity = { g, theta, softening, disks }, springs = { rope | cloth | lattice, stiffness, mass }, boids = { radius, separation, alignment, cohesion }, spread = { sphere | mesh, radius | points, strength }, parabolas = { origin, drops, speed, spread_deg }, venation = { stem, walkers, outline | crown }"),
        );
        return;
    }
    let boxed: Box<dyn Interaction> = if let Some(p) = &s.pair {
        let law_ok = match p.law {
            LawSpec::InverseSquare { k, softening }
            | LawSpec::Coulomb { k, softening }
            | LawSpec::Gravity { g: k, softening } => {
                in_range(ck, k, (f64::NEG_INFINITY, f64::INFINITY), false, "the law's strength", at.clone())
                    & in_range(ck, softening.unwrap_or(0.0), (0.0, f64::INFINITY), false, "the softening", at.clone())
            }
            LawSpec::LennardJones { epsilon, sigma, .. } => {
                in_range(ck, epsilon, (0.0, f64::INFINITY), true, "epsilon", at.clone())
                    & in_range(ck, sigma, (0.0, f64::INFINITY), true, "sigma", at.clone())
            }
            LawSpec::Mie { epsilon, sigma, c, m, n } => {
                in_range(ck, epsilon, (0.0, f64::INFINITY), true, "epsilon", at.clone())
                    & in_range(ck, sigma, (0.0, f64::INFINITY), true, "sigma", at.clone())
                    & in_range(ck, c, (f64::NEG_INFINITY, f64::INFINITY), false, "c", at.clone())
                    & in_range(ck, m, (1.0, f64::INFINITY), true, "the exponent m", at.clone())
                    & in_range(ck, n, (1.0, f64::INFINITY), true, "the exponent n", at.clone())
            }
        };
        if !law_ok {
            return;
        }
        let kind = match p.law {
            LawSpec::InverseSquare { k, softening } => {
                PairKind::InverseSquare { k, softening: softening.unwrap_or(0.0) }
            }
            LawSpec::Coulomb { k, softening } => PairKind::Coulomb { k_e: k, softening: softening.unwrap_or(0.0) },
            LawSpec::Gravity { g, softening } => PairKind::Gravity { g, softening: softening.unwrap_or(0.0) },
            LawSpec::LennardJones { epsilon, sigma, .. } => PairKind::LennardJones { epsilon, sigma },
            LawSpec::Mie { epsilon, sigma, c, m, n } => PairKind::Mie { epsilon, sigma, c, m, n },
        };
        let shift = matches!(p.law, LawSpec::LennardJones { shift: Some(true), .. });
        let cutoff = p.cutoff.as_ref().map_or(f64::INFINITY, |c| positive(ck, c, "the cutoff"));
        let skin = p.skin.as_ref().map_or(0.1 * cutoff.min(10.0), |c| positive(ck, c, "the skin"));
        if !cutoff.is_finite() && sys.settings.capacity > 20_000 {
            ck.warn(
                "a pairwise law without a cutoff sums over all pairs: O(n²) per step",
                at.clone(),
                "give `cutoff` in metres, or use tree_gravity for gravitation",
            );
        }
        let mut pair = PairInteraction::new(PairForce { kind, cutoff, shift }, skin);
        pair.reorder = p.reorder.unwrap_or(true);
        pair.scope = crate::convert::scope_of(sys, &p.emitters, ck);
        if let Some(n) = &p.rebuild_every {
            if *n.get_ref() == 0 {
                ck.error(
                    "rebuild_every must be at least 1 (steps between rebuilds of the neighbour list)",
                    span_of(n),
                    None,
                );
            } else if !cutoff.is_finite() {
                ck.warn(
                    "rebuild_every does nothing without a cutoff (there is no neighbour list)",
                    span_of(n),
                    "give the law a cutoff, or remove the key",
                );
            } else {
                pair.set_rebuild_every(Some(*n.get_ref()));
            }
        }
        match (&p.law, &p.charges) {
            (LawSpec::Coulomb { .. }, Some(charges)) => {
                pair.charges = vec![0.0; sys.emitters.len()];
                for (name, &q) in charges.get_ref() {
                    let here = Some(charges.span());
                    match sys.emitters.iter().position(|e| &e.name == name) {
                        Some(i) if q.is_finite() => pair.charges[i] = q,
                        Some(_) => ck.error(format!("the charge of `{name}` must be a finite number"), here, None),
                        None => {
                            let names = sys.emitters.iter().map(|e| e.name.as_str()).filter(|n| !n.is_empty());
                            let hint = match crate::diagnostic::did_you_mean(name, names.clone()) {
                                Some(m) => format!("did you mean `{m}`? charges are given by emitter name"),
                                None => format!(
                                    "charges are given by emitter name; the named emitters are {}",
                                    names.collect::<Vec<_>>().join(", ")
                                ),
                            };
                            ck.error(format!("no emitter is named `{name}`"), here, Some(&hint));
                        }
                    }
                }
            }
            (LawSpec::Coulomb { .. }, None) => ck.warn(
                "Coulomb's law with no charges does nothing",
                at.clone(),
                "give charges = { EMITTER = coulombs, ... } by emitter name",
            ),
            (_, Some(charges)) => ck.error(
                "charges only matter to the coulomb law",
                Some(charges.span()),
                Some("use law = { coulomb = { k, softening } }, or remove charges"),
            ),
            (_, None) => {}
        }
        if let Some(l) = &p.periodic {
            pair.domain = motes_interact::Domain::periodic_cube(positive(ck, l, "the periodic box side"));
        }
        if let Some(f) = &p.fcc {
            let ok = in_range(ck, f.cells as f64, (1.0, 64.0), false, "fcc cells", at.clone())
                && in_range(ck, f.density, (0.0, 1e6), true, "the fcc density", at.clone())
                && in_range(ck, f.temperature, (0.0, f64::INFINITY), false, "the fcc temperature", at.clone())
                && fits(ck, sys, 4 * u64::from(f.cells).pow(3), "the fcc crystal", at.clone());
            if !ok {
                return;
            }
            let (pos, side) = motes_interact::lattice::fcc(f.cells.max(1) as usize, f.density);
            let vel = motes_interact::lattice::maxwell_boltzmann(pos.len(), f.temperature, f.seed.unwrap_or(87287));
            let color = f.color.as_ref().map_or(Vec4::ONE, |c| ck.color(c.get_ref(), span_of(c)));
            for (x, v) in pos.iter().zip(&vel) {
                let atom = NewParticle {
                    lifetime: f32::INFINITY,
                    color,
                    size: f.size.unwrap_or(0.5),
                    tag: tag(k, 0),
                    ..Default::default()
                };
                // The lattice and its velocities are f64: an f64 system keeps them exactly.
                let added = sys.particles_mut().push_f64(atom, *x, *v, 1.0, None);
                if added.is_none() {
                    ck.error(
                        "the lattice does not fit the system's capacity",
                        at.clone(),
                        Some("raise [simulation] capacity"),
                    );
                    break;
                }
            }
            pair.domain = motes_interact::Domain::periodic_cube(side);
        }
        if pair.domain.periodic && cutoff.is_finite() && 2.0 * (cutoff + skin) > pair.domain.size().x {
            ck.error(
                "the periodic box is smaller than twice the cutoff plus skin: the minimum image would miss pairs",
                at.clone(),
                Some("make the box larger or the cutoff smaller"),
            );
        }
        Box::new(pair)
    } else if let Some(g) = &s.tree_gravity {
        Box::new(tree_gravity(g, k, sys, ck))
    } else if let Some(b) = &s.boids {
        let radius = positive(ck, &b.radius, "the boids' radius");
        let separation = positive(ck, &b.separation, "the boids' separation");
        if separation > radius {
            ck.error(
                "the separation must not be above the radius the birds see",
                span_of(&b.separation),
                Some("a bird can only keep away from neighbours it sees"),
            );
        }
        let weight = |w: &Option<Spanned<f64>>, default: f64, what: &str, ck: &mut Checker| {
            w.as_ref().map_or(default, |w| {
                let v = *w.get_ref();
                in_range(ck, v, (0.0, f64::INFINITY), false, what, span_of(w));
                if v.is_finite() { v.max(0.0) } else { default }
            })
        };
        let mut boids = motes_interact::in_system::Boids::new(
            radius,
            separation,
            weight(&b.separation_weight, 10.0, "the separation weight", ck),
            weight(&b.alignment, 1.0, "the alignment", ck),
            weight(&b.cohesion, 0.5, "the cohesion", ck),
        );
        boids.scope = crate::convert::scope_of(sys, &b.emitters, ck);
        Box::new(boids)
    } else if let Some(v) = &s.venation {
        match crate::venation_config::venation(v, k, sys, looks, ck) {
            Some(i) => Box::new(i),
            None => return,
        }
    } else if let Some(pb) = &s.parabolas {
        match parabolas(pb, k, sys, ck) {
            Some(i) => Box::new(i),
            None => return,
        }
    } else if let Some(sp) = &s.spread {
        match spread(sp, at.clone(), sys, ck) {
            Some(i) => Box::new(i),
            None => return,
        }
    } else {
        let Some(springs) = &s.springs else { return };
        match spring_network(springs, k, sys, ck) {
            Some(i) => Box::new(i),
            None => return,
        }
    };
    sys.interactions.push(boxed);
}

/// `v` when finite and in [lo, hi] (lo excluded when `open_lo`); an error at `at` otherwise.
/// True if every component of `v` is finite; an error naming `what` otherwise.
fn finite3(ck: &mut Checker, v: [f32; 3], what: &str, at: Option<std::ops::Range<usize>>) -> bool {
    let ok = v.iter().all(|c| c.is_finite());
    if !ok {
        ck.error(
            format!("{what} must have finite components, found {v:?}"),
            at,
            Some("give metres (or m/s), e.g. [0, 1, 0]"),
        );
    }
    ok
}

fn in_range(
    ck: &mut Checker,
    v: f64,
    (lo, hi): (f64, f64),
    open_lo: bool,
    what: &str,
    at: Option<std::ops::Range<usize>>,
) -> bool {
    let ok = v.is_finite() && (if open_lo { v > lo } else { v >= lo }) && v <= hi;
    if !ok {
        let low = if open_lo { format!("greater than {lo}") } else { format!("at least {lo}") };
        let high = if hi.is_finite() { format!(" and at most {hi}") } else { String::new() };
        ck.error(format!("{what} must be a finite number {low}{high}, found {v}"), at, None);
    }
    ok
}

/// Whether `count` more particles fit the system; an error at `at` if not.
pub(crate) fn fits(
    ck: &mut Checker,
    sys: &ParticleSystem,
    count: u64,
    what: &str,
    at: Option<std::ops::Range<usize>>,
) -> bool {
    let room = sys.settings.capacity.saturating_sub(sys.particles().len()) as u64;
    if count > room {
        ck.error(
            format!("{what} makes {count} particles, but the system has room for {room}"),
            at,
            Some("raise [simulation] capacity, or make it smaller"),
        );
        return false;
    }
    true
}

fn positive(ck: &mut Checker, v: &Spanned<f64>, what: &str) -> f64 {
    let x = *v.get_ref();
    if !(x.is_finite() && x > 0.0) {
        ck.error(format!("{what} must be a positive number of metres, found {x}"), span_of(v), None);
        return 1.0;
    }
    x
}

fn tree_gravity(g: &TreeGravitySpec, k: usize, sys: &mut ParticleSystem, ck: &mut Checker) -> TreeGravity {
    let theta = g.theta.as_ref().map_or(0.5, |t| {
        let v = *t.get_ref();
        if !(0.0..2.0).contains(&v) {
            ck.error(
                format!("the opening angle θ must be in [0, 2), found {v}"),
                span_of(t),
                Some("0.5 is the usual choice; 0 opens every cell (the direct sum)"),
            );
        }
        v
    });
    let big_g = g.g.unwrap_or(1.0);
    in_range(ck, big_g, (0.0, f64::INFINITY), false, "G", None);
    in_range(ck, g.softening.unwrap_or(0.01), (0.0, f64::INFINITY), false, "the softening", None);
    let big_g = if big_g.is_finite() { big_g.max(0.0) } else { 1.0 };
    for (dk, d) in g.disks.iter().enumerate() {
        let spec = d.get_ref();
        let radius = *spec.radius.get_ref();
        let mass = *spec.mass.get_ref();
        if !(radius.is_finite() && radius > 0.0 && mass.is_finite() && mass > 0.0) {
            ck.error("a disk needs a positive radius and mass", span_of(d), None);
            continue;
        }
        let central_ok = in_range(
            ck,
            spec.central_mass.unwrap_or(mass) as f64,
            (0.0, f64::INFINITY),
            false,
            "the central mass",
            span_of(d),
        );
        let bodies_ok = in_range(ck, spec.bodies as f64, (1.0, f64::INFINITY), false, "a disk's bodies", span_of(d))
            && fits(ck, sys, u64::from(spec.bodies) + 1, "the disk", span_of(d));
        if !(central_ok && bodies_ok) {
            continue;
        }
        let finite = finite3(ck, spec.center, "the disk's centre", span_of(d))
            & spec.velocity.is_none_or(|v| finite3(ck, v, "the disk's velocity", span_of(d)))
            & spec.normal.is_none_or(|n| finite3(ck, n, "the disk's normal", span_of(d)));
        if !finite {
            continue;
        }
        let centre = Vec3::from(spec.center);
        let drift = spec.velocity.map_or(Vec3::ZERO, Vec3::from);
        let normal = spec.normal.map_or(Vec3::Y, Vec3::from).normalize_or(Vec3::Y);
        let (u, w) = normal.any_orthonormal_pair();
        let central = spec.central_mass.unwrap_or(mass);
        let color = spec.color.as_ref().map_or(Vec4::ONE, |c| ck.color(c.get_ref(), span_of(c)));
        let size = spec.size.unwrap_or(0.02);
        let mut rng = motes::rng::Stream::new(spec.seed.unwrap_or(1), 0xd15c + k as u64);
        let add = |sys: &mut ParticleSystem, x: Vec3, v: Vec3, m: f32| {
            // Room was checked above.
            let _ = sys.add_particle(NewParticle {
                position: x,
                velocity: v,
                mass: m,
                lifetime: f32::INFINITY,
                color,
                size,
                tag: tag(k, dk),
                ..Default::default()
            });
        };
        add(sys, centre, drift, central);
        let n = spec.bodies.max(1);
        let m = mass / n as f32;
        for _ in 0..n {
            // Uniform in area; circular speed from the mass inside r (central + disk share).
            let r = radius * rng.unit().sqrt().max(0.05);
            let a = std::f32::consts::TAU * rng.unit();
            let radial = u * a.cos() + w * a.sin();
            let inside = central + mass * (r / radius).powi(2);
            let speed = (big_g as f32 * inside / r).sqrt();
            add(sys, centre + radial * r, drift + normal.cross(radial) * speed, m);
        }
    }
    if let Some(o) = &g.orbits {
        orbits(o, k, big_g, sys, ck);
    }
    let mut tree = TreeGravity::new(big_g, theta, g.softening.unwrap_or(0.01));
    tree.accuracy = match g.accuracy.as_ref().map(|a| (a, a.get_ref().as_str())) {
        None | Some((_, "fast")) => motes_interact::barnes_hut::Accuracy::Fast,
        Some((_, "exact")) => motes_interact::barnes_hut::Accuracy::Exact,
        Some((a, other)) => {
            ck.error(
                format!("unknown accuracy \"{other}\""),
                span_of(a),
                Some("accuracy is \"fast\" (f32 sums, force error ~1e-4 at any θ; the default) or \"exact\" (f64 sums: the opening angle's error alone)"),
            );
            motes_interact::barnes_hut::Accuracy::Fast
        }
    };
    tree
}

/// A central body and bodies on Keplerian orbits about it or about earlier bodies, each state
/// relative to its parent's with μ = G·(M_parent + m), in f64 (kept exactly by an f64 system).
fn orbits(o: &Spanned<crate::spec::OrbitsSpec>, k: usize, big_g: f64, sys: &mut ParticleSystem, ck: &mut Checker) {
    use motes_interact::orbits::{Elements, state};
    let spec = o.get_ref();
    let central = *spec.central_mass.get_ref();
    // The store keeps an f32 copy of every mass: beyond f32 it would be infinite.
    if !(central.is_finite() && central > 0.0 && central <= f64::from(f32::MAX)) {
        ck.error(format!("the central mass must be positive, found {central}"), span_of(&spec.central_mass), None);
        return;
    }
    if !finite3(ck, spec.center, "the orbits' centre", span_of(o))
        || !fits(ck, sys, spec.bodies.len() as u64 + 1, "the orbits' bodies", span_of(o))
    {
        return;
    }
    let color = spec.color.as_ref().map_or(Vec4::ONE, |c| ck.color(c.get_ref(), span_of(c)));
    let size = spec.size.unwrap_or(0.05);
    let mut states: Vec<(DVec3, DVec3, f64)> = vec![(Vec3::from(spec.center).as_dvec3(), DVec3::ZERO, central)];
    // Each body's parent (0 the central body); the central body is its own.
    let mut parents: Vec<usize> = vec![0];
    let mut bodies = vec![(
        NewParticle { color, size: size * 2.0, lifetime: f32::INFINITY, tag: tag(k, 4095), ..Default::default() },
        states[0],
    )];
    for (n, b) in spec.bodies.iter().enumerate() {
        let (at, s) = (span_of(b), b.get_ref());
        let angles = [s.i_deg, s.node_deg, s.peri_deg, s.anomaly_deg];
        let ok = s.mass.is_finite()
            && s.mass > 0.0
            && s.mass <= f64::from(f32::MAX)
            && s.a.is_finite()
            && s.a > 0.0
            && angles.iter().all(|x| x.is_finite());
        if !ok {
            ck.error("a body needs a positive mass (below 3.4e38) and semi-major axis a, and finite angles", at, None);
            return;
        }
        if !(0.0..1.0).contains(&s.e) {
            ck.error(
                format!("the eccentricity must be in [0, 1), found {}", s.e),
                at,
                Some("0 is a circle; bound orbits have e below 1"),
            );
            return;
        }
        if s.around > n {
            ck.error(
                format!("body {} orbits body {}, which is not before it", n + 1, s.around),
                at,
                Some("around = 0 is the central body, around = k the k-th body listed before this one"),
            );
            return;
        }
        let (px, pv, pm) = states[s.around];
        let el = Elements {
            a: s.a,
            e: s.e,
            i: s.i_deg.to_radians(),
            node: s.node_deg.to_radians(),
            peri: s.peri_deg.to_radians(),
            mean_anomaly: s.anomaly_deg.to_radians(),
        };
        let (x, v) = state(big_g * (pm + s.mass), &el);
        let fits32 = |w: DVec3| w.is_finite() && w.abs().max_element() <= f64::from(f32::MAX);
        if !fits32(px + x) || !fits32(pv + v) {
            ck.error(
                format!("body {}'s orbit gives a position or velocity beyond single precision", n + 1),
                at,
                Some("check its semi-major axis and the masses and G: the units must keep numbers finite"),
            );
            return;
        }
        states.push((px + x, pv + v, s.mass));
        parents.push(s.around);
        let c = s.color.as_ref().map_or(color, |c| ck.color(c.get_ref(), span_of(c)));
        let p = NewParticle {
            color: c,
            size: s.size.unwrap_or(size),
            lifetime: f32::INFINITY,
            tag: tag(k, 4095),
            ..Default::default()
        };
        bodies.push((p, states[n + 1]));
    }
    // A body's elements are those of the barycentre of it and its moons: each subsystem, the
    // deepest first, is shifted so that its centre of mass has the state the elements gave.
    for j in (1..states.len()).rev() {
        let members = subtree(&parents, j);
        let mass: f64 = members.iter().map(|&c| states[c].2).sum();
        let (cx, cv) = members.iter().fold((DVec3::ZERO, DVec3::ZERO), |(x, v), &c| {
            (x + (states[c].0 - states[j].0) * states[c].2, v + (states[c].1 - states[j].1) * states[c].2)
        });
        let (dx, dv) = (cx / mass, cv / mass);
        for &c in &members {
            states[c].0 -= dx;
            states[c].1 -= dv;
        }
    }
    // Every body's velocity less the centre of mass's, so that the system does not drift (the
    // relative motions, which the elements give, are kept).
    let (momentum, total) = states.iter().fold((DVec3::ZERO, 0.0), |(p, m), s| (p + s.1 * s.2, m + s.2));
    let drift = momentum / total;
    for s in &mut states {
        s.1 -= drift;
    }
    for (body, (p, _)) in bodies.into_iter().enumerate() {
        let (x, v, m) = states[body];
        let _ = sys.particles_mut().push_f64(p, x, v, m, None);
    }
}

/// Body `j` and every body that orbits it, directly or through others.
fn subtree(parents: &[usize], j: usize) -> Vec<usize> {
    let mut out = vec![j];
    for (c, parent) in parents.iter().enumerate().skip(j + 1) {
        if out.contains(parent) {
            out.push(c);
        }
    }
    out
}

/// Points held on a sphere or a mesh, spread evenly by repulsion (Turk).
fn spread(
    s: &SpreadSpec,
    at: Option<std::ops::Range<usize>>,
    sys: &ParticleSystem,
    ck: &mut Checker,
) -> Option<motes_interact::in_system::Spread> {
    use motes_interact::in_system::{Spread, Surface};
    let surface = match (&s.sphere, &s.mesh) {
        (Some(sp), None) => {
            let r = *sp.radius.get_ref();
            if !(r.is_finite() && r > 0.0) {
                ck.error(
                    format!("the sphere's radius must be a positive number of metres, found {r}"),
                    span_of(&sp.radius),
                    None,
                );
                return None;
            }
            if !finite3(ck, sp.center, "the sphere's centre", at.clone()) {
                return None;
            }
            Surface::Sphere { center: Vec3::from(sp.center), radius: r }
        }
        (None, Some(m)) => Surface::Mesh(crate::collider_config::mesh_file(m, false, ck)?),
        _ => {
            ck.error(
                "spread needs one surface: sphere = { center, radius } or mesh = \"FILE\"",
                at,
                Some("the points are held on it as they repel each other"),
            );
            return None;
        }
    };
    let radius = match (&s.radius, &s.points) {
        (Some(r), None) => positive(ck, r, "the spread's radius"),
        (None, Some(n)) if *n.get_ref() > 0 => Spread::turk_radius(&surface, *n.get_ref() as usize),
        (None, Some(n)) => {
            ck.error("points must be at least 1", span_of(n), None);
            return None;
        }
        _ => {
            ck.error(
                "spread needs its radius, or the number of points for Turk's radius 2·√(area / points)",
                at,
                Some("give radius = 0.1 (metres) or points = 500"),
            );
            return None;
        }
    };
    let strength = s.strength.as_ref().map_or(10.0, |k| {
        let v = *k.get_ref();
        in_range(ck, v, (0.0, f64::INFINITY), false, "the spread's strength", span_of(k));
        if v.is_finite() { v.max(0.0) } else { 10.0 }
    });
    let mut out = Spread::new(surface, radius, strength);
    out.scope = crate::convert::scope_of(sys, &s.emitters, ck);
    Some(out)
}

/// Lecture 001's fountain.cpp: drops on closed-form parabolas, made here as particles.
fn parabolas(
    s: &crate::spec::ParabolasSpec,
    k: usize,
    sys: &mut ParticleSystem,
    ck: &mut Checker,
) -> Option<motes_interact::in_system::Parabolas> {
    let drops = *s.drops.get_ref();
    let speed = *s.speed.get_ref();
    let range = s.speed_range.as_ref().map_or(0.0, |r| *r.get_ref());
    let spread = s.spread_deg.as_ref().map_or(10.0, |d| *d.get_ref());
    let g = s.gravity.as_ref().map_or(9.81, |g| *g.get_ref());
    let ok = finite3(ck, s.origin, "the fountain's origin", span_of(&s.drops))
        & in_range(ck, f64::from(drops), (1.0, 1e7), false, "the number of drops", span_of(&s.drops))
        & in_range(ck, f64::from(speed), (0.0, 1e4), true, "the launch speed (m/s)", span_of(&s.speed))
        & in_range(ck, f64::from(range), (0.0, f64::from(speed)), false, "the speed range (m/s)", span_of(&s.speed))
        & in_range(ck, f64::from(spread), (0.0, 90.0), false, "spread_deg", span_of(&s.drops))
        & in_range(ck, f64::from(g), (0.0, 1e4), true, "the gravity (m/s²)", span_of(&s.drops))
        & in_range(
            ck,
            f64::from(s.basin.unwrap_or(0.0)),
            (-1e6, f64::from(s.origin[1])),
            false,
            "the basin's height (at most the nozzle's)",
            span_of(&s.drops),
        );
    if !ok || !fits(ck, sys, u64::from(drops), "the fountain's drops", span_of(&s.drops)) {
        return None;
    }
    let mut p = motes_interact::in_system::Parabolas::new(
        Vec3::from_array(s.origin),
        u64::from(drops),
        (speed, range),
        spread.to_radians(),
        Vec3::new(0.0, -g, 0.0),
        s.basin.unwrap_or(0.0),
        s.seed.unwrap_or(sys.settings.seed),
    );
    let color = s.color.as_ref().map_or(Vec4::ONE, |c| ck.color(c.get_ref(), span_of(c)));
    let particle = NewParticle { color, size: s.size.unwrap_or(0.03), tag: tag(k, 0), ..Default::default() };
    if p.add_to(sys, particle).is_none() {
        ck.error(
            "the fountain's drops do not fit the system's capacity",
            span_of(&s.drops),
            Some("raise [simulation] capacity"),
        );
        return None;
    }
    Some(p)
}

/// Every triangle split into n² by an even grid of barycentric points (shared edges' points
/// coincide, and the network welds them).
fn subdivided(pos: &[DVec3], tris: &[[u32; 3]], n: u32) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    if n <= 1 {
        return (pos.to_vec(), tris.to_vec());
    }
    let (mut p, mut t) = (Vec::new(), Vec::new());
    for tri in tris {
        let [a, b, c] = tri.map(|i| pos[i as usize]);
        // Row i has n − i + 1 points: (i, j) at a + (b − a)·j/n + (c − a)·i/n.
        let mut index = vec![vec![0u32; (n + 1) as usize]; (n + 1) as usize];
        for i in 0..=n {
            for j in 0..=(n - i) {
                index[i as usize][j as usize] = p.len() as u32;
                p.push(a + (b - a) * (f64::from(j) / f64::from(n)) + (c - a) * (f64::from(i) / f64::from(n)));
            }
        }
        for i in 0..n {
            for j in 0..(n - i) {
                let (i, j) = (i as usize, j as usize);
                t.push([index[i][j], index[i][j + 1], index[i + 1][j]]);
                if j + 1 < (n as usize - i) {
                    t.push([index[i][j + 1], index[i + 1][j + 1], index[i + 1][j]]);
                }
            }
        }
    }
    (p, t)
}

fn spring_network(s: &SpringsSpec, k: usize, sys: &mut ParticleSystem, ck: &mut Checker) -> Option<SpringInteraction> {
    let ks = *s.stiffness.get_ref();
    let mass = *s.mass.get_ref();
    let at = span_of(&s.stiffness);
    let ok = in_range(ck, ks, (0.0, f64::INFINITY), true, "the stiffness (N/m)", at.clone())
        // The store's masses are f32: a total beyond it would be infinite per particle.
        & in_range(ck, mass, (0.0, f64::from(f32::MAX)), true, "the mass (kg)", span_of(&s.mass))
        & in_range(ck, s.damping.unwrap_or(0.0), (0.0, f64::INFINITY), false, "the damping (N·s/m)", at.clone())
        & in_range(ck, s.tear_strain.unwrap_or(1.0), (0.0, f64::INFINITY), true, "the tear strain", at.clone())
        & in_range(ck, s.air_density.unwrap_or(0.0), (0.0, f64::INFINITY), false, "the air density", at.clone())
        & in_range(
            ck,
            s.drag_coefficient.unwrap_or(1.0),
            (0.0, f64::INFINITY),
            false,
            "the drag coefficient",
            at.clone(),
        );
    // Every point and velocity of the network: finite, or an error (not a silent NaN cloth).
    let points: Vec<(&str, Option<[f32; 3]>)> = vec![
        ("the rope's start", s.rope.as_ref().map(|r| r.start)),
        ("the rope's end", s.rope.as_ref().map(|r| r.end)),
        ("the cloth's origin", s.cloth.as_ref().map(|c| c.origin)),
        ("the lattice's origin", s.lattice.as_ref().map(|l| l.origin)),
        ("the wind", s.wind),
    ];
    let ok = points
        .into_iter()
        .filter_map(|(what, p)| p.map(|p| (what, p)))
        .fold(ok, |ok, (what, p)| finite3(ck, p, what, at.clone()) & ok);
    // A mesh's network, built first: its particle count is its welded vertices'.
    let mesh_net = match (&s.mesh, &s.rope, &s.cloth, &s.lattice) {
        (Some(m), None, None, None) => {
            let mesh = crate::collider_config::mesh_file(&m.file, false, ck)?;
            let scale = m.scale.unwrap_or(1.0);
            if !(scale.is_finite() && scale > 0.0) {
                ck.error(format!("the mesh's scale must be positive, found {scale}"), span_of(&m.file), None);
                return None;
            }
            let origin = DVec3::from_array(m.position.map(f64::from));
            let pos: Vec<DVec3> = mesh.vertices().iter().map(|v| origin + v.as_dvec3() * f64::from(scale)).collect();
            if !origin.is_finite() || pos.iter().any(|p| !p.is_finite()) {
                ck.error("the mesh's placement is not finite", span_of(&m.file), None);
                return None;
            }
            let n = m.subdivide.as_ref().map_or(1, |d| *d.get_ref());
            if !(1..=32).contains(&n) || mesh.triangles().len() as u64 * u64::from(n * n) > 2_000_000 {
                let at = m.subdivide.as_ref().and_then(span_of);
                ck.error(format!("subdivide must be from 1 to 32 (at most 2 million triangles), found {n}"), at, None);
                return None;
            }
            let (pos, tris) = subdivided(&pos, mesh.triangles(), n);
            Some(SpringNet::mesh(&pos, &tris, mass, ks, s.damping.unwrap_or(0.0)))
        }
        (Some(m), ..) => {
            ck.error("springs need exactly one of rope, cloth, lattice, mesh", span_of(&m.file), None);
            return None;
        }
        _ => None,
    };
    let (count, spacing) = match (&s.rope, &s.cloth, &s.lattice, &mesh_net) {
        (_, _, _, Some(n)) => (n.pos.len() as u64, 1.0),
        (Some(r), None, None, _) => (u64::from(r.points), 1.0),
        (None, Some(c), None, _) => (u64::from(c.width) * u64::from(c.height), c.spacing),
        (None, None, Some(l), _) => (u64::from(l.n).pow(3), l.spacing),
        _ => (2, 1.0),
    };
    let sizes_ok = match (&s.rope, &s.cloth, &s.lattice) {
        (Some(r), None, None) => {
            in_range(ck, r.points as f64, (2.0, f64::INFINITY), false, "a rope's points", at.clone())
        }
        (None, Some(c), None) => in_range(
            ck,
            c.width.min(c.height) as f64,
            (2.0, f64::INFINITY),
            false,
            "a cloth's width and height",
            at.clone(),
        ),
        (None, None, Some(l)) => in_range(ck, l.n as f64, (2.0, f64::INFINITY), false, "a lattice's n", at.clone()),
        _ => true,
    };
    let spacing_ok = in_range(ck, spacing, (0.0, f64::INFINITY), true, "the spacing (m)", at.clone());
    let valid = ok && sizes_ok && spacing_ok;
    if !valid || !fits(ck, sys, count, "the spring network", at.clone()) {
        return None;
    }
    let kd = s.damping.unwrap_or(0.0);
    let v = |a: [f32; 3]| DVec3::new(a[0] as f64, a[1] as f64, a[2] as f64);
    let (net, width) = match (&s.rope, &s.cloth, &s.lattice) {
        _ if mesh_net.is_some() => (mesh_net.expect("a mesh network"), 0),
        (Some(r), None, None) => (SpringNet::rope(v(r.start), v(r.end), r.points as usize, mass, ks, kd), 0),
        (None, Some(c), None) => (
            SpringNet::cloth(v(c.origin), c.width as usize, c.height as usize, c.spacing, mass, ks, kd),
            c.width as usize,
        ),
        (None, None, Some(l)) => (SpringNet::lattice(v(l.origin), l.n as usize, l.spacing, mass, ks, kd), 0),
        _ => {
            ck.error(
                "springs need exactly one of rope, cloth, lattice, mesh",
                span_of(&s.stiffness),
                Some("rope = { start, end, points }, cloth = { origin, width, height, spacing }, lattice = { origin, n, spacing } or mesh = { file, position, scale }"),
            );
            return None;
        }
    };
    // Explicit stepping of springs is stable while h·ω < 2; ω ≤ √(Σk/m) at the stiffest particle
    // is the estimate (Gershgorin's, without its factor 2, which is rarely reached).
    let mut stiffness = vec![0.0f64; net.pos.len()];
    for sp in &net.springs {
        stiffness[sp.a as usize] += sp.ks;
        stiffness[sp.b as usize] += sp.ks;
    }
    let omega = stiffness.iter().zip(&net.mass).map(|(k, m)| (k / m).sqrt()).fold(0.0, f64::max);
    let h = f64::from(sys.substep_dt());
    let implicit = s.implicit.unwrap_or(false);
    if implicit && sys.settings.integrator == motes::Integrator::Euler {
        ck.warn(
            "implicit springs under explicit Euler: it moves the particles with the velocity from before the solve, so the network rings and does not settle",
            at.clone(),
            "leave [simulation] integrator at symplectic-euler (the default), with which implicit springs take the backward-Euler step",
        );
    }
    if h * omega > 2.0 && !implicit {
        ck.warn(
            format!(
                "these springs are too stiff for the time step: h·ω = {:.1} (ω ≈ {omega:.0} rad/s, h = {h} s) and explicit stepping is stable only below 2",
                h * omega
            ),
            at.clone(),
            &format!("set implicit = true (backward Euler, stable at any stiffness), or lower the stiffness, add mass, or set [simulation] dt (or substeps) so that the step is below {:.2e} s", 2.0 / omega),
        );
    }
    let mut pinned = net.pinned.clone();
    if let Some(p) = &s.pin {
        match p.get_ref().as_str() {
            "none" => pinned.iter_mut().for_each(|x| *x = false),
            "first" => {
                pinned.iter_mut().for_each(|x| *x = false);
                pinned[0] = true;
            }
            "top-corners" => {}
            "left-edge" if width > 0 => pinned.iter_mut().enumerate().for_each(|(i, x)| *x = i % width == 0),
            "top-edge" if width > 0 => {
                let top = pinned.len() - width;
                pinned.iter_mut().enumerate().for_each(|(i, x)| *x = i >= top);
            }
            "bottom" if s.mesh.is_some() => {
                // The lowest vertices (within 2 % of the height): a mesh bolted to the ground.
                let (lo, hi) =
                    net.pos.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.y), b.max(p.y)));
                let cut = lo + 0.02 * (hi - lo);
                pinned = net.pos.iter().map(|p| p.y <= cut).collect();
            }
            other => ck.error(
                format!("unknown pin \"{other}\""),
                span_of(p),
                Some("pins are first, top-corners, left-edge or top-edge (cloth), bottom (mesh), none"),
            ),
        }
    }
    let color = s.color.as_ref().map_or(Vec4::ONE, |c| ck.color(c.get_ref(), span_of(c)));
    let particle = NewParticle { color, size: s.size.unwrap_or(0.03), tag: tag(k, 0), ..Default::default() };
    let mut net = net;
    net.pinned = pinned;
    net.air = Air {
        wind: s.wind.map_or(DVec3::ZERO, v),
        density: s.air_density.unwrap_or(if s.wind.is_some() { 1.2 } else { 0.0 }),
        drag_coefficient: s.drag_coefficient.unwrap_or(1.0),
    };
    net.tear_strain = s.tear_strain;
    let Some((mut network, _)) = SpringInteraction::join(sys, &net, particle) else {
        ck.error(
            "the spring network does not fit the system's capacity",
            span_of(&s.mass),
            Some("raise [simulation] capacity"),
        );
        return None;
    };
    network.implicit = implicit;
    Some(network)
}
