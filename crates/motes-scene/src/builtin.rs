//! The scenes in `scenes/`, built into the library so `motes run fountain` needs no file.

/// Built-in scenes: (name, one-line description, TOML text).
pub const BUILTIN: &[(&str, &str, &str)] = &[
    (
        "fountain",
        "a fountain: a cone of drops under gravity, falling back on the ground",
        include_str!("../../../scenes/fountain.toml"),
    ),
    (
        "box",
        "particles.c of lecture 001: particles bouncing in a box under gravity",
        include_str!("../../../scenes/box.toml"),
    ),
    (
        "fire",
        "Lamorlette and Foster's fire: B-spline flames sampled by density, breaking away, smoking",
        include_str!("../../../scenes/fire.toml"),
    ),
    ("snow", "snow falling with spirals and a light wind onto the ground", include_str!("../../../scenes/snow.toml")),
    (
        "fireworks",
        "rockets bursting into sparks that crackle (sub-emitters, three generations)",
        include_str!("../../../scenes/fireworks.toml"),
    ),
    (
        "genesis",
        "the Genesis effect: a growing ring of sources on a sphere firing along its normals",
        include_str!("../../../scenes/genesis.toml"),
    ),
    (
        "smoke",
        "smoke rising with buoyancy and curl-noise turbulence, puffs growing and fading",
        include_str!("../../../scenes/smoke.toml"),
    ),
    ("sparks", "welding sparks bouncing off a plate as stretched streaks", include_str!("../../../scenes/sparks.toml")),
    (
        "campfire",
        "smoke puffs and glowing sparks in layers: two looks, forces scoped to each",
        include_str!("../../../scenes/campfire.toml"),
    ),
    ("waterfall", "water sliding over a ledge and falling into a pool", include_str!("../../../scenes/waterfall.toml")),
    (
        "rain",
        "rain hitting the ground and splashing (collision sub-emitter)",
        include_str!("../../../scenes/rain.toml"),
    ),
    (
        "clouds",
        "clouds as a particle hierarchy: drifting parents carrying churning droplets",
        include_str!("../../../scenes/clouds.toml"),
    ),
    (
        "dreams",
        "Particle Dreams: comets on curling paths, each carrying sparkles that orbit it (a hierarchy)",
        include_str!("../../../scenes/dreams.toml"),
    ),
    (
        "plasma",
        "a cooling plasma: cations and anions under Coulomb's law in a box, pairing up",
        include_str!("../../../scenes/plasma.toml"),
    ),
    (
        "repulsion",
        "particles.c's box with its inverse-square repulsion on (pairwise, Verlet list)",
        include_str!("../../../scenes/repulsion.toml"),
    ),
    (
        "lj-melt",
        "the Lennard-Jones melt: an fcc crystal melting in a periodic box (4,000 atoms)",
        include_str!("../../../scenes/lj-melt.toml"),
    ),
    ("galaxy", "two disk galaxies colliding under Barnes–Hut gravity", include_str!("../../../scenes/galaxy.toml")),
    (
        "rope",
        "a rope of damped springs pinned at one end, swinging under gravity",
        include_str!("../../../scenes/rope.toml"),
    ),
    ("jelly", "a jelly cube of springs dropped on a plane", include_str!("../../../scenes/jelly.toml")),
    ("flag", "a flag of cloth springs pinned to its pole, in the wind", include_str!("../../../scenes/flag.toml")),
    (
        "curtain",
        "a stiff curtain stepped by implicit (backward) Euler, blown onto a ball",
        include_str!("../../../scenes/curtain.toml"),
    ),
    (
        "million",
        "a million particles bouncing in a unit box (throughput)",
        include_str!("../../../scenes/million.toml"),
    ),
    (
        "lorentz",
        "charged particles spiralling in a magnetic field (Lorentz force)",
        include_str!("../../../scenes/lorentz.toml"),
    ),
    (
        "vortex",
        "a vortex of lecture 000 swirling a column of rising particles",
        include_str!("../../../scenes/vortex.toml"),
    ),
    (
        "terrain",
        "a fly-over of a fractal height field with low clouds drifting onto its hills",
        include_str!("../../../scenes/terrain.toml"),
    ),
    (
        "house",
        "rain on a house: a closed mesh whose roof stops every drop (and splashes)",
        include_str!("../../../scenes/house.toml"),
    ),
    (
        "car",
        "a car (a moving mesh collider) driving through a layer of smoke, pushing it aside",
        include_str!("../../../scenes/car.toml"),
    ),
    (
        "grinder",
        "sparks thrown off a spinning grinder wheel (a moving collider, relative-velocity friction)",
        include_str!("../../../scenes/grinder.toml"),
    ),
    ("sand", "sand poured into a mesh bowl, sliding down its wall", include_str!("../../../scenes/sand.toml")),
    (
        "torch",
        "a torch swung through the air, its flame emitted per metre of its path",
        include_str!("../../../scenes/torch.toml"),
    ),
    (
        "swirl",
        "sparks whose colour, size, fade and swirl are written as formulas",
        include_str!("../../../scenes/swirl.toml"),
    ),
    (
        "jet",
        "a jet's flame simulated in its engine's frame on a circling plane, its smoke left behind",
        include_str!("../../../scenes/jet.toml"),
    ),
    (
        "city",
        "200 chimneys culled out of view and thinned with distance, under a budget a bonfire keeps",
        include_str!("../../../scenes/city.toml"),
    ),
    (
        "flock",
        "10,000 starlings as boids: separation, alignment and cohesion, split by a hawk",
        include_str!("../../../scenes/flock.toml"),
    ),
    (
        "spread",
        "1,500 points spread evenly over a car's body by repulsion (Turk)",
        include_str!("../../../scenes/spread.toml"),
    ),
    (
        "solar",
        "the Sun, six planets and the Moon from orbital elements, in Kepler's periods",
        include_str!("../../../scenes/solar.toml"),
    ),
    (
        "twister",
        "a dust devil: a vortex wandering along a B-spline path, leaning and swelling (animated forces)",
        include_str!("../../../scenes/twister.toml"),
    ),
    (
        "arm",
        "lecture 002's robot arm: a kinematic chain swings up and throws a ball with its tip's dQ/dt",
        include_str!("../../../scenes/arm.toml"),
    ),
    (
        "bus",
        "lecture 001's bus: a walk from the door; two faces of particles burst when the walker reaches them (triggers)",
        include_str!("../../../scenes/bus.toml"),
    ),
    (
        "windblown",
        "a mesh blown away by the wind: the car as springs that tear in a gale and fly (lecture 001's Lexus ad)",
        include_str!("../../../scenes/windblown.toml"),
    ),
    (
        "parabolas",
        "lecture 001's fountain.cpp: drops on closed-form parabolas, seekable, beside a simulated fountain",
        include_str!("../../../scenes/parabolas.toml"),
    ),
    (
        "leaf",
        "leaf venation by particles: walkers on the blade flow to the stem, merge, and leave veins as thick as what flowed (lecture 000)",
        include_str!("../../../scenes/leaf.toml"),
    ),
    (
        "tree",
        "a tree grown from its crown under the light: a wall shades one side, which grows fewer branches (lecture 000)",
        include_str!("../../../scenes/tree.toml"),
    ),
    (
        "streamers",
        "ribbons: streamers thrown up from a ring, curling in turbulence, each a strip through its history",
        include_str!("../../../scenes/streamers.toml"),
    ),
    (
        "surfaces",
        "lecture 001's procedural surfaces (ruled, Coons, revolution, tube, Platonic) as colliding props",
        include_str!("../../../scenes/surfaces.toml"),
    ),
];

/// The text of the built-in scene `name`.
#[must_use]
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|b| b.0 == name).map(|b| b.2)
}
