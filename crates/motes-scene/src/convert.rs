//! From the file's structures to a `motes::ParticleSystem`, checking every value on the way.
//! Problems are collected, not thrown one at a time, so a person sees all of them at once.

use crate::spec::*;
use motes::prelude::*;
use motes::{Burst, ColorDistribution, Key};
use std::ops::Range;
use toml::Spanned;

use crate::checker::{Checker, span_of};
use crate::render_config::{PropConfig, RenderConfig, prop, render_config};

/// The names of the integrators, as scene files spell them.
pub const INTEGRATORS: [&str; 6] = ["euler", "midpoint", "heun", "rk4", "symplectic-euler", "velocity-verlet"];

/// What the scene says beyond the system itself.
pub(crate) struct Run {
    pub steps: u64,
    pub fps: f32,
    pub trail: u32,
    pub render: RenderConfig,
    pub props: Vec<PropConfig>,
    pub networks: Vec<crate::NetworkLook>,
    pub diagnostics: Option<crate::DiagnosticsConfig>,
    pub budget: crate::limits::Budget,
    pub tags: Vec<(u32, String)>,
}

pub(crate) fn build(spec: &SceneSpec, limits: &crate::Limits, ck: &mut Checker) -> (ParticleSystem, Run) {
    let sim = &spec.simulation;
    let defaults = Settings::default();
    let dt = match &sim.dt {
        None => defaults.dt,
        Some(s) if s.get_ref().is_finite() && *s.get_ref() > 0.0 => *s.get_ref(),
        Some(s) => {
            let what = if s.get_ref().is_finite() { "must be positive" } else { "must be a finite number" };
            ck.error(
                format!("the time step dt {what}, found {}", s.get_ref()),
                span_of(s),
                Some("give the time step dt in seconds, greater than 0"),
            );
            defaults.dt
        }
    };
    let precision = match sim.precision.as_ref().map(|s| (s, s.get_ref().as_str())) {
        None | Some((_, "f32")) => Precision::F32,
        Some((_, "f64")) => Precision::F64,
        Some((s, other)) => {
            ck.error(
                format!("unknown precision \"{other}\""),
                span_of(s),
                Some("precision is \"f32\" (effects, the default) or \"f64\" (scientific runs)"),
            );
            Precision::F32
        }
    };
    let substeps = match &sim.substeps {
        Some(s) if *s.get_ref() == 0 => {
            ck.error("substeps must be at least 1", span_of(s), None);
            1
        }
        Some(s) => *s.get_ref(),
        None => 1,
    };
    let duration = sim.duration.as_ref().map_or(10.0, |s| ck.positive(s, "the duration", "seconds"));
    // The step and the clock are f32 in an f32 system: dt must be an ordinary f32, and a step
    // cannot be longer than the whole run.
    if let Some(s) = &sim.dt
        && dt.is_finite()
        && dt > 0.0
    {
        let as_f32 = dt as f32;
        if !(as_f32.is_normal()) {
            ck.error(
                format!("the time step dt = {dt:e} s is outside what an f32 clock can step by (about 1e-38 to 3e38 s)"),
                span_of(s),
                Some("give dt in seconds, for example 0.004"),
            );
        } else if sim.steps.is_none() && dt > duration as f64 {
            ck.error(
                format!(
                    "the time step dt = {dt} s is longer than the run (duration = {duration} s): no whole step fits"
                ),
                span_of(s),
                Some("lower dt, or lengthen the duration"),
            );
        }
    }
    let steps = match (&sim.steps, &sim.duration) {
        (Some(n), Some(_)) => {
            ck.error(
                "give the run's length as duration or as steps, not both",
                span_of(n),
                Some("steps = N runs N steps of dt; duration = T runs the whole steps of dt that fit in T"),
            );
            1
        }
        (Some(n), None) if *n.get_ref() == 0 => {
            ck.error("steps must be at least 1", span_of(n), None);
            1
        }
        (Some(n), None) => *n.get_ref(),
        (None, _) => crate::steps_in(duration as f64, if precision == Precision::F64 { dt } else { dt as f32 as f64 }),
    };
    let fps = sim.fps.as_ref().map_or(30.0, |s| ck.positive(s, "fps", "frames per second"));
    if let Some(s) = &sim.fps
        && fps as f64 > 1.0 / dt * (1.0 + 1e-6)
    {
        ck.error(
            format!(
                "fps = {fps} asks for more frames than there are steps (dt = {dt} s is {:.4} steps per second)",
                1.0 / dt
            ),
            span_of(s),
            Some("a frame shows the state after whole steps: lower fps to at most 1/dt, or lower dt"),
        );
    }
    let integrator = match &sim.integrator {
        None => Integrator::SymplecticEuler,
        Some(s) => match Integrator::ALL.iter().find(|i| i.name() == s.get_ref().as_str()) {
            Some(i) => *i,
            None => {
                let hint = match crate::diagnostic::did_you_mean(s.get_ref(), INTEGRATORS) {
                    Some(m) => format!("did you mean \"{m}\"? The integrators are {}", INTEGRATORS.join(", ")),
                    None => format!("the integrators are {}", INTEGRATORS.join(", ")),
                };
                ck.error(format!("unknown integrator \"{}\"", s.get_ref()), span_of(s), Some(&hint));
                Integrator::SymplecticEuler
            }
        },
    };
    let capacity = match &sim.capacity {
        Some(s) if *s.get_ref() == 0 => {
            ck.error("capacity must be at least 1", span_of(s), None);
            1
        }
        Some(s) => *s.get_ref() as usize,
        None => defaults.capacity,
    };
    let trail = sim.trail.as_ref().map_or(0, |t| *t.get_ref());
    // The budget, before anything is allocated: a scene beyond it loads with a capacity of 1.
    let budget = crate::limits::Budget {
        memory: (capacity as u64)
            .checked_mul(motes::Particles::bytes_per_particle(trail as u64, precision == Precision::F64)),
        substeps: steps.checked_mul(substeps as u64),
        capacity: capacity as u64,
        max_memory: 0,
        max_steps: 0,
    };
    let (max_memory, max_steps) = limits.with_scene(spec.limits.as_ref().map(|l| l.get_ref()));
    let budget = crate::limits::Budget { max_memory, max_steps, ..budget };
    let fits = crate::limits::within_budget(sim, &budget, ck);
    let (capacity, trail) = if fits { (capacity, trail) } else { (1, 0) };
    let contact_speed = sim.contact_speed.as_ref().map_or(0.0, |s| ck.non_negative(s, "contact_speed"));
    let settings = Settings {
        dt,
        substeps,
        integrator,
        seed: sim.seed.unwrap_or(0),
        capacity,
        parallel: true,
        contact_speed,
        precision,
        budget: sim.particle_budget.as_ref().map(|b| {
            if *b.get_ref() == 0 {
                ck.error(
                    "a particle budget of 0 lets nothing be born",
                    span_of(b),
                    Some("give the most particles the scene should hold, or leave it out"),
                );
            }
            usize::try_from(*b.get_ref()).unwrap_or(usize::MAX)
        }),
    };
    let mut sys = ParticleSystem::new(settings);
    if trail > 0 {
        sys.particles_mut().enable_history(trail as usize);
    }

    for (k, e) in spec.emitters.iter().enumerate() {
        let em = emitter(e, k, ck);
        sys.emitters.push(em);
    }
    // Emitters riding on kinematic chains.
    let chains = crate::chain_config::Chains::build(&spec.chains, ck);
    for (k, e) in spec.emitters.iter().enumerate() {
        let Some(link) = chains.link(&e.chain, &e.link, ck) else { continue };
        let at = e.chain.as_ref().and_then(span_of);
        if e.attach.is_some() || e.per_metre.is_some() {
            let key = if e.attach.is_some() { "attach" } else { "per_metre" };
            ck.error(
                format!("an emitter on a chain cannot have `{key}`"),
                at,
                Some("a chain places the emitter itself; per_metre follows position keys in the world"),
            );
            continue;
        }
        // The emitter's transform runs on its own clock, from its start.
        let time_offset = sys.emitters[k].start;
        sys.emitters[k].transform.on = Some(motes::chain::ChainLink { time_offset, ..link });
    }
    // Attached (hierarchical) emitters, by name, now that every emitter is known.
    for (k, e) in spec.emitters.iter().enumerate() {
        let Some(a) = &e.attach else { continue };
        match emitter_named(&sys, a, "parent system", ck) {
            Some(_) if sys.emitters[k].space == motes::Space::Local => ck.error(
                "an attached emitter already lives in its parent's frame; it cannot also be local",
                e.space.as_ref().and_then(span_of),
                Some("drop `space = \"local\"`: attached particles follow their parent"),
            ),
            Some(p) if p != k => sys.emitters[k].attach = Some(p as u32),
            Some(_) => ck.error("an emitter cannot be attached to its own particles", span_of(a), None),
            None => {}
        }
    }
    // A chain of attachments that comes back to where it started has no root to emit from.
    for (k, e) in spec.emitters.iter().enumerate() {
        let (mut at, mut hops) = (sys.emitters[k].attach, 0);
        while let Some(p) = at {
            hops += 1;
            if p as usize == k || hops > sys.emitters.len() {
                break;
            }
            at = sys.emitters[p as usize].attach;
        }
        if at.is_some_and(|p| p as usize == k)
            && hops > 1
            && let Some(a) = &e.attach
        {
            ck.error(
                format!("the attachments of emitter {k} form a cycle ({hops} emitters each attached to the next): none of them can emit"),
                span_of(a),
                Some("one emitter of a hierarchy must stand on its own (no `attach`); the others attach to it or its children"),
            );
            break;
        }
    }
    // What an attached emitter cannot have: it lives in its parent's frame, which has no place
    // or view of its own.
    for (k, e) in spec.emitters.iter().enumerate() {
        if sys.emitters[k].attach.is_none() {
            continue;
        }
        let refuse = |ck: &mut Checker, key: &str, span: Option<Range<usize>>| {
            ck.error(
                format!("an attached emitter cannot have `{key}`"),
                span,
                Some("it runs once per parent particle, in that particle's frame: give the key to the root emitter"),
            )
        };
        if let Some(b) = &e.bounds {
            refuse(ck, "bounds", span_of(b));
        }
        if let Some(s) = &e.simulate {
            refuse(ck, "simulate", span_of(s));
        }
        if let Some(l) = &e.lod {
            refuse(ck, "lod", span_of(l));
        }
    }
    let mut force_names: Vec<(String, usize)> = Vec::new();
    for f in &spec.forces {
        if let Some(n) = &f.get_ref().name {
            if force_names.iter().any(|(m, _)| m == n.get_ref()) {
                ck.error(
                    format!("two forces are named \"{}\"", n.get_ref()),
                    span_of(n),
                    Some("give each force its own name"),
                );
            }
            force_names.push((n.get_ref().clone(), sys.forces.len()));
        }
        if let Some(mut force) = force(f.get_ref(), Some(f.span()), ck) {
            force.scope = scope_of(&sys, &f.get_ref().emitters, ck);
            if let Some(c) = &f.get_ref().carrier {
                match emitter_named(&sys, c, "carrier", ck) {
                    Some(k) if force.kind.can_be_carried() => force.carrier = Some(k as u32),
                    Some(_) => ck.error(
                        "only an attractor or a vortex can be carried by particles",
                        span_of(c),
                        Some("a carried force is centred on each carrying particle"),
                    ),
                    None => {}
                }
            }
            if let Some(f) = &f.get_ref().frame {
                match emitter_named(&sys, f, "frame", ck) {
                    Some(_) if force.carrier.is_some() => {
                        ck.error("a carried force cannot also act in an emitter's frame", span_of(f), Some("keep one of carrier and frame"))
                    }
                    Some(k) if sys.emitters[k].attach.is_some() => ck.error(
                        "a force cannot act in an attached emitter's frame",
                        span_of(f),
                        Some("an attached emitter runs once per parent, each in its own frame: name the root emitter"),
                    ),
                    Some(k) if force.kind.can_be_placed() => force.frame = Some(k as u32),
                    Some(_) => ck.error(
                        format!("a {} cannot act in an emitter's frame", force.kind.name()),
                        span_of(f),
                        Some("gravity, acceleration, attractor, anchor_spring, vortex, radial and lorentz can: their points and directions turn and move with the emitter"),
                    ),
                    None => {}
                }
            }
            sys.forces.push(force);
        }
    }
    for t in &spec.triggers {
        if let Some(trigger) = crate::trigger_config::trigger(t, &sys, &force_names, ck) {
            sys.triggers.push(trigger);
        }
    }
    // Held emitters and forces (started or switched on by a trigger) before anything takes a
    // copy of their clocks.
    sys.hold_triggered();
    for c in &spec.colliders {
        if let Some(mut collider) = crate::collider_config::collider(c.get_ref(), Some(c.span()), ck) {
            collider.scope = scope_of(&sys, &c.get_ref().emitters, ck);
            if let Some(frame) = frame_of(&sys, &c.get_ref().frame, ck) {
                let motion = collider.motion.take().map(|m| (*m).clone()).unwrap_or_default();
                collider.motion = Some(std::sync::Arc::new(motes::Motion { frame: Some(frame), ..motion }));
            }
            sys.colliders.push(collider);
        }
    }
    for k in &spec.kills {
        if let Some(when) = kill(k.get_ref(), Some(k.span()), ck) {
            let scope = scope_of(&sys, &k.get_ref().emitters, ck);
            sys.kill_rules.push(KillRule { when, scope });
        }
    }
    semantic_warnings(spec, &sys, ck);
    let mut render = spec.render.as_ref().map_or_else(RenderConfig::default, |r| render_config(r, ck));
    let layers = spec.layers.iter().map(|l| crate::render_config::layer(l.get_ref(), &sys, &render, ck)).collect();
    render.layers = layers;
    let mut props: Vec<PropConfig> = spec.props.iter().filter_map(|p| prop(p, &mut sys, &chains, ck)).collect();
    // Names find emitters (layers, carriers, parents, sub-emitters): each names one.
    for (k, e) in spec.emitters.iter().enumerate() {
        let Some(n) = &e.name else { continue };
        if let Some(first) =
            spec.emitters[..k].iter().position(|o| o.name.as_ref().is_some_and(|m| m.get_ref() == n.get_ref()))
        {
            ck.error(
                format!("two emitters are named \"{}\" (the first is emitter {first})", n.get_ref()),
                span_of(n),
                Some("names pick emitters for layers, carriers, attach and sub-emitters: give each emitter its own"),
            );
        }
    }
    for s in &spec.sub_emitters {
        if let Some(sub) = sub_emitter(s.get_ref(), &sys, ck) {
            sys.sub_emitters.push(sub);
        }
    }
    sys.fires = spec.fires.iter().map(|f| crate::fire_config::fire(f, ck)).collect();
    let mut looks = crate::venation_config::Looks::default();
    for (k, i) in spec.interactions.iter().enumerate() {
        crate::interaction_config::interaction(i, k, &mut sys, &mut looks, ck);
    }
    props.append(&mut looks.props);
    let networks = looks.networks;
    // An emitter that nothing makes emit (no rate, no bursts, no sub-emitter firing it).
    for (k, e) in spec.emitters.iter().enumerate() {
        if sys.sub_emitters.iter().any(|s| s.child as usize == k)
            || !e.bursts.is_empty()
            || e.attach.is_some() && e.rate.is_some()
        {
            continue;
        }
        let name = &sys.emitters[k].name;
        match &e.rate {
            Some(r) if matches!(r.get_ref(), CurveSpec::Constant(v) if *v == 0.0) => ck.error(
                "rate is zero and there are no bursts: this emitter never emits",
                span_of(r),
                Some("give a rate in particles per second, or bursts, or fire it from a [[sub_emitter]]"),
            ),
            None => ck.warn(
                format!("emitter \"{name}\" has neither a rate nor bursts, so it emits nothing"),
                None,
                "add `rate = 100` (particles per second), `bursts = [{ count = 100 }]`, or fire it from a [[sub_emitter]]",
            ),
            _ => {}
        }
    }
    let diagnostics = spec.diagnostics.as_ref().map(|d| diagnostics(d, ck));
    let tags = crate::interaction_config::tag_names(spec, &sys);
    (sys, Run { steps, fps, trail, render, props, networks, diagnostics, budget, tags })
}

/// `[diagnostics]`: a file name (non-empty) and a sampling interval of at least one step.
fn diagnostics(d: &Spanned<DiagnosticsSpec>, ck: &mut Checker) -> crate::DiagnosticsConfig {
    let spec = d.get_ref();
    let file = spec.file.as_ref().and_then(|f| {
        if f.get_ref().trim().is_empty() {
            ck.error("the diagnostics file name is empty", span_of(f), Some("write e.g. `file = \"energy.csv\"`"));
            None
        } else {
            Some(std::path::PathBuf::from(f.get_ref()))
        }
    });
    let every = match &spec.every {
        Some(e) if *e.get_ref() == 0 => {
            ck.error("`every` must be at least 1 (steps between rows)", span_of(e), None);
            1
        }
        Some(e) => *e.get_ref(),
        None => 1,
    };
    if file.is_none() && spec.file.is_none() {
        ck.warn(
            "[diagnostics] names no file: nothing is logged unless `motes run --diagnostics FILE` is given",
            Some(d.span()),
            "add `file = \"energy.csv\"`",
        );
    }
    let units = match spec.units.as_ref().map(|u| (u, u.get_ref().as_str())) {
        None | Some((_, "si")) => crate::Units::Si,
        Some((_, "reduced")) => crate::Units::Reduced,
        Some((u, other)) => {
            ck.error(
                format!("unknown units \"{other}\""),
                span_of(u),
                Some("units is \"si\" (joules, kelvin; the default) or \"reduced\" (Lennard-Jones units, k_B = 1)"),
            );
            crate::Units::Si
        }
    };
    crate::DiagnosticsConfig { file, every, per_atom: spec.per_atom.unwrap_or(false), units }
}

fn emitter(e: &EmitterSpec, k: usize, ck: &mut Checker) -> Emitter {
    let mut em = Emitter {
        name: e.name.as_ref().map_or_else(|| format!("emitter {k}"), |n| n.get_ref().clone()),
        ..Default::default()
    };
    if let Some(shape) = &e.shape {
        em.shape = match shape {
            ShapeSpec::Point => Shape::Point,
            ShapeSpec::Line { a, b } => {
                Shape::Line { a: ck.vec(*a, "line end a", None), b: ck.vec(*b, "line end b", None) }
            }
            ShapeSpec::Box { half, surface } => {
                let h = ck.vec(*half, "box half extents", None);
                if h.min_element() < 0.0 {
                    ck.error("box half extents must not be negative", None, None);
                }
                Shape::Box { half: h, surface: *surface }
            }
            ShapeSpec::Sphere { radius, surface } => {
                Shape::Sphere { radius: ck.positive(radius, "the sphere radius", "metres"), surface: *surface }
            }
            ShapeSpec::Disk { radius } => Shape::Disk { radius: ck.positive(radius, "the disk radius", "metres") },
            ShapeSpec::Circle { radius } => {
                Shape::Circle { radius: ck.positive(radius, "the circle radius", "metres") }
            }
            ShapeSpec::Cone { angle_deg } => {
                let a = ck.non_negative(angle_deg, "the cone angle");
                if a > 180.0 {
                    ck.error(
                        format!("the cone angle is a half-angle in degrees, at most 180; found {a}"),
                        span_of(angle_deg),
                        None,
                    );
                }
                Shape::Cone { angle: a.min(180.0).to_radians() }
            }
            ShapeSpec::Fountain { steps, rays, step_deg } => {
                if *steps == 0 || *rays == 0 {
                    ck.error("a fountain needs at least one step and one ray", span_of(step_deg), None);
                }
                Shape::Fountain {
                    steps: (*steps).max(1),
                    rays: (*rays).max(1),
                    step_angle: ck.non_negative(step_deg, "step_deg").to_radians(),
                }
            }
            ShapeSpec::GenesisRing { radius, growth } => Shape::GenesisRing {
                radius: ck.positive(radius, "the Genesis sphere radius", "metres"),
                growth: ck.finite(*growth, "growth", None),
            },
            ShapeSpec::Mesh { file, volume, colors } => {
                match crate::collider_config::mesh_file_with_colors(file, *volume, ck) {
                    Some((m, vc)) => {
                        let source =
                            if *volume { motes::MeshSource::volume(m.clone()) } else { motes::MeshSource::surface(&m) };
                        let source = match (colors, vc) {
                            (false, _) => source,
                            (true, Some(vc)) => source.with_vertex_colors(&m, &vc),
                            (true, None) => {
                                ck.error(
                                    format!("the mesh {} has no vertex colours", file.get_ref()),
                                    span_of(file),
                                    Some("give colours per vertex (OBJ `v x y z r g b`, PLY red, green, blue), or drop `colors = true`"),
                                );
                                source
                            }
                        };
                        Shape::Mesh(std::sync::Arc::new(source))
                    }
                    None => Shape::Point,
                }
            }
            ShapeSpec::HeightField(h) => match crate::collider_config::height_field(h, ck) {
                Some(f) => Shape::Mesh(std::sync::Arc::new(motes::MeshSource::height_field(&f))),
                None => Shape::Point,
            },
        };
    }
    em.transform = transform(e, ck);
    if let Some(r) = &e.per_metre {
        em.per_metre = ck.non_negative(r, "per_metre");
        if em.per_metre > 1e6 {
            ck.error(
                format!("per_metre = {} births per metre is beyond any store (at most 1e6)", em.per_metre),
                span_of(r),
                Some("births per metre of the path: a torch's flame takes 20 to 200"),
            );
        }
        if em.per_metre > 0.0 && em.transform.translation.is_constant() {
            ck.warn(
                "per_metre emits along the emitter's keyed path, but its position does not move",
                span_of(r),
                "key its position, [{ t = 0, value = [..] }, { t = 2, value = [..] }], or use rate",
            );
        }
    }
    if let Some(d) = &e.direction {
        em.direction = match d.get_ref() {
            DirectionSpec::Named(s) if s == "normal" => Direction::Normal,
            DirectionSpec::Named(s) => {
                ck.error(
                    format!("unknown direction \"{s}\""),
                    span_of(d),
                    Some("write \"normal\" or an axis such as [0, 1, 0]"),
                );
                Direction::Normal
            }
            DirectionSpec::Axis(a) => Direction::Axis(ck.direction(&Spanned::new(d.span(), *a), "the emission axis")),
        };
    }
    if let Some(s) = &e.spread_deg {
        em.spread = ck.non_negative(s, "spread_deg").min(180.0).to_radians();
    }
    if let Some(s) = &e.speed {
        em.speed = ck.dist(s, "speed", "m/s", None);
    }
    if let Some(s) = &e.lifetime {
        em.lifetime = ck.dist(s, "lifetime", "seconds", Some((0.0, true)));
    }
    if let Some(s) = &e.mass {
        em.mass = ck.dist(s, "mass", "kg", Some((0.0, true)));
    }
    if let Some(s) = &e.size {
        em.size = ck.dist(s, "size", "metres", Some((0.0, false)));
    }
    if let Some(s) = &e.rotation_deg {
        em.rotation = scale_dist(ck.dist(s, "rotation_deg", "degrees", None), 1f32.to_radians());
    }
    if let Some(s) = &e.spin_deg {
        em.spin = scale_dist(ck.dist(s, "spin_deg", "degrees per second", None), 1f32.to_radians());
    }
    if let Some(c) = &e.color {
        let at = span_of(c);
        em.color = match c.get_ref() {
            ColorDistSpec::One(x) => ColorDistribution { mean: ck.color(x, at).into(), range: Vec4::ZERO },
            ColorDistSpec::Table(t) => {
                ColorDistribution { mean: ck.color(&t.mean, at).into(), range: Vec4::from_array(t.range) }
            }
        };
    }
    if let Some(r) = &e.rate {
        em.rate = ck.curve(r.get_ref(), "rate", span_of(r));
        let lowest = match &em.rate {
            Curve::Constant(v) => *v,
            Curve::Keys(k) => k.iter().map(|k| k.value).fold(f32::INFINITY, f32::min),
        };
        if lowest < 0.0 {
            ck.error(
                format!("rate must not be negative, found {lowest}"),
                span_of(r),
                Some("rate is in particles per second"),
            );
        }
    }
    for b in &e.bursts {
        let span = span_of(b);
        let b = b.get_ref();
        let interval = b.interval.as_ref().map_or(1.0, |i| ck.positive(i, "the burst interval", "seconds"));
        if b.count == 0 {
            ck.error("a burst of 0 particles does nothing", span.clone(), Some("give count ≥ 1"));
        }
        em.bursts.push(Burst {
            time: ck.finite(b.time, "burst time", span),
            count: b.count,
            interval,
            cycles: b.cycles.unwrap_or(1),
        });
    }
    em.max_alive = e.max_alive.map(|m| m as usize);
    em.inherit_velocity = e.inherit_velocity.map_or(0.0, |v| ck.finite(v, "inherit_velocity", None));
    em.start = e.start.map_or(0.0, |v| ck.finite(v, "start", None));
    em.duration = e.duration.as_ref().map(|d| ck.positive(d, "the emitter duration", "seconds"));
    if let Some(c) = &e.color_over_life {
        let stops: Vec<(Option<f32>, Vec4)> = c
            .get_ref()
            .iter()
            .map(|x| match x {
                StopSpec::Even(v) => (None, ck.color(v, span_of(c))),
                StopSpec::At(t, v) => (Some(*t), ck.color(v, span_of(c))),
            })
            .collect();
        em.over_life.color = ck.ramp(&stops, "color_over_life", span_of(c));
    }
    let numbers = |s: &[StopSpec<f32>]| -> Vec<(Option<f32>, f32)> {
        s.iter()
            .map(|x| match x {
                StopSpec::Even(v) => (None, *v),
                StopSpec::At(t, v) => (Some(*t), *v),
            })
            .collect()
    };
    if let Some(a) = &e.alpha_over_life {
        em.over_life.alpha = ck.ramp(&numbers(a.get_ref()), "alpha_over_life", span_of(a));
    }
    if let Some(s) = &e.size_over_life {
        em.over_life.size = ck.ramp(&numbers(s.get_ref()), "size_over_life", span_of(s));
    }
    em.formulas = crate::formula_config::formulas(&e.params, &e.spawn, &e.update, ck);
    if let Some(s) = &e.size_speed {
        size_speed(&mut em, s, ck);
    }
    em.priority = e.priority.unwrap_or(0);
    em.simulate = match e.simulate.as_ref().map(|s| (s, s.get_ref().as_str())) {
        None | Some((_, "always")) => motes::Simulate::Always,
        Some((_, "when_visible")) => motes::Simulate::WhenVisible,
        Some((s, other)) => {
            ck.error(
                format!("unknown simulate \"{other}\""),
                span_of(s),
                Some("simulate is \"always\" (the default) or \"when_visible\" (paused while its bounds are out of the camera's view)"),
            );
            motes::Simulate::Always
        }
    };
    if let Some(l) = &e.lod {
        let spec = l.get_ref();
        em.lod = Some(motes::Lod {
            distance: ck.positive(&spec.distance, "the level-of-detail distance", "metres"),
            min_fraction: spec.min_fraction.as_ref().map_or(0.05, |m| {
                let v = *m.get_ref();
                if !(v > 0.0 && v <= 1.0) {
                    ck.error(
                        format!("min_fraction must be in (0, 1], found {v}"),
                        span_of(m),
                        Some("the least share of the rate kept far away, such as 0.05"),
                    );
                }
                v.clamp(1e-6, 1.0)
            }),
        });
    }
    if let Some(b) = &e.bounds {
        let (min, max) =
            (ck.vec(b.get_ref().min, "bounds min", span_of(b)), ck.vec(b.get_ref().max, "bounds max", span_of(b)));
        if !(min.cmple(max).all()) {
            ck.error(
                "the bounds' min must not be above their max",
                span_of(b),
                Some("min is the least corner, max the greatest"),
            );
        }
        em.bounds = motes::Bounds::Fixed { min, max };
    }
    em.space = match e.space.as_ref().map(|s| (s, s.get_ref().as_str())) {
        None | Some((_, "world")) => motes::Space::World,
        Some((_, "local")) => motes::Space::Local,
        Some((s, other)) => {
            ck.error(
                format!("unknown space \"{other}\""),
                span_of(s),
                Some("space is \"world\" (particles stay where they were born; the default) or \"local\" (they move and turn with the emitter)"),
            );
            motes::Space::World
        }
    };
    em
}

/// Xcode's scale speed and range: the diameter grows by a speed drawn per particle (uniform in
/// mean ± range, m/s), on top of the over-life ramps, written as an update formula of the
/// ramped size and the particle's own random number.
fn size_speed(em: &mut Emitter, s: &Spanned<DistSpec>, ck: &mut Checker) {
    if em.formulas.update.iter().any(|f| f.attribute == motes::Attribute::Size) {
        ck.error("the size is set twice, by size_speed and by an update formula", span_of(s), Some("keep one"));
        return;
    }
    let d = ck.dist(s, "size_speed", "m/s", None);
    let (mean, range) = match &d {
        Distribution::Constant(v) => (*v, 0.0),
        Distribution::Uniform { mean: Curve::Constant(m), range: Curve::Constant(r) } => (*m, *r),
        _ => {
            ck.error(
                "size_speed takes a number or { mean, range } of constants",
                span_of(s),
                Some("for a speed that changes over time, write an update formula: size = \"size + …\""),
            );
            return;
        }
    };
    // rand(1000): a stream of its own, apart from the ones formulas in the file would use.
    let text = format!("max(0, size + ({mean:?} + {range:?} * (2 * rand(1000) - 1)) * age)");
    match motes::Formula::new(motes::Attribute::Size, &text, &[]) {
        Ok(f) => em.formulas.update.push(f),
        Err(e) => ck.error(format!("size_speed: {e}"), span_of(s), None),
    }
}

fn scale_dist(d: Distribution, k: f32) -> Distribution {
    let scale = |c: Curve<f32>| c.scaled(k);
    match d {
        Distribution::Constant(v) => Distribution::Constant(v * k),
        Distribution::Uniform { mean, range } => Distribution::Uniform { mean: scale(mean), range: scale(range) },
        Distribution::Normal { mean, deviation } => {
            Distribution::Normal { mean: scale(mean), deviation: scale(deviation) }
        }
    }
}

fn transform(e: &EmitterSpec, ck: &mut Checker) -> AnimatedTransform {
    animated(&e.position, &e.rotation, &e.scale, ck)
}

/// A transform from the `position`, `rotation` and `scale` keys an emitter, a collider or a prop
/// may have (each fixed or keyed over time).
pub(crate) fn animated(
    position: &Option<Spanned<PositionSpec>>,
    rotation: &Option<Spanned<RotationSpec>>,
    scale: &Option<CurveSpec>,
    ck: &mut Checker,
) -> AnimatedTransform {
    let mut t = AnimatedTransform::default();
    if let Some(pos) = position {
        let at = span_of(pos);
        match pos.get_ref() {
            PositionSpec::Fixed(p) => t.translation = Curve::Constant(ck.vec(*p, "position", at)),
            PositionSpec::Keys(keys) if keys.is_empty() => {
                ck.error("position has no keys", at, Some("give [x, y, z] or [{ t = 0, value = [x, y, z] }, ...]"))
            }
            PositionSpec::Keys(keys) => {
                if ck.key_times(keys.iter().map(|k| k.t), "position", at.clone()) {
                    t.translation = Curve::Keys(
                        keys.iter()
                            .map(|k| Key {
                                t: k.t,
                                value: ck.vec(k.value, "position", at.clone()),
                                ease: crate::animation_config::ease(ck, k.ease.as_deref(), at.clone()),
                            })
                            .collect(),
                    );
                }
            }
        }
    }
    if let Some(r) = rotation {
        let span = r.span();
        let quat = |ck: &mut Checker, axis: V3, deg: f32| {
            Quat::from_axis_angle(
                ck.direction(&Spanned::new(span.clone(), axis), "the rotation axis"),
                ck.finite(deg, "the rotation angle", Some(span.clone())).to_radians(),
            )
        };
        match r.get_ref() {
            RotationSpec::Fixed(a) => t.rotation = Curve::Constant(quat(ck, a.axis, a.angle_deg)),
            RotationSpec::Keys(keys) if keys.is_empty() => ck.error("rotation has no keys", Some(span.clone()), None),
            RotationSpec::Keys(keys) => {
                if ck.key_times(keys.iter().map(|k| k.t), "rotation", Some(span.clone())) {
                    t.rotation = Curve::Keys(
                        keys.iter()
                            .map(|k| Key {
                                t: k.t,
                                value: quat(ck, k.axis, k.angle_deg),
                                ease: crate::animation_config::ease(ck, k.ease.as_deref(), Some(span.clone())),
                            })
                            .collect(),
                    );
                }
            }
        }
    }
    if let Some(s) = scale {
        t.scale = ck.curve(s, "scale", None);
    }
    t
}

fn force(f: &ForceSpec, at: Option<Range<usize>>, ck: &mut Checker) -> Option<Force> {
    let mut kinds = f.kinds(at.clone(), ck);
    let start = f.start.as_ref().map(|s| ck.finite(*s.get_ref(), "the force's start", span_of(s)));
    let end = f.end.as_ref().map(|e| ck.finite(*e.get_ref(), "the force's end", span_of(e)));
    if let (Some(s), Some(e), Some(span)) = (start, end, &f.end)
        && e < s
    {
        ck.error(
            format!("the force ends (end = {e} s) before it starts (start = {s} s)"),
            span_of(span),
            Some("end is the time it stops acting; give a time after start"),
        );
    }
    match kinds.len() {
        1 => {
            let (key, kind) = kinds.pop()?;
            let mut kind = kind?;
            let animate = f
                .animate
                .as_ref()
                .map_or_else(Vec::new, |a| crate::animation_config::animations(a.get_ref(), &kind, key, ck));
            // A formula's animated params are compiled live; the others stay folded.
            if let ForceKind::Formula(formula) = &mut kind {
                let named = motes::force::ForceLaw::named_params(formula);
                let live: Vec<&str> =
                    animate.iter().map(|a| a.param.as_ref()).filter(|p| named.iter().any(|n| n == p)).collect();
                if !live.is_empty()
                    && let Err(e) = formula.make_live(&live)
                {
                    ck.error(format!("the formula with its animated params: {}", e.message), at.clone(), None);
                    return None;
                }
            }
            Some(Force { start, end, animate, ..Force::from(kind) })
        }
        0 => {
            ck.error(
                "a [[force]] table needs one force",
                at.clone(),
                Some(&format!(
                    "for example `gravity = [0, -9.81, 0]`; the forces are {}",
                    crate::forces::kind_keys().join(", ")
                )),
            );
            None
        }
        _ => {
            ck.error(
                "a [[force]] table holds one force; this one holds several",
                at.clone(),
                Some("start a new [[force]] table for each force"),
            );
            None
        }
    }
}

pub(crate) fn response(
    ck: &mut Checker,
    resilience: &Option<Spanned<f32>>,
    friction: &Option<Spanned<f32>>,
    kill: bool,
    shape: ColliderShape,
) -> Collider {
    Collider {
        shape,
        resilience: ck.unit_interval(resilience, "resilience", 0.5),
        friction: friction.as_ref().map_or(0.0, |f| ck.non_negative(f, "friction")),
        kill,
        scope: Scope::All,
        motion: None,
        penalty: None,
    }
}

fn kill(k: &KillSpec, at: Option<Range<usize>>, ck: &mut Checker) -> Option<KillWhen> {
    let mut out = vec![];
    let boxed = |ck: &mut Checker, r: &RegionBox| {
        let (min, max) = (Vec3::from_array(*r.min.get_ref()), Vec3::from_array(r.max));
        if !min.cmplt(max).all() {
            ck.error(
                format!("the region's min {min} must be below its max {max} on every axis"),
                span_of(&r.min),
                None,
            );
        }
        Region::Box { min, max }
    };
    if let Some(r) = &k.inside_box {
        out.push(KillWhen::Enter(boxed(ck, r)));
    }
    if let Some(r) = &k.outside_box {
        out.push(KillWhen::Leave(boxed(ck, r)));
    }
    if let Some(r) = &k.inside_sphere {
        out.push(KillWhen::Enter(Region::Sphere {
            center: Vec3::from_array(r.center),
            radius: ck.positive(&r.radius, "the region radius", "metres"),
        }));
    }
    if let Some(r) = &k.outside_sphere {
        out.push(KillWhen::Leave(Region::Sphere {
            center: Vec3::from_array(r.center),
            radius: ck.positive(&r.radius, "the region radius", "metres"),
        }));
    }
    if let Some(d) = &k.distance_from_source {
        out.push(KillWhen::DistanceFromSource { max: ck.positive(d, "distance_from_source", "metres") });
    }
    match out.len() {
        1 => out.pop(),
        0 => {
            ck.error(
                "a [[kill]] table needs one rule",
                at.clone(),
                Some("inside_box, outside_box, inside_sphere, outside_sphere or distance_from_source"),
            );
            None
        }
        _ => {
            ck.error(
                "a [[kill]] table holds one rule; this one holds several",
                at.clone(),
                Some("start a new [[kill]] table for each"),
            );
            None
        }
    }
}

/// Things that run but probably not as meant.
fn semantic_warnings(spec: &SceneSpec, sys: &ParticleSystem, ck: &mut Checker) {
    // Capacity against the steady-state population rate × lifetime.
    let mut expected = 0.0f64;
    for e in &sys.emitters {
        let rate = match &e.rate {
            Curve::Constant(v) => *v,
            Curve::Keys(k) => k.iter().map(|k| k.value).fold(0.0, f32::max),
        };
        let life = e.lifetime.upper_bound(0.0);
        if life.is_finite() {
            expected += rate as f64 * life as f64;
        }
    }
    let cap = sys.settings.capacity as f64;
    // Over budget, the capacity is a stand-in already reported.
    let over_budget = ck.findings.iter().any(|f| f.message.contains("particle store needs"));
    if expected > cap && !over_budget {
        let span = spec.simulation.capacity.as_ref().map(|c| c.span());
        ck.warn(
            format!("capacity {cap} is below the expected population rate × lifetime ≈ {expected:.0}: births will be dropped"),
            span,
            &format!("raise `capacity` in [simulation] to at least {:.0}", expected.ceil()),
        );
    }
    // A time step far beyond the stable limit of a stiff force.
    let h = sys.substep_dt();
    let (m, size) =
        sys.emitters.first().map_or((1.0, 0.05), |e| (e.mass.mean(0.0).max(1e-9), e.size.mean(0.0).max(0.0)));
    for f in &sys.forces {
        if let Some(limit) = f.kind.stable_dt(m, size)
            && h > 2.0 * limit
        {
            let span = spec.simulation.dt.as_ref().map(|d| d.span());
            ck.warn(
                format!("the time step {h} s is far beyond the stability limit {limit:.3e} s of the {} for a particle of mass {m} kg", f.kind.name()),
                span,
                &format!("lower dt below {limit:.3e} s, or raise substeps to at least {}", (h / limit).ceil() as u32),
            );
        }
    }
}

/// The index of the emitter called `name` (the scene's `role` for it), or an error at its place
/// that suggests the nearest name.
/// The layer a force, collider or kill rule names (`emitters = ["sparks", "smoke"]`): the
/// particles of those emitters; every particle when the key is absent.
pub(crate) fn scope_of(sys: &ParticleSystem, names: &Option<Spanned<Vec<Spanned<String>>>>, ck: &mut Checker) -> Scope {
    let Some(list) = names else { return Scope::All };
    if list.get_ref().is_empty() {
        ck.error(
            "an empty emitters list would act on no particle",
            span_of(list),
            Some("name the emitters it acts on, or leave the key out to act on every particle"),
        );
        return Scope::All;
    }
    let mut tags: Vec<u32> = Vec::new();
    for n in list.get_ref() {
        // A name of copies stands for every copy.
        let copies = copies_named(sys, n.get_ref());
        if copies.is_empty() {
            tags.extend(emitter_named(sys, n, "emitter", ck).map(|k| k as u32));
        } else {
            tags.extend(copies.into_iter().map(|k| k as u32));
        }
    }
    Scope::of(tags).unwrap_or_else(|| {
        ck.error(
            format!("a layer can name the first {} emitters of a scene only", motes::scope::SCOPE_TAGS),
            span_of(list),
            Some("move the emitters this rule acts on to the top of the file"),
        );
        Scope::All
    })
}

/// The moving frame of the emitter `name` (`frame = "jet"` on a collider or prop).
pub(crate) fn frame_of(
    sys: &ParticleSystem,
    name: &Option<Spanned<String>>,
    ck: &mut Checker,
) -> Option<std::sync::Arc<motes::EmitterFrame>> {
    let k = emitter_named(sys, name.as_ref()?, "frame", ck)?;
    let e = &sys.emitters[k];
    if e.start == f32::INFINITY {
        ck.error(
            "this emitter is started by a trigger: its frame has no clock until then",
            name.as_ref().and_then(span_of),
            Some("ride in the frame of an emitter that runs from the start"),
        );
        return None;
    }
    if e.attach.is_some() {
        ck.error(
            "an attached emitter has no frame of its own to ride in",
            name.as_ref().and_then(span_of),
            Some("name the emitter at the root of the hierarchy"),
        );
        return None;
    }
    Some(std::sync::Arc::new(motes::EmitterFrame { transform: e.transform.clone(), start: e.start }))
}

/// The emitters `copies` made from a table named `name` (`name:0`, `name:1`, …), if any.
fn copies_named(sys: &ParticleSystem, name: &str) -> Vec<usize> {
    let prefix = format!("{name}:");
    let is_copy =
        |n: &str| n.strip_prefix(&prefix).is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()));
    if sys.emitters.iter().any(|e| e.name == name) {
        return Vec::new();
    }
    sys.emitters.iter().enumerate().filter(|(_, e)| is_copy(&e.name)).map(|(k, _)| k).collect()
}

pub(crate) fn emitter_named(
    sys: &ParticleSystem,
    name: &Spanned<String>,
    role: &str,
    ck: &mut Checker,
) -> Option<usize> {
    let names: Vec<&str> = sys.emitters.iter().map(|e| e.name.as_str()).collect();
    let found = names.iter().position(|m| m == name.get_ref());
    let copies = copies_named(sys, name.get_ref());
    if found.is_none() && !copies.is_empty() {
        ck.error(
            format!("\"{}\" names {} copies, and the {role} is one emitter", name.get_ref(), copies.len()),
            span_of(name),
            Some(&format!("name one copy, such as \"{}:0\"", name.get_ref())),
        );
        return None;
    }
    if found.is_none() {
        let list = if names.is_empty() { "(none)".to_string() } else { names.join(", ") };
        let hint = match crate::diagnostic::did_you_mean(name.get_ref(), names.iter().copied()) {
            Some(m) => format!("did you mean \"{m}\"? the emitters are {list}"),
            None => format!("the emitters are {list}"),
        };
        ck.error(
            format!("the {role} \"{}\" is not the name of an emitter", name.get_ref()),
            span_of(name),
            Some(&hint),
        );
    }
    found
}

fn sub_emitter(s: &SubEmitterSpec, sys: &ParticleSystem, ck: &mut Checker) -> Option<motes::SubEmitter> {
    let parent = emitter_named(sys, &s.parent, "parent", ck);
    let child = emitter_named(sys, &s.child, "child", ck);
    let trigger = match s.on.as_ref().map(|o| (o.get_ref().as_str(), o)) {
        None | Some(("death", _)) => motes::Trigger::Death,
        Some(("birth", _)) => motes::Trigger::Birth,
        Some(("collision", _)) => motes::Trigger::Collision,
        Some(("periodic", o)) => match &s.interval {
            Some(i) => motes::Trigger::Periodic { interval: ck.positive(i, "interval", "seconds") },
            None => {
                ck.error(
                    "a periodic sub-emitter needs an interval",
                    span_of(o),
                    Some("add `interval = 0.1` (seconds)"),
                );
                motes::Trigger::Death
            }
        },
        Some((other, o)) => {
            ck.error(
                format!("unknown trigger \"{other}\""),
                span_of(o),
                Some("the triggers are birth, death, collision, periodic"),
            );
            motes::Trigger::Death
        }
    };
    let d = motes::SubEmitter::default();
    Some(motes::SubEmitter {
        parent: parent? as u32,
        child: child? as u32,
        trigger,
        count: s.count.unwrap_or(d.count),
        probability: ck.unit_interval(&s.probability, "probability", 1.0),
        inherit_velocity: s.inherit_velocity.unwrap_or(0.0),
        inherit_color: s.inherit_color,
    })
}
