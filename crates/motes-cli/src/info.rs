//! `motes info`: a scene described in plain words — every table, what each emitter, force,
//! collider, kill rule, sub-emitter, fire and interaction does — with the particles expected
//! alive (estimated from the description: [`motes_scene::estimate`]) and the memory.

use crate::error::CliError;
use motes::Primitive;
use motes::{ColliderShape, Direction, Distribution, KillWhen, Region, Scope, Shape, Trigger, Vec3};
use motes_scene::{RenderBlend, RenderStyle, Scene};

pub fn info(scene: &str) -> Result<(), CliError> {
    let s = motes_scene::load(scene)?;
    for line in describe(&s) {
        out!("{line}");
    }
    Ok(())
}

/// A number as people write it: whole numbers (and those within 10⁻⁴ of one, as f32 degrees
/// often are) without decimals, others to 3 significant digits, none below the units from 100.
fn num(x: f32) -> String {
    let x = f64::from(x);
    if !x.is_finite() {
        return if x > 0.0 { "forever".into() } else { x.to_string() };
    }
    let r = x.round();
    if (x - r).abs() <= 1e-4 * x.abs().max(1.0) && r.abs() < 1e15 {
        return format!("{}", r as i64);
    }
    if x.abs() >= 100.0 {
        return format!("{x:.0}");
    }
    let decimals = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}").trim_end_matches('0').trim_end_matches('.').to_string()
}

fn vec(v: Vec3) -> String {
    format!("({}, {}, {})", num(v.x), num(v.y), num(v.z))
}

/// A count with thousands separated: 18,000.
fn count(x: f64) -> String {
    let n = x.round().max(0.0) as u64;
    let s = n.to_string();
    let mut out = String::new();
    for (k, c) in s.chars().enumerate() {
        if k > 0 && (s.len() - k).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

fn seconds(x: f64) -> String {
    if x < 1.0 && x > 0.0 { format!("{} ms", num((x * 1000.0) as f32)) } else { format!("{} s", num(x as f32)) }
}

fn distribution(d: &Distribution, unit: &str) -> String {
    match d {
        Distribution::Constant(v) => format!("{}{unit}", num(*v)),
        Distribution::Uniform { mean, range } => {
            let (m, r) = (mean.eval(0.0), range.eval(0.0));
            if r == 0.0 { format!("{}{unit}", num(m)) } else { format!("{} ± {}{unit}", num(m), num(r)) }
        }
        Distribution::Normal { mean, deviation } => {
            format!("{}{unit} (normal, deviation {})", num(mean.eval(0.0)), num(deviation.eval(0.0)))
        }
    }
}

fn shape(s: &Shape) -> String {
    match *s {
        Shape::Mesh(ref m) if m.is_volume() => {
            format!("inside a closed mesh of {} triangles, by volume", m.triangles())
        }
        Shape::Mesh(ref m) => format!("the surface of {} triangles, by area", m.triangles()),
        Shape::Point => "a point".into(),
        Shape::Line { a, b } => format!("the line from {} to {}", vec(a), vec(b)),
        Shape::Box { half, surface } => {
            format!(
                "{} a box {} × {} × {} m",
                if surface { "the faces of" } else { "inside" },
                num(2.0 * half.x),
                num(2.0 * half.y),
                num(2.0 * half.z)
            )
        }
        Shape::Sphere { radius, surface } => {
            format!("{} a sphere of radius {} m", if surface { "the surface of" } else { "inside" }, num(radius))
        }
        Shape::Disk { radius } => format!("a disk of radius {} m", num(radius)),
        Shape::Circle { radius } => format!("a circle of radius {} m", num(radius)),
        Shape::Cone { angle } => format!("a point, into a cone of {}°", num(angle.to_degrees())),
        Shape::GenesisRing { radius, growth } => {
            format!("a ring on a sphere of radius {} m, growing at {} m/s (Genesis)", num(radius), num(growth))
        }
        Shape::Fountain { steps, rays, step_angle } => {
            format!("a nozzle of {steps} rings × {rays} rays, {}° apart", num(step_angle.to_degrees()))
        }
    }
}

/// Which particles a scope takes, by the emitters' names.
fn scope(sys: &motes::ParticleSystem, sc: Scope) -> String {
    if sc.is_all() {
        return "every particle".into();
    }
    let names: Vec<String> = sys
        .emitters
        .iter()
        .enumerate()
        .filter(|(k, _)| sc.contains(*k as u32))
        .map(|(_, e)| format!("\"{}\"", e.name))
        .collect();
    format!("the particles of {}", names.join(", "))
}

fn region(r: &Region) -> String {
    match *r {
        Region::Box { min, max } => format!("the box from {} to {}", vec(min), vec(max)),
        Region::Sphere { center, radius } => format!("the ball of radius {} m about {}", num(radius), vec(center)),
    }
}

fn style(s: RenderStyle) -> String {
    match s {
        RenderStyle::Points { pixels } => format!("points of {} px", num(pixels)),
        RenderStyle::Splats => "round splats".into(),
        RenderStyle::Stretched { seconds } => format!("streaks over {} s of motion", num(seconds)),
        RenderStyle::Trails => "trails".into(),
        RenderStyle::Ribbons { taper } => format!("ribbons tapering to {taper} of their width"),
        RenderStyle::MetaballSurface { threshold } => format!("a metaball surface at {}", num(threshold)),
        RenderStyle::MetaballDensity { density } => format!("metaball density {}", num(density)),
        RenderStyle::Sprites => "textured sprites".into(),
        RenderStyle::Volume => "a volume (density splatted into a grid and ray marched)".into(),
    }
}

fn blend(b: RenderBlend) -> &'static str {
    match b {
        RenderBlend::Alpha => "alpha-blended back to front",
        RenderBlend::Additive => "added up (glow)",
        RenderBlend::Opaque => "opaque, depth-tested",
    }
}

/// The scene in words, one line each.
#[must_use]
pub fn describe(s: &Scene) -> Vec<String> {
    let sys = &s.system;
    let st = &sys.settings;
    let mut out = vec![format!("scene {}", s.file)];
    let sub = if st.substeps > 1 { format!(" of {} sub-steps", st.substeps) } else { String::new() };
    out.push(format!(
        "simulation: {} of {} steps of {}{sub}, integrated by {} in {}; {} frames per second; seed {}; room for {} particles",
        seconds(s.end_time()),
        count(s.steps as f64),
        seconds(st.dt),
        st.integrator.name(),
        if matches!(st.precision, motes::Precision::F64) { "double precision" } else { "single precision" },
        num(s.fps),
        st.seed,
        count(st.capacity as f64)
    ));
    let p = sys.particles();
    if !p.is_empty() {
        out.push(format!(
            "starts with {} particles (the initial state, lattices, disks or spring networks)",
            count(p.len() as f64)
        ));
    }
    for (k, e) in sys.emitters.iter().enumerate() {
        let pose = e.transform.pose(0.0);
        let mut what = Vec::new();
        let rate = e.rate.eval(0.0);
        if rate > 0.0 || !matches!(e.rate, motes::Curve::Constant(_)) {
            let varies =
                if matches!(e.rate, motes::Curve::Constant(_)) { "" } else { " at first (it varies over time)" };
            what.push(format!("{} particles per second{varies}", num(rate)));
        }
        for b in &e.bursts {
            let times = match b.cycles {
                0 => format!("every {} s from t = {} s", num(b.interval), num(b.time)),
                1 => format!("at t = {} s", num(b.time)),
                n => format!("{n} times, every {} s from t = {} s", num(b.interval), num(b.time)),
            };
            what.push(format!("bursts of {} {times}", count(f64::from(b.count))));
        }
        if what.is_empty() {
            what.push("only when a sub-emitter fires it".into());
        }
        let window = match e.duration {
            _ if e.start == f32::INFINITY => " from when a trigger starts it".to_string(),
            Some(d) => format!(" for {} s from t = {} s", num(d), num(e.start)),
            None if e.start > 0.0 => format!(" from t = {} s", num(e.start)),
            None => String::new(),
        };
        let dir = match e.direction {
            Direction::Normal => "along the shape's normal".to_string(),
            Direction::Axis(a) => format!("along {}", vec(a)),
        };
        let spread = if e.spread > 0.0 { format!(" within {}°", num(e.spread.to_degrees())) } else { String::new() };
        let attach = match e.attach {
            Some(pk) => format!(
                "; it runs once per living particle of \"{}\", in that particle's frame",
                sys.emitters.get(pk as usize).map_or("?", |p| p.name.as_str())
            ),
            None => String::new(),
        };
        let cap = e.max_alive.map_or(String::new(), |m| format!("; at most {} alive", count(m as f64)));
        let on_chain = on_chain(&e.transform);
        out.push(format!(
            "emitter {} \"{}\": from {} at {}{on_chain}, {}{window}; each leaves at {} {dir}{spread}, lives {}, is {} across{attach}{cap}",
            k + 1,
            e.name,
            shape(&e.shape),
            vec(pose.translation),
            what.join(" and "),
            distribution(&e.speed, " m/s"),
            match &e.lifetime {
                Distribution::Constant(v) if v.is_infinite() => "forever".into(),
                d => distribution(d, " s"),
            },
            distribution(&e.size, " m"),
        ));
        for (when, list) in [("at birth", &e.formulas.spawn), ("after every step", &e.formulas.update)] {
            for f in list {
                out.push(format!(
                    "  {when}, {} = {} ({} instructions)",
                    f.attribute.key(),
                    f.program.source(),
                    f.program.len()
                ));
            }
        }
    }
    for sube in &sys.sub_emitters {
        let name = |k: u32| sys.emitters.get(k as usize).map_or("?".to_string(), |e| format!("\"{}\"", e.name));
        let when = match sube.trigger {
            Trigger::Birth => "is born".to_string(),
            Trigger::Death => "dies".to_string(),
            Trigger::Collision => "hits a collider".to_string(),
            Trigger::Periodic { interval } => format!("has lived another {} s", num(interval)),
        };
        let chance = if sube.probability < 1.0 {
            format!(" (with probability {})", num(sube.probability))
        } else {
            String::new()
        };
        out.push(format!(
            "sub-emitter: when a particle of {} {when}, {} particles of {} are born there{chance}",
            name(sube.parent),
            count(f64::from(sube.count)),
            name(sube.child)
        ));
    }
    for (k, f) in sys.fires.iter().enumerate() {
        out.push(format!(
            "fire {}: {} flames on a disk of radius {} m at {}, spines of up to {} particles living {} s; {} candidate samples per flame per step; smoke above {} m",
            k + 1,
            f.flames,
            num(f.spread),
            vec(f.position),
            f.spine_points,
            num(f.spine_lifetime),
            count(f64::from(f.samples)),
            num(f.smoke_height)
        ));
    }
    for f in &sys.forces {
        let kind = f.kind.name();
        let a = f.kind.uniform_acceleration();
        let what = match &f.kind {
            motes::ForceKind::Formula(x) => {
                let meaning = match x.meaning {
                    motes::Meaning::Force => "force (N)",
                    motes::Meaning::Acceleration => "acceleration (m/s²)",
                    motes::Meaning::Velocity => "velocity field (m/s)",
                };
                format!("{meaning} = {} ({} instructions)", x.value.source(), x.value.len())
            }
            _ if a != Vec3::ZERO => format!("{kind} {} m/s²", vec(a)),
            _ => kind.to_string(),
        };
        let window = match (f.start, f.end) {
            (Some(a), _) if a == f32::INFINITY => ", from when a trigger switches it on".to_string(),
            (Some(a), Some(b)) => format!(", from t = {} s to {} s", num(a), num(b)),
            (Some(a), None) => format!(", from t = {} s", num(a)),
            (None, Some(b)) => format!(", until t = {} s", num(b)),
            (None, None) => String::new(),
        };
        let carried = f.carrier.map_or(String::new(), |c| {
            format!(
                ", carried by each particle of \"{}\"",
                sys.emitters.get(c as usize).map_or("?", |e| e.name.as_str())
            )
        });
        let animated = if f.animate.is_empty() {
            String::new()
        } else {
            let names: Vec<&str> = f.animate.iter().map(|a| a.param.as_ref()).collect();
            format!("; animated: {}", names.join(", "))
        };
        out.push(format!("force: {what} on {}{window}{carried}{animated}", scope(sys, f.scope)));
    }
    for t in &sys.triggers {
        out.push(trigger(sys, t));
    }
    for c in &sys.colliders {
        let what = match &c.shape {
            ColliderShape::Plane { point, normal } => {
                format!("the plane through {} facing {}", vec(*point), vec(*normal))
            }
            ColliderShape::Sphere { center, radius, container } => format!(
                "{} of radius {} m at {}",
                if *container { "the inside of a sphere" } else { "a solid sphere" },
                num(*radius),
                vec(*center)
            ),
            ColliderShape::Box { min, max, container } => format!(
                "{} from {} to {}",
                if *container { "the inside of a box" } else { "a solid box" },
                vec(*min),
                vec(*max)
            ),
            ColliderShape::Primitive(Primitive::Capsule { a, b, radius }) => {
                format!("a capsule of radius {} m from {} to {}", num(*radius), vec(*a), vec(*b))
            }
            ColliderShape::Primitive(Primitive::Cylinder { radius, top_radius, height }) => {
                if *top_radius == 0.0 {
                    format!("a cone {} m high on a base of radius {} m", num(*height), num(*radius))
                } else {
                    format!(
                        "a cylinder {} m high, radius {} m at the base and {} m at the top",
                        num(*height),
                        num(*radius),
                        num(*top_radius)
                    )
                }
            }
            ColliderShape::Primitive(Primitive::Torus { major, minor }) => {
                format!("a torus of radius {} m with a tube of radius {} m", num(*major), num(*minor))
            }
            ColliderShape::HeightField(f) => format!(
                "a height field of {} × {} samples over {} × {} m, up to y = {}",
                f.nx,
                f.nz,
                num(f.size.x),
                num(f.size.y),
                num(f.top())
            ),
            ColliderShape::Mesh(m) => format!(
                "{} of {} triangles",
                if m.is_solid() { "a solid mesh" } else { "a two-sided mesh" },
                m.triangles().len()
            ),
            ColliderShape::Sdf(g) => format!("a distance grid of {} m cells", num(g.cell())),
        };
        let placed = match &c.motion {
            None => String::new(),
            Some(m) if m.is_moving() => {
                let p = m.pose(0.0);
                format!(", moving (at {} at t = 0)", vec(p.translation))
            }
            Some(m) => format!(", placed at {}", vec(m.pose(0.0).translation)),
        };
        let what = what + &placed;
        let response = if let Some(p) = c.penalty {
            format!(
                "pushes them away by a penalty spring of {} N/m (damping {} N·s/m) from {} m off its surface",
                num(p.stiffness),
                num(p.damping),
                num(p.reach)
            )
        } else if c.kill {
            "kills the particles that reach it".to_string()
        } else {
            format!("bounces them back with resilience {} and friction {}", num(c.resilience), num(c.friction))
        };
        out.push(format!("collider: {what}; {response}; for {}", scope(sys, c.scope)));
    }
    for r in &sys.kill_rules {
        let when = match &r.when {
            KillWhen::Enter(g) => format!("inside {}", region(g)),
            KillWhen::Leave(g) => format!("outside {}", region(g)),
            KillWhen::DistanceFromSource { max } => format!("farther than {} m from their emitter", num(*max)),
        };
        out.push(format!("kill rule: {} die {when}", scope(sys, r.scope)));
    }
    for i in &sys.interactions {
        let per_step = if i.held() { 1 } else { sys.interaction_evaluations_per_step() };
        let times = if per_step == 1 { "once per step".to_string() } else { format!("{per_step} times per step") };
        out.push(format!("interaction: {}; evaluated {times}", i.describe()));
    }
    for (t, name) in &s.tags {
        if name.starts_with("interaction") {
            out.push(format!("tag {t}: {name}"));
        }
    }
    for prop in &s.props {
        let what = match &prop.shape {
            motes_scene::PropShape::Sphere { radius, .. } => format!("a sphere of radius {} m", num(*radius)),
            motes_scene::PropShape::Cylinder { radius, height, .. } => {
                format!("a cylinder of radius {} m and height {} m", num(*radius), num(*height))
            }
            motes_scene::PropShape::Torus { major, minor, .. } => {
                format!("a torus of radii {} m and {} m", num(*major), num(*minor))
            }
            motes_scene::PropShape::Mesh(m) => format!("a mesh of {} triangles", m.triangles().len()),
            motes_scene::PropShape::Surface(m) => format!("a procedural surface of {} triangles", m.triangles.len()),
            motes_scene::PropShape::HeightField(f) => {
                format!("a height field of {} × {} samples over {} × {} m", f.nx, f.nz, num(f.size.x), num(f.size.y))
            }
        };
        let moving = if prop.motion.is_moving() { ", moving" } else { "" };
        let on_chain = on_chain(&prop.motion.transform);
        out.push(format!("prop: {what} at {}{on_chain}{moving}", vec(prop.pose(0.0).translation)));
    }
    let r = &s.render;
    let layers =
        if r.layers.is_empty() { String::new() } else { format!(", with {} layers of their own", r.layers.len()) };
    out.push(format!(
        "render: {}×{} pixels, particles drawn as {}, {}{layers}; camera at {} looking at {}",
        r.width,
        r.height,
        style(r.style),
        blend(r.blend),
        vec(r.eye),
        vec(r.target)
    ));
    if let Some(d) = &s.diagnostics {
        let file = d.file.as_ref().map_or("a file named on the command line".to_string(), |f| f.display().to_string());
        out.push(format!("diagnostics: energy and momentum every {} steps to {file}", d.every));
    }
    // Alive estimate and memory.
    let est = motes_scene::estimate::alive(s, s.end_time());
    let budget = s.system.settings.budget.filter(|b| (*b as f64) < est.peak).map_or(String::new(), |b| {
        format!("; the particle budget holds the scene to {}, the least important emitters giving way", count(b as f64))
    });
    out.push(format!(
        "expected alive: about {} at most (around t = {}), about {} at the end{budget}",
        count(est.peak),
        seconds(est.peak_time),
        count(est.end)
    ));
    let mut sources: Vec<String> =
        est.sources.iter().filter(|(_, n)| *n >= 0.5).map(|(name, n)| format!("{name} {}", count(*n))).collect();
    // A city of copies lists a few, and how many more.
    const LISTED: usize = 8;
    if sources.len() > LISTED + 1 {
        let more = sources.len() - LISTED;
        sources.truncate(LISTED);
        sources.push(format!("and {more} more"));
    }
    if sources.len() > 1 {
        out.push(format!("  at most, by source: {}", sources.join(", ")));
    }
    // Bytes per particle: the columns and the step's per-particle buffers, the trail's history
    // and the f64 state if any; interactions' own structures are not in it.
    let history = s.system.particles().history_len().unwrap_or(0) as u64;
    let per = motes::Particles::bytes_per_particle(history, s.system.settings.precision == motes::Precision::F64);
    let capacity = s.system.settings.capacity;
    out.push(match s.budget.memory {
        Some(bytes) => {
            format!(
                "memory for the capacity: {} ({} particles × {per} bytes a particle{})",
                motes_scene::limits::human_bytes(bytes),
                count(capacity as f64),
                if history > 0 { format!(", a {history}-point trail included") } else { String::new() }
            ) + if s.system.interactions.is_empty() { "" } else { "; the interactions' own structures not counted" }
        }
        None => "memory for the capacity: more than a 64-bit count of bytes".into(),
    });
    out
}

/// One trigger volume in words.
fn trigger(sys: &motes::ParticleSystem, t: &motes::trigger::TriggerVolume) -> String {
    use motes::trigger::{Action, Watch};
    let region = match t.region {
        motes::kill::Region::Box { min, max } => format!("the box from {} to {}", vec(min), vec(max)),
        motes::kill::Region::Sphere { center, radius } => {
            format!("a sphere of radius {} m at {}", num(radius), vec(center))
        }
    };
    let who = match t.watch {
        Watch::Observer => "the camera".to_string(),
        Watch::Particles(sc) => format!("one of {}", scope(sys, sc)),
    };
    let name = |k: u32| sys.emitters.get(k as usize).map_or("?".to_string(), |e| format!("\"{}\"", e.name));
    let actions: Vec<String> = t
        .actions
        .iter()
        .map(|a| match *a {
            Action::Kill(sc) => format!("kills {}", scope(sys, sc)),
            Action::Start(k) => format!("starts {}", name(k)),
            Action::Stop(k) => format!("stops {}", name(k)),
            Action::ForceOn(k) => format!("switches force {} on", k + 1),
            Action::ForceOff(k) => format!("switches force {} off", k + 1),
        })
        .collect();
    let once = if t.once { "once" } else { "every time" };
    format!("trigger \"{}\": when {who} enters {region}, {once}, {}", t.name, actions.join(", "))
}

/// ", on the tip of a 3-joint chain" for a placement on a kinematic chain.
fn on_chain(t: &motes::AnimatedTransform) -> String {
    let Some(on) = &t.on else { return String::new() };
    let n = on.chain.joints.len();
    if on.link >= n {
        format!(" on the tip of a {n}-joint chain (its velocity the chain's dQ/dt)")
    } else {
        format!(" on link {} of a {n}-joint chain", on.link)
    }
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers_read_as_people_write_them() {
        assert_eq!(num(150.2), "150");
        assert_eq!(num(1000.4), "1000");
        assert_eq!(num(120.00001), "120");
        assert_eq!(num(0.0333333), "0.0333");
        assert_eq!(num(3.605), "3.61");
        assert_eq!(num(33.333), "33.3");
        assert_eq!(num(0.157_079_64), "0.157");
        assert_eq!(num(-2.5), "-2.5");
        assert_eq!(num(f32::INFINITY), "forever");
    }
}
