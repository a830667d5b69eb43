//! What each key of a scene file means to a person editing it: unit, the documented range a
//! slider should span, and a line of help; the choices of the keys that take a word; and
//! templates for new emitters, forces, colliders and the rest. The live editor builds its panel
//! from the scene's own tables and this description, not from code written per field.
//!
//! Ranges are the useful span for a slider, not limits: a value outside them is still accepted
//! where the loader accepts it (the loader's checks are the limits).

/// What a numeric key means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeyInfo {
    /// SI unit (or "" for a pure number).
    pub unit: &'static str,
    /// Slider range, in the unit.
    pub min: f64,
    /// Slider range, in the unit.
    pub max: f64,
    /// A logarithmic slider suits the key (it spans decades).
    pub log: bool,
    /// A line of help.
    pub doc: &'static str,
    /// The key takes whole numbers only.
    pub integer: bool,
}

pub(crate) const fn k(unit: &'static str, min: f64, max: f64, log: bool, doc: &'static str) -> KeyInfo {
    KeyInfo { unit, min, max, log, doc, integer: false }
}

/// Keys that take whole numbers (the scene format's u32 and u64 fields).
const INTEGER_KEYS: &[&str] = &[
    "link",
    "subdivide",
    "drops",
    "substeps",
    "seed",
    "capacity",
    "trail",
    "steps",
    "rays",
    "count",
    "cycles",
    "max_alive",
    "slices",
    "stacks",
    "flames",
    "spine_points",
    "samples",
    "bodies",
    "cells",
    "points",
    "width",
    "height",
    "n",
    "every",
    "particle_budget",
    "priority",
    "around",
    "resolution",
];

/// `section.parent.key`, `section.key` or `key` → what it means. The first match wins, most
/// specific first (see [`key_info`]).
const KEYS: &[(&str, KeyInfo)] = &[
    // [simulation]
    ("simulation.dt", k("s", 1e-5, 0.1, true, "time advanced by one step")),
    ("simulation.substeps", k("", 1.0, 64.0, false, "sub-steps per step, each dt/substeps")),
    ("simulation.duration", k("s", 0.1, 120.0, true, "how long `motes run` and `motes render` run")),
    ("simulation.steps", k("steps", 1.0, 100000.0, true, "steps of dt `motes run` takes, instead of duration")),
    ("simulation.fps", k("1/s", 1.0, 120.0, false, "output frames per second")),
    ("simulation.seed", k("", 0.0, 1000.0, false, "seed every random stream derives from")),
    ("simulation.capacity", k("particles", 100.0, 2e6, true, "most particles alive at once")),
    ("simulation.contact_speed", k("m/s", 0.0, 2.0, false, "impacts slower than this rest instead of bouncing")),
    ("simulation.trail", k("positions", 0.0, 64.0, false, "positions of history kept per particle")),
    // [diagnostics]
    ("diagnostics.every", k("steps", 1.0, 1000.0, true, "steps between rows of `motes run`'s diagnostics log")),
    // [[emitter]]
    ("emitter.rate", k("particles/s", 0.0, 20000.0, true, "births per second (Poisson)")),
    ("emitter.spread_deg", k("°", 0.0, 180.0, false, "half-angle of the cone of launch directions")),
    ("emitter.speed", k("m/s", 0.0, 50.0, false, "launch speed")),
    ("emitter.lifetime", k("s", 0.01, 60.0, true, "seconds a particle lives")),
    ("emitter.mass", k("kg", 0.001, 100.0, true, "particle mass")),
    ("emitter.size", k("m", 0.001, 2.0, true, "particle diameter")),
    ("emitter.rotation_deg", k("°", -180.0, 180.0, false, "initial sprite rotation")),
    ("emitter.spin_deg", k("°/s", -720.0, 720.0, false, "sprite spin")),
    ("emitter.color", k("", 0.0, 1.0, false, "colour: per-channel spread (linear)")),
    ("emitter.mean", k("", 0.0, 50.0, false, "mean of the distribution")),
    ("emitter.range", k("", 0.0, 20.0, false, "half-width of the uniform distribution")),
    ("emitter.deviation", k("", 0.0, 20.0, false, "standard deviation of the normal distribution")),
    ("emitter.max_alive", k("particles", 0.0, 1e6, true, "births wait while this many are alive")),
    ("emitter.inherit_velocity", k("", 0.0, 1.0, false, "share of the emitter's own velocity given to births")),
    ("emitter.start", k("s", 0.0, 60.0, false, "time the emitter starts")),
    ("emitter.duration", k("s", 0.0, 60.0, false, "seconds the emitter runs")),
    ("emitter.scale", k("", 0.01, 10.0, true, "scale of the emitter's shape")),
    ("emitter.alpha_over_life", k("", 0.0, 1.0, false, "opacity over the particle's life")),
    ("emitter.color_over_life", k("", 0.0, 8.0, false, "colour over life, linear [r, g, b, a] (above 1: emissive)")),
    ("emitter.size_over_life", k("", 0.0, 4.0, false, "size factor over the particle's life")),
    ("emitter.radius", k("m", 0.0, 10.0, false, "shape radius")),
    ("emitter.half", k("m", 0.0, 10.0, false, "box half-extents")),
    ("emitter.angle_deg", k("°", 0.0, 180.0, false, "cone half-angle, or rotation angle")),
    ("emitter.growth", k("m/s", 0.0, 5.0, false, "ring growth")),
    ("emitter.steps", k("", 1.0, 20.0, false, "fountain steps")),
    ("emitter.rays", k("", 1.0, 64.0, false, "fountain rays")),
    ("emitter.step_deg", k("°", 0.0, 45.0, false, "fountain step angle")),
    ("emitter.time", k("s", 0.0, 60.0, false, "burst time")),
    ("emitter.count", k("particles", 0.0, 100000.0, true, "particles per burst")),
    ("emitter.interval", k("s", 0.0, 10.0, false, "seconds between bursts")),
    ("emitter.cycles", k("", 0.0, 100.0, false, "bursts (0: forever)")),
    ("emitter.t", k("s", 0.0, 60.0, false, "key time")),
    ("emitter.position", k("m", -20.0, 20.0, false, "emitter position")),
    ("emitter.value", k("m", -20.0, 20.0, false, "key value")),
    ("emitter.axis", k("", -1.0, 1.0, false, "axis")),
    ("emitter.direction", k("", -1.0, 1.0, false, "launch axis")),
    ("emitter.per_metre", k("1/m", 0.0, 500.0, false, "births per metre of the keyed path travelled")),
    ("params", k("", -10.0, 10.0, false, "a named number the formulas use")),
    ("prop.scale", k("", 0.01, 500.0, true, "uniform scale of the prop (fixed or keyed)")),
    ("interaction.central_mass", k("kg", 0.0, 1e31, true, "the central body's mass (in the scene's units)")),
    (
        "interaction.orbits.color",
        k(
            "",
            0.0,
            10.0,
            false,
            "colour of the central body and the default of the others, linear RGBA (above 1: glowing)",
        ),
    ),
    ("interaction.orbits.size", k("m", 0.0, 1.0, false, "diameter drawn for the orbiting bodies")),
    ("interaction.bodies.mass", k("kg", 0.0, 1e31, true, "the body's mass")),
    ("interaction.bodies.a", k("m", 0.0, 100.0, false, "semi-major axis")),
    ("interaction.bodies.e", k("", 0.0, 0.99, false, "eccentricity")),
    ("interaction.i_deg", k("°", 0.0, 180.0, false, "inclination to the xz plane")),
    ("interaction.node_deg", k("°", -180.0, 360.0, false, "longitude of the ascending node")),
    ("interaction.peri_deg", k("°", -180.0, 360.0, false, "argument of periapsis")),
    ("interaction.anomaly_deg", k("°", -180.0, 360.0, false, "mean anomaly at time 0")),
    ("interaction.around", k("", 0.0, 20.0, false, "the body it orbits: 0 the central one, k the k-th listed")),
    ("interaction.bodies.size", k("m", 0.0, 1.0, false, "diameter drawn for the body")),
    ("interaction.spread.radius", k("m", 0.001, 10.0, true, "reach of the repulsion; Turk's is 2·√(area / points)")),
    ("interaction.points", k("points", 1.0, 1e5, true, "how many points, for Turk's radius")),
    ("interaction.spread.strength", k("m/s²", 0.0, 100.0, false, "push at zero distance")),
    ("interaction.sphere.radius", k("m", 0.01, 20.0, true, "the sphere's radius")),
    ("interaction.sphere.center", k("m", -20.0, 20.0, false, "the sphere's centre")),
    ("interaction.boids.radius", k("m", 0.1, 20.0, true, "a bird sees its neighbours within this distance")),
    ("interaction.boids.separation", k("m", 0.01, 10.0, true, "neighbours nearer than this push away")),
    ("interaction.separation_weight", k("m/s²", 0.0, 100.0, false, "the separation's push at zero distance")),
    ("interaction.alignment", k("1/s", 0.0, 10.0, false, "how fast a bird takes its neighbours' mean velocity")),
    ("interaction.cohesion", k("1/s²", 0.0, 10.0, false, "how hard a bird is drawn to its neighbours' centre")),
    (
        "emitter.size_speed",
        k("m/s", -1.0, 1.0, false, "diameter growth per second, drawn per particle (Xcode's scale speed ± range)"),
    ),
    ("emitter.copies.count", k("", 1.0, 100.0, false, "copies along x, y and z")),
    ("emitter.copies.spacing", k("m", 0.0, 50.0, false, "metres between neighbouring copies along x, y and z")),
    ("prop.copies.count", k("", 1.0, 100.0, false, "copies along x, y and z")),
    ("prop.copies.spacing", k("m", 0.0, 50.0, false, "metres between neighbouring copies along x, y and z")),
    (
        "emitter.priority",
        k("", -10.0, 10.0, false, "under a particle budget, higher priorities emit first and shed the lower"),
    ),
    (
        "emitter.lod.distance",
        k(
            "m",
            0.5,
            200.0,
            true,
            "full detail within this distance of the camera; farther, rate × (d₀/d)², sizes × d/d₀",
        ),
    ),
    ("emitter.min_fraction", k("", 0.001, 1.0, true, "the least share of the rate kept far away")),
    ("emitter.bounds.min", k("m", -50.0, 50.0, false, "least corner of the fixed culling box, in the emitter's frame")),
    (
        "emitter.bounds.max",
        k("m", -50.0, 50.0, false, "greatest corner of the fixed culling box, in the emitter's frame"),
    ),
    (
        "simulation.particle_budget",
        k("particles", 100.0, 2e6, true, "most particles the scene should hold; emitters give way by priority"),
    ),
    ("emitter.a", k("m", -20.0, 20.0, false, "line start")),
    ("emitter.b", k("m", -20.0, 20.0, false, "line end")),
    // [[force]]: each kind's keys are in its file under forces/; these are every force's.
    ("force.start", k("s", 0.0, 60.0, false, "time the force starts")),
    ("force.end", k("s", 0.0, 60.0, false, "time the force stops")),
    // [[collider]], [[kill]], [[prop]]
    ("resilience", k("", 0.0, 1.0, false, "restitution: normal speed kept after a bounce")),
    ("friction", k("", 0.0, 2.0, false, "Coulomb's μ: tangential impulse at most μ × normal impulse")),
    ("collider.point", k("m", -20.0, 20.0, false, "a point on the plane")),
    ("collider.normal", k("", -1.0, 1.0, false, "plane normal, into free space")),
    ("collider.center", k("m", -20.0, 20.0, false, "centre")),
    ("collider.radius", k("m", 0.0, 20.0, false, "radius")),
    ("collider.min", k("m", -20.0, 20.0, false, "minimum corner")),
    ("collider.max", k("m", -20.0, 20.0, false, "maximum corner")),
    ("collider.a", k("m", -20.0, 20.0, false, "one end of the capsule's axis")),
    ("collider.b", k("m", -20.0, 20.0, false, "the other end of the capsule's axis")),
    ("collider.height", k("m", 0.0, 20.0, false, "cylinder height along its +Y axis")),
    ("collider.top_radius", k("m", 0.0, 20.0, false, "cylinder top radius (0: a cone); default the base radius")),
    ("collider.major", k("m", 0.0, 20.0, false, "torus centre-circle radius")),
    ("collider.minor", k("m", 0.0, 5.0, false, "torus tube radius")),
    ("image", k("", 0.0, 0.0, false, "grey-scale PNG of heights, black low, white high")),
    ("formula", k("", 0.0, 0.0, false, "hill, ripples, saddle or waves")),
    ("collider.size", k("m", 0.0, 200.0, false, "footprint along x and z, centred on the position")),
    ("emitter.height_field.size", k("m", 0.0, 200.0, false, "height field footprint along x and z")),
    ("prop.height_field.size", k("m", 0.0, 200.0, false, "height field footprint along x and z")),
    ("prop.t", k("s", 0.0, 60.0, false, "key time")),
    ("prop.bulge", k("m", -5.0, 5.0, false, "lift of each Coons edge's middle: bottom, top, left, right")),
    ("prop.corners", k("m", -20.0, 20.0, false, "the Coons patch's corners, in order round it")),
    ("prop.turns", k("", 0.0, 10.0, false, "turns of the double helix")),
    ("prop.profile", k("m", 0.0, 10.0, false, "[radius, height] points of the profile revolved about +Y")),
    ("prop.waves", k("", 0.0, 32.0, false, "undulations of the ribbon-candy curve")),
    ("prop.points", k("m", -20.0, 20.0, false, "points of the tube's spine (a Catmull–Rom curve)")),
    ("prop.half", k("m", 0.0, 10.0, false, "half-width of the vault's square plan")),
    ("prop.amplitude", k("m", 0.0, 2.0, false, "in-and-out of the ribbon-candy curve")),
    ("prop.width", k("m", 0.0, 5.0, false, "width of the Möbius band")),
    ("prop.value", k("m", -20.0, 20.0, false, "key value")),
    ("prop.axis", k("", -1.0, 1.0, false, "rotation or spin axis")),
    ("prop.angle_deg", k("°", -360.0, 360.0, false, "rotation angle")),
    (
        "heights",
        k("m", -50.0, 50.0, false, "[low, high]: black and white of an image, the noise's extremes, a formula's base"),
    ),
    ("amplitude", k("m", -10.0, 10.0, false, "formula amplitude")),
    ("width", k("m", 0.0, 50.0, false, "formula length scale; default a quarter of the size")),
    ("resolution", k("", 2.0, 2049.0, false, "samples per side (noise and formulas); default 129")),
    ("frequency", k("1/m", 0.0, 5.0, false, "noise cycles per metre of the first octave")),
    ("octaves", k("", 1.0, 12.0, false, "noise octaves, each twice the frequency; default 5")),
    ("gain", k("", 0.0, 1.0, false, "amplitude of each octave over the one before; default 0.5")),
    ("seed", k("", 0.0, 1000.0, false, "noise seed")),
    ("file", k("", 0.0, 0.0, false, "OBJ or PLY file, or builtin:house, car, bowl, cube")),
    ("sdf", k("", 4.0, 256.0, false, "collide with a distance grid of this many cells along the longest side")),
    ("solid", k("", 0.0, 0.0, false, "closed with an inside (default), or false: a two-sided sheet")),
    ("collider.position", k("m", -20.0, 20.0, false, "where the collider's frame is (fixed or keys)")),
    ("collider.axis", k("", -1.0, 1.0, false, "rotation or spin axis")),
    ("collider.angle_deg", k("°", -360.0, 360.0, false, "rotation angle")),
    ("deg_per_s", k("°/s", -3600.0, 3600.0, false, "spin rate")),
    ("collider.t", k("s", 0.0, 60.0, false, "key time")),
    ("stiffness", k("N/m", 0.0, 1e5, false, "penalty spring k: push k·(reach − d) along the normal")),
    ("damping", k("N·s/m", 0.0, 1e3, false, "penalty dashpot on the normal speed")),
    ("reach", k("m", 0.0, 1.0, false, "distance from the surface where the push starts")),
    ("collider.value", k("m", -20.0, 20.0, false, "key value")),
    ("kill.min", k("m", -50.0, 50.0, false, "minimum corner")),
    ("kill.max", k("m", -50.0, 50.0, false, "maximum corner")),
    ("kill.center", k("m", -50.0, 50.0, false, "centre")),
    ("kill.radius", k("m", 0.0, 50.0, false, "radius")),
    ("kill.distance_from_source", k("m", 0.0, 50.0, false, "die this far from the emitter")),
    ("prop.position", k("m", -20.0, 20.0, false, "prop position")),
    ("prop.radius", k("m", 0.0, 10.0, false, "radius")),
    ("prop.height", k("m", 0.0, 10.0, false, "height")),
    ("prop.taper", k("", 0.0, 1.0, false, "top radius over base radius")),
    ("prop.major", k("m", 0.0, 10.0, false, "torus centre-circle radius")),
    ("prop.minor", k("m", 0.0, 5.0, false, "torus tube radius")),
    ("prop.slices", k("", 3.0, 64.0, false, "slices")),
    ("prop.stacks", k("", 2.0, 64.0, false, "stacks")),
    // [[sub_emitter]]
    ("sub_emitter.interval", k("s", 0.0, 5.0, false, "seconds between periodic firings")),
    ("sub_emitter.count", k("particles", 0.0, 1000.0, false, "children per firing")),
    ("sub_emitter.probability", k("", 0.0, 1.0, false, "chance a firing happens")),
    ("sub_emitter.inherit_velocity", k("", 0.0, 1.0, false, "share of the parent's velocity")),
    // [[fire]]
    ("fire.position", k("m", -20.0, 20.0, false, "base of the fire")),
    ("fire.flames", k("", 1.0, 64.0, false, "flames")),
    ("fire.spread", k("m", 0.0, 5.0, false, "radius the flame bases spread over")),
    ("fire.spine_points", k("", 2.0, 64.0, false, "points per spine")),
    ("fire.spawn_interval", k("s", 0.001, 0.5, true, "seconds between spine points")),
    ("fire.spine_lifetime", k("s", 0.05, 5.0, false, "seconds a spine point lives")),
    ("fire.wind", k("m/s", -10.0, 10.0, false, "wind")),
    ("fire.buoyancy", k("m/s", 0.0, 10.0, false, "buoyancy speed at birth")),
    ("fire.cooling", k("s", 0.01, 5.0, false, "buoyancy decay time")),
    ("fire.diffusion", k("m/√s", 0.0, 1.0, false, "random walk")),
    ("fire.height", k("m", 0.0, 10.0, false, "flames break above this height")),
    ("fire.break_rate", k("1/s", 0.0, 20.0, false, "rate of break-aways")),
    ("fire.radius", k("m", 0.0, 2.0, false, "profile radius, base to tip")),
    ("fire.samples", k("", 1.0, 2000.0, true, "candidate samples per flame")),
    ("fire.margin", k("m", 0.0, 1.0, false, "sampling box margin")),
    ("fire.falloff", k("m", 0.001, 1.0, true, "density falloff")),
    ("fire.brightness", k("", 0.0, 10.0, false, "k of the alpha k·D/n")),
    ("fire.smoke_height", k("m", 0.0, 20.0, false, "smoke above this height")),
    ("fire.size", k("m", 0.001, 1.0, true, "fire particle size")),
    // [[interaction]]
    ("interaction.cutoff", k("m", 0.0, 10.0, false, "pairs farther apart do not interact")),
    ("interaction.skin", k("m", 0.0, 1.0, false, "Verlet list skin")),
    ("interaction.periodic", k("m", 0.0, 100.0, false, "side of the periodic box")),
    ("interaction.k", k("N·m²", -1.0, 1.0, false, "inverse-square strength (positive repels)")),
    ("interaction.softening", k("m", 0.0, 1.0, false, "softening length")),
    ("interaction.charges", k("C", -10.0, 10.0, false, "charge of this emitter's particles")),
    ("interaction.g", k("m³/(kg·s²)", 0.0, 10.0, false, "gravitational constant")),
    ("interaction.epsilon", k("J", 0.0, 10.0, false, "well depth")),
    ("interaction.sigma", k("m", 0.01, 5.0, false, "zero-crossing distance")),
    ("interaction.m", k("", 1.0, 24.0, false, "repulsive exponent")),
    ("interaction.n", k("", 1.0, 24.0, false, "attractive exponent")),
    ("interaction.theta", k("", 0.0, 1.5, false, "Barnes–Hut opening angle")),
    ("interaction.stiffness", k("N/m", 1.0, 1e5, true, "spring stiffness")),
    ("interaction.damping", k("kg/s", 0.0, 50.0, false, "spring damping")),
    ("interaction.mass", k("kg", 0.001, 10.0, true, "mass of each particle")),
    ("interaction.wind", k("m/s", -20.0, 20.0, false, "wind")),
    ("interaction.air_density", k("kg/m³", 0.0, 5.0, false, "air density")),
    ("interaction.drag_coefficient", k("", 0.0, 3.0, false, "per-triangle drag coefficient")),
    ("interaction.tear_strain", k("", 0.0, 5.0, false, "springs tear above this strain")),
    ("interaction.spacing", k("m", 0.001, 2.0, true, "rest spacing")),
    ("interaction.density", k("1/m³", 0.01, 2.0, false, "number density")),
    ("interaction.temperature", k("", 0.0, 5.0, false, "initial temperature (k_B = 1)")),
    ("interaction.radius", k("m", 0.0, 100.0, false, "disk radius")),
    ("interaction.bodies", k("", 1.0, 100000.0, true, "bodies in the disk")),
    ("interaction.central_mass", k("kg", 0.0, 1000.0, false, "central mass")),
    ("interaction.size", k("m", 0.001, 1.0, true, "particle size")),
    ("interaction.origin", k("m", -20.0, 20.0, false, "corner the network starts from")),
    ("interaction.width", k("particles", 2.0, 200.0, false, "cloth points across")),
    ("interaction.height", k("particles", 2.0, 200.0, false, "cloth points down")),
    ("interaction.start", k("m", -20.0, 20.0, false, "rope start")),
    ("interaction.end", k("m", -20.0, 20.0, false, "rope end")),
    ("interaction.points", k("particles", 2.0, 500.0, false, "rope points")),
    ("interaction.cells", k("", 1.0, 40.0, false, "fcc unit cells per side (4 atoms each)")),
    ("interaction.center", k("m", -100.0, 100.0, false, "disk centre")),
    ("interaction.normal", k("", -1.0, 1.0, false, "disk normal")),
    ("interaction.velocity", k("m/s", -10.0, 10.0, false, "disk velocity")),
    ("interaction.seed", k("", 0.0, 1000.0, false, "seed of the bodies' placement")),
    // [render]
    ("render.width", k("px", 64.0, 3840.0, false, "image width")),
    ("render.height", k("px", 64.0, 2160.0, false, "image height")),
    ("render.size_scale", k("", 0.1, 10.0, true, "drawn size over the particle's size")),
    ("render.stretch", k("s", 0.0, 0.5, false, "motion stretch")),
    ("render.taper", k("", 0.0, 4.0, false, "ribbons: the tail's width over the head's")),
    ("render.point_pixels", k("px", 1.0, 16.0, false, "point size")),
    ("render.threshold", k("", 0.0, 1.0, false, "metaball iso level")),
    ("render.density", k("", 0.0, 20.0, false, "metaball density")),
    ("render.exposure", k("", 0.0, 10.0, false, "exposure")),
    ("render.still", k("s", 0.0, 60.0, false, "time of the default still")),
    ("render.soft", k("m", 0.0, 2.0, false, "depth over which particles fade into props behind them")),
    ("render.motion_blur", k("s", 0.0, 0.1, false, "shutter: seconds of motion a splat is smeared over")),
    ("render.light.direction", k("", -1.0, 1.0, false, "direction toward the light that shades particles as spheres")),
    ("render.light.ambient", k("", 0.0, 1.0, false, "share of light on the particles' dark side")),
    ("render.volume.resolution", k("voxels", 8.0, 512.0, true, "voxels along the volume's longest side")),
    ("render.volume.absorption", k("", 0.0, 20.0, false, "optical depth through a lone particle per unit alpha")),
    ("render.volume.emission", k("", 0.0, 20.0, false, "multiplier on the volume's emitted light")),
    ("render.volume.hot", k("K", 500.0, 6000.0, false, "black body: temperature at birth")),
    ("render.volume.cold", k("K", 300.0, 3000.0, false, "black body: temperature at the end of life")),
    ("render.volume.step", k("voxels", 0.1, 4.0, false, "the volume march's step")),
    ("layer.soft", k("m", 0.0, 2.0, false, "the layer's soft-particle depth")),
    ("render.flipbook.rows", k("", 1.0, 16.0, false, "rows of frames on the sprite sheet")),
    ("render.flipbook.cols", k("", 1.0, 16.0, false, "columns of frames on the sprite sheet")),
    ("render.flipbook.fps", k("1/s", 0.0, 60.0, false, "flipbook frames per second of the particle's age")),
    ("layer.flipbook.rows", k("", 1.0, 16.0, false, "rows of frames on the layer's sprite sheet")),
    ("layer.flipbook.cols", k("", 1.0, 16.0, false, "columns of frames on the layer's sprite sheet")),
    ("layer.flipbook.fps", k("1/s", 0.0, 60.0, false, "the layer's flipbook frames per second of age")),
    ("render.bloom.threshold", k("", 0.0, 10.0, false, "luminance above which light glows")),
    ("render.bloom.intensity", k("", 0.0, 4.0, false, "share of the bright light added back as glow")),
    ("render.bloom.radius", k("", 0.0, 0.5, false, "reach of the glow, a fraction of the image height")),
    ("render.fov_deg", k("°", 5.0, 120.0, false, "field of view")),
    ("render.ortho_height", k("m", 0.1, 100.0, true, "orthographic view height")),
    ("render.orbit_period", k("s", 0.0, 120.0, false, "camera orbit period (0: still)")),
    ("render.eye", k("m", -50.0, 50.0, false, "camera position")),
    ("render.target", k("m", -50.0, 50.0, false, "camera target")),
    ("render.up", k("", -1.0, 1.0, false, "camera up")),
    ("render.t", k("s", 0.0, 60.0, false, "key time")),
    ("keys", k("", -100.0, 100.0, false, "keyframes [time in s, value]")),
    // [[chain]] and what rides on one
    ("chain.position", k("m", -20.0, 20.0, false, "where the chain's base sits (fixed or keys)")),
    ("chain.axis", k("", -1.0, 1.0, false, "the joint's axis, in the previous link's frame")),
    ("chain.angle_deg", k("°", -180.0, 180.0, false, "the joint's angle (a number, keys or { keys, ease })")),
    ("chain.offset", k("m", -5.0, 5.0, false, "the link the joint carries: the offset to the next joint or the tip")),
    ("interaction.mesh.position", k("m", -20.0, 20.0, false, "where the mesh's origin is placed")),
    ("interaction.mesh.scale", k("", 0.01, 10.0, true, "uniform scale of the mesh")),
    ("interaction.mesh.subdivide", k("", 1.0, 8.0, false, "each triangle split into n² before it becomes springs")),
    ("interaction.parabolas.origin", k("m", -20.0, 20.0, false, "the nozzle of the closed-form fountain")),
    ("interaction.parabolas.drops", k("drops", 1.0, 100000.0, true, "drops on closed-form parabolas")),
    ("interaction.parabolas.speed", k("m/s", 0.1, 30.0, false, "mean launch speed")),
    ("interaction.parabolas.speed_range", k("m/s", 0.0, 10.0, false, "launch speeds uniform in speed ± this")),
    ("interaction.parabolas.spread_deg", k("°", 0.0, 90.0, false, "half-angle of the launch cone about +Y")),
    ("interaction.parabolas.gravity", k("m/s²", 0.1, 30.0, false, "downward acceleration of the drops")),
    ("interaction.parabolas.basin", k("m", -10.0, 10.0, false, "height below which a drop starts again")),
    ("interaction.parabolas.size", k("m", 0.001, 1.0, true, "drop diameter")),
    (
        "interaction.venation.stem",
        k("m", -20.0, 20.0, false, "where the walkers end: the leaf's stem, the trunk's base"),
    ),
    (
        "interaction.venation.walkers",
        k("walkers", 1.0, 100000.0, true, "walkers that start on the leaf or in the crown"),
    ),
    (
        "interaction.venation.outline",
        k("m", -20.0, 20.0, false, "the leaf's outline, corners [x, y] in the stem's plane z"),
    ),
    ("interaction.venation.alpha", k("", 0.0, 1.0, false, "α: pull towards the stem when a path is nearer")),
    ("interaction.venation.beta_distance", k("m", 0.001, 10.0, true, "D: β = min(distance to the path / D, 1)")),
    ("interaction.venation.gamma", k("", 0.0, 1.0, false, "γ: pull towards the nearest walker when it is nearer")),
    ("interaction.venation.speed", k("m/s", 0.001, 10.0, true, "how fast walkers move")),
    (
        "interaction.venation.merge",
        k("m", 0.0001, 1.0, true, "walkers this close merge; this close to a path they join it"),
    ),
    ("interaction.venation.stem_radius", k("m", 0.0001, 1.0, true, "this close to the stem a walker dies there")),
    ("interaction.venation.radius", k("m", 0.0001, 0.1, true, "tube radius of one walker's flow (radius·√flow)")),
    ("interaction.venation.sides", k("", 3.0, 64.0, false, "sides of each tube")),
    ("interaction.crown.centre", k("m", -20.0, 20.0, false, "centre of the tree's crown")),
    ("interaction.crown.radii", k("m", 0.01, 20.0, true, "semi-axes of the crown's ellipsoid")),
    ("interaction.crown.radius", k("m", 0.01, 20.0, true, "radius of a round crown")),
    ("interaction.light.grid", k("", 2.0, 128.0, false, "light grid nodes along x, y, z")),
    ("interaction.light.rays", k("", 1.0, 4096.0, false, "rays to the sky per grid node")),
    ("interaction.light.thickness", k("", 0.01, 1.0, false, "the foliage shell's thickness, a fraction of the radii")),
    ("interaction.light.density", k("1/m", 0.0, 20.0, false, "the shell's extinction: e^(−σ·L) gets through")),
    ("interaction.walls.centre", k("m", -20.0, 20.0, false, "centre of a wall that blocks the light")),
    ("interaction.walls.half", k("m", 0.01, 20.0, true, "half extents of the wall")),
    ("interaction.leaves.size", k("m", 0.01, 2.0, true, "length of each leaf at a twig end")),
    // [[trigger]]
    ("trigger.center", k("m", -20.0, 20.0, false, "centre of the trigger sphere")),
    ("trigger.radius", k("m", 0.0, 10.0, false, "radius of the trigger sphere")),
    ("trigger.min", k("m", -20.0, 20.0, false, "least corner of the trigger box")),
    ("trigger.max", k("m", -20.0, 20.0, false, "greatest corner of the trigger box")),
    ("emitter.link", k("", 0.0, 8.0, false, "the chain's link it rides on: 0 the first joint's; default the tip")),
    ("prop.link", k("", 0.0, 8.0, false, "the chain's link it rides on: 0 the first joint's; default the tip")),
    // [[layer]]
    ("layer.size_scale", k("", 0.1, 10.0, true, "the layer's drawn size over the particle's size")),
    ("layer.stretch", k("s", 0.0, 0.5, false, "the layer's motion stretch")),
    ("layer.taper", k("", 0.0, 4.0, false, "the layer's ribbons: the tail's width over the head's")),
    ("layer.point_pixels", k("px", 1.0, 16.0, false, "the layer's point size")),
];

/// What the key `key` means inside the table `parent` of the top-level section `section`
/// (`"emitter"`, `"force"`, `"simulation"`, …). `parent` may be empty.
#[must_use]
pub fn key_info(section: &str, parent: &str, key: &str) -> Option<KeyInfo> {
    let find = |name: &str| KEYS.iter().find(|(n, _)| *n == name).map(|(_, i)| *i);
    if parent == "charges" {
        // `charges = { EMITTER = coulombs }`: the keys are emitter names.
        return find("interaction.charges");
    }
    if parent == "params" {
        // `params = { NAME = number }`: the keys are the formulas' names.
        return find("params");
    }
    if section == "force" && parent == "animate" {
        // `animate.PARAM = [[t, value], …]`: the parameter as its kind describes it.
        return crate::forces::descriptions()
            .iter()
            .find_map(|d| d.key_info(d.key, key).or_else(|| d.key_info("force", key)));
    }
    if key == "keys" && parent != "gust" {
        // `{ keys = [[t, value], …], ease }`: the keys of the curve `parent`.
        return key_info(section, "animate", parent).or_else(|| key_info(section, "", parent)).or_else(|| find("keys"));
    }
    let kind = if section == "force" { crate::forces::key_info(parent, key) } else { None };
    let info = kind
        .or_else(|| find(&format!("{section}.{parent}.{key}")))
        .or_else(|| find(&format!("{section}.{key}")))
        .or_else(|| find(key));
    // `n` is a whole number in a lattice, an exponent in a Mie law.
    let integer = INTEGER_KEYS.contains(&key) && !(key == "n" && parent == "mie");
    info.map(|i| KeyInfo { integer, ..i })
}

/// The words a key accepts, when it takes one of a few.
#[must_use]
pub fn choices(section: &str, key: &str) -> Option<&'static [&'static str]> {
    Some(match (section, key) {
        ("simulation", "integrator") => &crate::convert::INTEGRATORS,
        ("simulation", "precision") => &["f32", "f64"],
        ("render", "style") => &crate::render_config::RENDER_STYLES,
        ("render", "blend") => &crate::render_config::BLENDS,
        ("render", "tone") => &crate::render_config::TONES,
        ("render", "light") => &crate::volume_config::VOLUME_LIGHTS,
        ("layer", "style") => &crate::render_config::LAYER_STYLES,
        ("layer", "blend") => &crate::render_config::BLENDS[..2],
        ("render" | "layer", "falloff") => &crate::render_config::FALLOFFS,
        ("render" | "layer", "by") => &crate::render_config::FLIP_BY,
        ("force", "ease") => &crate::animation_config::EASES,
        ("force", key) => return crate::forces::choices(key),
        ("sub_emitter", "on") => &["death", "birth", "collision", "periodic"],
        ("interaction", "pin") => &["none", "first", "top-corners", "left-edge", "top-edge"],
        ("emitter", "direction") => &["normal"],
        ("emitter", "space") => &["world", "local"],
        ("emitter", "simulate") => &["always", "when_visible"],
        (_, "ease") => &crate::animation_config::EASES,
        _ => return None,
    })
}

/// The kinds a `[[collider]]` table may hold (`plane`, `sphere`, `box`): the keys of its serde
/// type but the layer's `emitters`, so a new kind reaches the editor's switches by itself.
#[must_use]
pub fn collider_kinds() -> Vec<&'static str> {
    const PLACEMENT: [&str; 7] = ["emitters", "position", "rotation", "scale", "spin", "penalty", "frame"];
    crate::forces::fields_of::<crate::spec::ColliderSpec>().into_iter().filter(|k| !PLACEMENT.contains(k)).collect()
}

/// Starting points for new entries of a section: (name, TOML body of one table).
#[must_use]
pub fn templates(section: &str) -> &'static [(&'static str, &'static str)] {
    match section {
        "emitter" => &[
            (
                "point",
                "shape = \"point\"\nrate = 200\nspeed = { mean = 3.0, range = 0.5 }\nlifetime = { mean = 2.0, range = 0.3 }\ncolor = \"#ffd27f\"\n",
            ),
            (
                "cone",
                "shape = { cone = { angle_deg = 15 } }\nrate = 400\nspeed = { mean = 5.0, range = 1.0 }\nlifetime = { mean = 2.0, range = 0.3 }\ncolor = \"#7fb2ff\"\n",
            ),
            (
                "sphere",
                "shape = { sphere = { radius = 0.5 } }\nrate = 300\nspeed = 1.0\nlifetime = 2.0\ncolor = \"#b2ff7f\"\n",
            ),
            ("box", "shape = { box = { half = [1, 0.1, 1] } }\nrate = 300\nspeed = 0.5\nlifetime = 3.0\n"),
            ("disk", "shape = { disk = { radius = 1.0 } }\nrate = 300\nspeed = 2.0\nlifetime = 2.0\n"),
        ],
        "force" => {
            static FORCES: std::sync::LazyLock<Vec<(&str, &str)>> = std::sync::LazyLock::new(|| {
                crate::forces::descriptions()
                    .iter()
                    .map(|d| (d.title, &*format!("{} = {}\n", d.key, d.template).leak()))
                    .collect()
            });
            &FORCES
        }
        "collider" => &[
            ("ground plane", "plane = { point = [0, 0, 0], normal = [0, 1, 0], resilience = 0.5, friction = 0.1 }\n"),
            ("sphere", "sphere = { center = [0, 1, 0], radius = 0.5, resilience = 0.6 }\n"),
            ("box container", "box = { min = [-1, -1, -1], max = [1, 1, 1], container = true, resilience = 0.9 }\n"),
            ("capsule", "capsule = { a = [-0.5, 0.3, 0], b = [0.5, 0.3, 0], radius = 0.2, resilience = 0.5 }\n"),
            ("cone", "cylinder = { radius = 0.5, top_radius = 0, height = 1, resilience = 0.5 }\n"),
            ("torus", "torus = { major = 1.0, minor = 0.2 }\nposition = [0, 0.5, 0]\n"),
            (
                "terrain",
                "height_field = { noise = { frequency = 0.15, octaves = 5 }, size = [20, 20], heights = [0, 3] }\n",
            ),
            ("hill", "height_field = { formula = \"hill\", amplitude = 1.5, size = [10, 10] }\n"),
            ("house", "mesh = { file = \"builtin:house\" }\nposition = [0, 0, 0]\n"),
            (
                "spinning wheel",
                "cylinder = { radius = 0.5, height = 0.1 }\nrotation = { axis = [1, 0, 0], angle_deg = 90 }\nspin = { axis = [0, 0, 1], deg_per_s = 720 }\n",
            ),
        ],
        "kill" => &[
            ("outside a sphere", "outside_sphere = { center = [0, 0, 0], radius = 20 }\n"),
            ("below the ground", "inside_box = { min = [-100, -100, -100], max = [100, -1, 100] }\n"),
        ],
        "interaction" => &[
            (
                "repulsion",
                "pair = { law = { inverse_square = { k = 0.02, softening = 0.02 } }, cutoff = 0.3, skin = 0.05 }\n",
            ),
            ("lennard-jones", "pair = { law = { lennard_jones = { epsilon = 1.0, sigma = 0.05 } }, cutoff = 0.125 }\n"),
        ],
        _ => &[],
    }
}

/// Keys an entry of `section` may have, with the value a new one starts from (TOML text):
/// the editor offers the ones an entry lacks.
#[must_use]
pub fn optional_keys(section: &str) -> &'static [(&'static str, &'static str)] {
    match section {
        "simulation" => {
            // The core's defaults, so the editor's starting values cannot drift from them.
            static SIMULATION: std::sync::LazyLock<Vec<(&str, &str)>> = std::sync::LazyLock::new(|| {
                let d = motes::Settings::default();
                let leak = |s: String| -> &'static str { s.leak() };
                vec![
                    ("dt", leak(format!("{:?}", d.dt))),
                    ("substeps", leak(d.substeps.to_string())),
                    ("duration", "10.0"),
                    ("fps", "30.0"),
                    ("seed", leak(d.seed.to_string())),
                    ("integrator", leak(format!("\"{}\"", d.integrator.name()))),
                    ("precision", "\"f32\""),
                    ("capacity", leak(d.capacity.to_string())),
                    ("contact_speed", leak(format!("{:?}", d.contact_speed))),
                    ("trail", "0"),
                ]
            });
            &SIMULATION
        }
        "emitter" => &[
            ("name", "\"emitter\""),
            ("rate", "100.0"),
            ("speed", "1.0"),
            ("spread_deg", "0.0"),
            ("lifetime", "1.0"),
            ("mass", "1.0"),
            ("size", "0.05"),
            ("color", "\"#ffffff\""),
            ("position", "[0.0, 0.0, 0.0]"),
            ("direction", "[0.0, 1.0, 0.0]"),
            ("color_over_life", "[\"#ffffff\", \"#ffffff00\"]"),
            ("alpha_over_life", "[1.0, 0.0]"),
            ("size_over_life", "[1.0, 1.0]"),
            ("rotation_deg", "0.0"),
            ("spin_deg", "0.0"),
            ("max_alive", "10000"),
            ("inherit_velocity", "0.0"),
            ("start", "0.0"),
            ("duration", "10.0"),
        ],
        "force" => &[("start", "0.0"), ("end", "10.0")],
        "collider.plane"
        | "collider.capsule"
        | "collider.cylinder"
        | "collider.torus"
        | "collider.height_field"
        | "collider.mesh" => &[("resilience", "0.5"), ("friction", "0.0"), ("kill", "false")],
        "collider.sphere" | "collider.box" => {
            &[("resilience", "0.5"), ("friction", "0.0"), ("kill", "false"), ("container", "false")]
        }
        "fire" => &[
            ("position", "[0.0, 0.0, 0.0]"),
            ("flames", "6"),
            ("spread", "0.3"),
            ("spine_points", "12"),
            ("spawn_interval", "0.03"),
            ("spine_lifetime", "0.6"),
            ("wind", "[0.0, 0.0, 0.0]"),
            ("buoyancy", "2.0"),
            ("cooling", "0.5"),
            ("diffusion", "0.1"),
            ("height", "1.0"),
            ("break_rate", "2.0"),
            ("samples", "200"),
            ("falloff", "0.05"),
            ("brightness", "1.0"),
            ("smoke_height", "2.0"),
            ("size", "0.05"),
        ],
        "sub_emitter" => &[
            ("on", "\"death\""),
            ("interval", "0.1"),
            ("count", "10"),
            ("probability", "1.0"),
            ("inherit_velocity", "0.0"),
            ("inherit_color", "false"),
        ],
        "render" => &[
            ("size_scale", "1.0"),
            ("blend", "\"alpha\""),
            ("style", "\"sprites\""),
            ("background", "\"#101218\""),
            ("exposure", "1.0"),
            ("point_pixels", "1.0"),
            ("texture", "\"builtin:puff\""),
            ("color_blend", "1.0"),
        ],
        "layer" => &[
            ("style", "\"sprites\""),
            ("blend", "\"alpha\""),
            ("size_scale", "1.0"),
            ("texture", "\"builtin:puff\""),
            ("color_blend", "1.0"),
        ],
        _ => &[],
    }
}

/// The sections the reference lists, in the order of a scene file.
const SECTIONS: [&str; 12] = [
    "simulation",
    "emitter",
    "force",
    "collider",
    "kill",
    "render",
    "layer",
    "sub_emitter",
    "fire",
    "interaction",
    "chain",
    "trigger",
];

/// Every word a key takes, by (section, key), for the reference.
const WORD_KEYS: [(&str, &str); 14] = [
    ("render", "falloff"),
    ("layer", "falloff"),
    ("render", "tone"),
    ("simulation", "integrator"),
    ("simulation", "precision"),
    ("render", "style"),
    ("render", "blend"),
    ("layer", "style"),
    ("layer", "blend"),
    ("sub_emitter", "on"),
    ("interaction", "pin"),
    ("emitter", "direction"),
    ("emitter", "space"),
    ("emitter", "simulate"),
];

/// The key reference, `docs/scene-keys.md`, generated from this description: per section, each
/// numeric key with its unit, slider range and help; the words the word-valued keys take; and
/// the templates the editor offers. A test fails when the committed file differs.
#[must_use]
pub fn reference_markdown() -> String {
    use std::fmt::Write;
    let mut out = String::from(
        "# Scene keys\n\nGenerated from `motes-scene`'s schema (`cargo test -p motes-scene` checks it; \\\n`MOTES_BLESS=1 cargo test -p motes-scene reference` rewrites it). The live editor's sliders span\nthe ranges below; they are the useful span, not limits (the loader's checks are the limits).\nThe prose and examples are in [scene-format.md](scene-format.md).\n",
    );
    for section in SECTIONS {
        let _ = write!(out, "\n## `{section}`\n");
        let rows: Vec<_> = KEYS.iter().filter(|(name, _)| name.split('.').next() == Some(section)).collect();
        key_table(&mut out, rows.iter().map(|(name, i)| (name.split_once('.').map_or(*name, |(_, k)| k), i)));
        if section == "force" {
            // One subsection per kind, from its file under forces/.
            for d in crate::forces::descriptions() {
                let _ = write!(out, "\n### `{}`: {}\n\n{}.\n", d.key, d.title, d.doc);
                key_table(&mut out, d.keys.iter().map(|(k, i)| (*k, i)));
                for (key, words) in d.words {
                    let words: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
                    let _ = writeln!(out, "\n`{key}` takes {}.", words.join(", "));
                }
                let _ = writeln!(out, "\nTemplate: `{} = {}`", d.key, d.template);
            }
            continue;
        }
        for (sec, key) in WORD_KEYS.iter().filter(|(s, _)| *s == section) {
            if let Some(words) = choices(sec, key) {
                let words: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
                let _ = writeln!(out, "\n`{key}` takes {}.", words.join(", "));
            }
        }
        let t = templates(section);
        if !t.is_empty() {
            out.push_str("\nTemplates (the editor's Add menu):\n\n");
            for (name, text) in t {
                let _ = writeln!(out, "- {name}: `{}`", text.trim_end().replace('\n', "` `"));
            }
        }
    }
    out
}

/// A markdown table of numeric keys, sorted by name (nothing when there are none).
fn key_table<'a>(out: &mut String, rows: impl Iterator<Item = (&'a str, &'a KeyInfo)>) {
    use std::fmt::Write;
    let mut rows: Vec<_> = rows.collect();
    if rows.is_empty() {
        return;
    }
    rows.sort_by_key(|(name, _)| *name);
    out.push_str("\n| key | unit | slider range | meaning |\n| --- | --- | --- | --- |\n");
    for (key, i) in rows {
        let unit = if i.unit.is_empty() { "—" } else { i.unit };
        let scale = if i.log { ", logarithmic" } else { "" };
        let _ = writeln!(out, "| `{key}` | {unit} | {} to {}{scale} | {} |", i.min, i.max, i.doc);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `docs/scene-keys.md` is what [`reference_markdown`] writes (issue 14: the docs come
    /// from the one description, so they cannot drift from it).
    #[test]
    fn issue_14_the_key_reference_in_docs_is_generated_from_the_schema() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scene-keys.md");
        let now = reference_markdown();
        if std::env::var_os("MOTES_BLESS").is_some() {
            std::fs::write(&path, &now).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(committed == now, "docs/scene-keys.md is stale: run MOTES_BLESS=1 cargo test -p motes-scene reference");
        // Every word a key takes is in the reference (the pins included).
        for (sec, key) in WORD_KEYS {
            for w in choices(sec, key).unwrap() {
                assert!(now.contains(&format!("`{w}`")), "{sec}.{key}: {w}");
            }
        }
    }

    /// Every number in every built-in scene has a unit and a slider range in the description.
    #[test]
    fn issue_7_every_number_of_the_builtin_scenes_is_described() {
        fn walk(section: &str, parent: &str, key: &str, v: &toml::Value, missing: &mut Vec<String>) {
            match v {
                toml::Value::Integer(_) | toml::Value::Float(_) => {
                    let (p, k) =
                        if matches!(key, "mean" | "range" | "deviation") { ("", parent) } else { (parent, key) };
                    if key_info(section, p, k).is_none() {
                        missing.push(format!("{section}.{parent}.{key}"));
                    }
                }
                toml::Value::Array(a) => a.iter().for_each(|x| walk(section, parent, key, x, missing)),
                toml::Value::Table(t) => t.iter().for_each(|(k, x)| walk(section, key, k, x, missing)),
                _ => {}
            }
        }
        let mut missing = Vec::new();
        for (name, _, text) in crate::BUILTIN {
            let doc: toml::Table = toml::from_str(text).unwrap_or_else(|e| panic!("{name}: {e}"));
            for (section, v) in &doc {
                match v {
                    toml::Value::Array(entries) => {
                        entries.iter().for_each(|e| walk(section, "", section, e, &mut missing));
                    }
                    other => walk(section, "", section, other, &mut missing),
                }
            }
        }
        missing.sort();
        missing.dedup();
        assert!(missing.is_empty(), "keys without a description: {missing:?}");
    }

    /// Every template and every optional key's starting value loads as part of a scene.
    #[test]
    fn issue_7_templates_and_defaults_load() {
        for section in ["emitter", "force", "collider", "kill", "interaction"] {
            for (name, body) in templates(section) {
                let text = format!("[[{section}]]\n{body}");
                crate::load_str(name, &text, None).unwrap_or_else(|e| panic!("{section} {name}: {}", e.plain()));
            }
        }
        for (kind, body) in [
            ("plane", "normal = [0, 1, 0]"),
            ("sphere", "radius = 1.0"),
            ("box", "min = [0, 0, 0], max = [1, 1, 1]"),
            ("capsule", "b = [0, 1, 0], radius = 0.2"),
            ("cylinder", "radius = 0.5, height = 1"),
            ("torus", "major = 1, minor = 0.2"),
            ("height_field", "formula = \"hill\", size = [4, 4]"),
            ("mesh", "file = \"builtin:cube\""),
        ] {
            let extra: Vec<String> =
                optional_keys(&format!("collider.{kind}")).iter().map(|(k, v)| format!("{k} = {v}")).collect();
            let text = format!("[[collider]]\n{kind} = {{ {body}, {} }}\n", extra.join(", "));
            crate::load_str(kind, &text, None).unwrap_or_else(|e| panic!("collider {kind}: {}", e.plain()));
        }
        let fire: String = optional_keys("fire").iter().map(|(k, v)| format!("{k} = {v}\n")).collect();
        crate::load_str("fire", &format!("[[fire]]\n{fire}"), None).unwrap_or_else(|e| panic!("fire: {}", e.plain()));
        let sub: String = optional_keys("sub_emitter").iter().map(|(k, v)| format!("{k} = {v}\n")).collect();
        let text = format!(
            "[[emitter]]\nname = \"a\"\n[[emitter]]\nname = \"b\"\n[[sub_emitter]]\nparent = \"a\"\nchild = \"b\"\n{sub}"
        );
        crate::load_str("sub", &text, None).unwrap_or_else(|e| panic!("sub_emitter: {}", e.plain()));
        for section in ["simulation", "emitter", "render"] {
            let body: String = optional_keys(section).iter().map(|(k, v)| format!("{k} = {v}\n")).collect();
            let head = if section == "emitter" { "[[emitter]]" } else { &format!("[{section}]") };
            let text = format!("{head}\n{body}");
            crate::load_str(section, &text, None).unwrap_or_else(|e| panic!("{section}: {}", e.plain()));
        }
    }
}
