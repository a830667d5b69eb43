//! The scene file as written: serde structures that mirror the TOML, before any checking.
//!
//! Every table denies unknown keys (so misspellings are caught), and the values worth checking
//! keep their place in the file (`Spanned`) so a bad one can be underlined.

use serde::Deserialize;
use toml::Spanned;

/// A 3-vector: `[x, y, z]`.
pub type V3 = [f32; 3];

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct SceneSpec {
    #[serde(default)]
    pub simulation: SimulationSpec,
    #[serde(default, rename = "emitter")]
    pub emitters: Vec<EmitterSpec>,
    #[serde(default, rename = "force")]
    pub forces: Vec<Spanned<ForceSpec>>,
    #[serde(default, rename = "collider")]
    pub colliders: Vec<Spanned<ColliderSpec>>,
    #[serde(default, rename = "kill")]
    pub kills: Vec<Spanned<KillSpec>>,
    pub initial: Option<InitialSpec>,
    pub render: Option<RenderSpec>,
    #[serde(default, rename = "prop")]
    pub props: Vec<Spanned<PropSpec>>,
    #[serde(default, rename = "layer")]
    pub layers: Vec<Spanned<LayerSpec>>,
    #[serde(default, rename = "sub_emitter")]
    pub sub_emitters: Vec<Spanned<SubEmitterSpec>>,
    #[serde(default, rename = "fire")]
    pub fires: Vec<Spanned<FireSpec>>,
    #[serde(default, rename = "interaction")]
    pub interactions: Vec<Spanned<InteractionSpec>>,
    pub diagnostics: Option<Spanned<DiagnosticsSpec>>,
    pub limits: Option<Spanned<crate::limits::LimitsSpec>>,
    #[serde(default, rename = "chain")]
    pub chains: Vec<Spanned<crate::chain_config::ChainSpec>>,
    #[serde(default, rename = "trigger")]
    pub triggers: Vec<Spanned<crate::trigger_config::TriggerSpec>>,
}

/// `[diagnostics]`: what `motes run` logs of the conserved quantities.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct DiagnosticsSpec {
    pub file: Option<Spanned<String>>,
    pub every: Option<Spanned<u32>>,
    pub per_atom: Option<bool>,
    pub units: Option<Spanned<String>>,
}

/// A force between particles (`[[interaction]]`): one of `pair`, `tree_gravity`, `springs`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct InteractionSpec {
    pub pair: Option<PairSpec>,
    pub tree_gravity: Option<TreeGravitySpec>,
    pub springs: Option<SpringsSpec>,
    pub boids: Option<BoidsSpec>,
    pub spread: Option<SpreadSpec>,
    pub parabolas: Option<ParabolasSpec>,
    pub venation: Option<VenationSpec>,
}

/// `venation = { stem, walkers, outline | crown, … }`: lecture 000's plants from particles,
/// walkers flowing to a stem and leaving veins (a leaf) or branches (a tree).
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct VenationSpec {
    /// The stem (the trunk's base), metres.
    pub stem: Spanned<V3>,
    /// How many walkers start.
    pub walkers: Spanned<u32>,
    /// A leaf: its outline's corners [x, y] in the plane z = the stem's z, metres.
    pub outline: Option<Spanned<Vec<[f64; 2]>>>,
    /// Where on the leaf walkers start: "surface" (default) or "rim".
    pub on: Option<Spanned<String>>,
    /// A tree: the crown the walkers start in.
    pub crown: Option<Spanned<CrownSpec>>,
    /// The light that decides where in the crown they start (trees only).
    pub light: Option<Spanned<SkyLightSpec>>,
    pub alpha: Option<Spanned<f64>>,
    pub beta_distance: Option<Spanned<f64>>,
    pub gamma: Option<Spanned<f64>>,
    pub speed: Option<Spanned<f64>>,
    pub merge: Option<Spanned<f64>>,
    pub stem_radius: Option<Spanned<f64>>,
    /// Tube radius of one walker's flow, metres (a node's is radius·√flow).
    pub radius: Option<Spanned<f64>>,
    pub seed: Option<u64>,
    /// The walkers' colour and diameter.
    pub color: Option<Spanned<ColorSpec>>,
    pub size: Option<f32>,
    /// The veins' or branches' colour.
    pub tube_color: Option<Spanned<ColorSpec>>,
    /// Sides of each tube. Default 6.
    pub sides: Option<Spanned<u32>>,
    /// A leaf's blade, drawn as a flat prop of this colour.
    pub blade: Option<Spanned<ColorSpec>>,
    /// Leaves at the twig ends: `{ size, color }`.
    pub leaves: Option<Spanned<LeavesSpec>>,
}

/// `crown = { centre, radii }`: an ellipsoid (a sphere when the radii are equal).
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct CrownSpec {
    pub centre: V3,
    /// Semi-axes, metres; or
    pub radii: Option<V3>,
    /// one radius, metres.
    pub radius: Option<f32>,
}

/// A venation's `light = { grid, thickness, density, rays, walls }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct SkyLightSpec {
    /// Grid nodes along x, y, z. Default [12, 12, 12].
    pub grid: Option<Spanned<[u32; 3]>>,
    /// The foliage shell's thickness as a fraction of the crown's radii. Default 0.3.
    pub thickness: Option<Spanned<f64>>,
    /// Its extinction, 1/m. Default 2.
    pub density: Option<Spanned<f64>>,
    /// Rays to the sky per node. Default 64.
    pub rays: Option<Spanned<u32>>,
    /// Boxes that block the light, also drawn as props.
    #[serde(default)]
    pub walls: Vec<Spanned<WallSpec>>,
}

/// `{ centre, half, color }`: a box that blocks the light.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    pub centre: V3,
    pub half: V3,
    pub color: Option<Spanned<ColorSpec>>,
}

/// `leaves = { size, color }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct LeavesSpec {
    pub size: Spanned<f64>,
    pub color: Option<Spanned<ColorSpec>>,
}

/// `parabolas = { origin, drops, speed, speed_range, spread_deg, gravity, basin, seed, color, size }`:
/// lecture 001's fountain.cpp, drops on closed-form parabolas.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct ParabolasSpec {
    #[serde(default)]
    pub origin: V3,
    pub drops: Spanned<u32>,
    pub speed: Spanned<f32>,
    pub speed_range: Option<Spanned<f32>>,
    pub spread_deg: Option<Spanned<f32>>,
    /// Downward acceleration, m/s². Default 9.81.
    pub gravity: Option<Spanned<f32>>,
    /// Height below which a drop starts again. Default 0.
    pub basin: Option<f32>,
    pub seed: Option<u64>,
    pub color: Option<Spanned<ColorSpec>>,
    pub size: Option<f32>,
}

/// `spread = { sphere = { center, radius } | mesh = "FILE", radius | points, strength, emitters }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct SpreadSpec {
    pub sphere: Option<SpreadSphereSpec>,
    /// A mesh file (or `builtin:…`) the points are held on, as it is in the file.
    pub mesh: Option<Spanned<String>>,
    /// Reach of the repulsion, m; or
    pub radius: Option<Spanned<f64>>,
    /// the number of points, for Turk's radius 2·√(area / points).
    pub points: Option<Spanned<u64>>,
    /// Push at zero distance, m/s². Default 10.
    pub strength: Option<Spanned<f64>>,
    pub emitters: Option<Spanned<Vec<Spanned<String>>>>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct SpreadSphereSpec {
    #[serde(default)]
    pub center: V3,
    pub radius: Spanned<f32>,
}

/// `boids = { radius, separation, separation_weight, alignment, cohesion, emitters }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct BoidsSpec {
    /// Neighbours within this distance are seen, m.
    pub radius: Spanned<f64>,
    /// Neighbours nearer than this push away, m.
    pub separation: Spanned<f64>,
    /// m/s² at zero distance. Default 10.
    pub separation_weight: Option<Spanned<f64>>,
    /// 1/s. Default 1.
    pub alignment: Option<Spanned<f64>>,
    /// 1/s². Default 0.5.
    pub cohesion: Option<Spanned<f64>>,
    /// The birds (a layer); default all.
    pub emitters: Option<Spanned<Vec<Spanned<String>>>>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct PairSpec {
    pub law: LawSpec,
    pub cutoff: Option<Spanned<f64>>,
    pub skin: Option<Spanned<f64>>,
    /// A periodic cube of this side from the origin, metres.
    pub periodic: Option<Spanned<f64>>,
    /// Fill a periodic cube with an fcc lattice (which sets the side).
    pub fcc: Option<FccSpec>,
    /// The emitters whose particles interact (a layer); default all.
    pub emitters: Option<Spanned<Vec<Spanned<String>>>>,
    /// Charge of each emitter's particles, coulombs, by emitter name (for `coulomb`).
    pub charges: Option<Spanned<std::collections::BTreeMap<String, f64>>>,
    /// Keep the store in cell order for the neighbour list (default true).
    pub reorder: Option<bool>,
    /// LAMMPS's `neigh_modify every N check no`: rebuild the list every N steps, unchecked.
    pub rebuild_every: Option<Spanned<u32>>,
}

/// An fcc lattice of `cells`³ unit cells at number density `density`, velocities at `temperature`
/// (k_B = 1, unit masses).
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct FccSpec {
    pub cells: u32,
    pub density: f64,
    pub temperature: f64,
    pub seed: Option<u64>,
    pub color: Option<Spanned<ColorSpec>>,
    pub size: Option<f32>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum LawSpec {
    InverseSquare { k: f64, softening: Option<f64> },
    Coulomb { k: f64, softening: Option<f64> },
    Gravity { g: f64, softening: Option<f64> },
    LennardJones { epsilon: f64, sigma: f64, shift: Option<bool> },
    Mie { epsilon: f64, sigma: f64, c: f64, m: f64, n: f64 },
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct TreeGravitySpec {
    pub g: Option<f64>,
    pub theta: Option<Spanned<f64>>,
    pub softening: Option<f64>,
    pub accuracy: Option<Spanned<String>>,
    #[serde(default)]
    pub disks: Vec<Spanned<DiskSpec>>,
    /// A central body and bodies on Keplerian orbits (a solar system).
    pub orbits: Option<Spanned<OrbitsSpec>>,
}

/// `orbits = { central_mass, center, bodies = [{ mass, a, e, i_deg, node_deg, peri_deg,
/// anomaly_deg, around }] }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct OrbitsSpec {
    pub central_mass: Spanned<f64>,
    #[serde(default)]
    pub center: V3,
    pub color: Option<Spanned<ColorSpec>>,
    pub size: Option<f32>,
    pub bodies: Vec<Spanned<BodySpec>>,
}

/// One body on its orbit about the central body (`around = 0`, the default) or an earlier body
/// (`around = k`, the k-th, counting from 1).
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub mass: f64,
    pub a: f64,
    #[serde(default)]
    pub e: f64,
    #[serde(default)]
    pub i_deg: f64,
    #[serde(default)]
    pub node_deg: f64,
    #[serde(default)]
    pub peri_deg: f64,
    #[serde(default)]
    pub anomaly_deg: f64,
    #[serde(default)]
    pub around: usize,
    pub color: Option<Spanned<ColorSpec>>,
    pub size: Option<f32>,
}

/// A rotating disk of bodies about a central mass (a galaxy).
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct DiskSpec {
    #[serde(default)]
    pub center: V3,
    pub velocity: Option<V3>,
    pub normal: Option<V3>,
    pub radius: Spanned<f32>,
    pub bodies: u32,
    pub mass: Spanned<f32>,
    pub central_mass: Option<f32>,
    pub color: Option<Spanned<ColorSpec>>,
    pub size: Option<f32>,
    pub seed: Option<u64>,
}

/// A spring network that also creates its particles.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct SpringsSpec {
    /// `{ start, end, points }`.
    pub rope: Option<RopeSpec>,
    /// `{ origin, width, height, spacing }` in the xy plane.
    pub cloth: Option<ClothSpec>,
    /// `{ origin, n, spacing }`: a jelly cube.
    pub lattice: Option<LatticeSpec>,
    /// `{ file, position, scale }`: a mesh's vertices and edges (a car blown away by the wind).
    pub mesh: Option<MeshNetSpec>,
    pub stiffness: Spanned<f64>,
    pub damping: Option<f64>,
    pub mass: Spanned<f64>,
    /// `"first"`, `"top-corners"`, `"left-edge"` or `"none"`.
    pub pin: Option<Spanned<String>>,
    pub wind: Option<V3>,
    pub air_density: Option<f64>,
    pub drag_coefficient: Option<f64>,
    pub tear_strain: Option<f64>,
    /// Backward Euler for the network instead of explicit forces.
    pub implicit: Option<bool>,
    pub color: Option<Spanned<ColorSpec>>,
    pub size: Option<f32>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct MeshNetSpec {
    pub file: Spanned<String>,
    #[serde(default)]
    pub position: V3,
    pub scale: Option<f32>,
    /// Each triangle split into n² (default 1: as the file has them).
    pub subdivide: Option<Spanned<u32>>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct RopeSpec {
    pub start: V3,
    pub end: V3,
    pub points: u32,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct ClothSpec {
    #[serde(default)]
    pub origin: V3,
    pub width: u32,
    pub height: u32,
    pub spacing: f64,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct LatticeSpec {
    #[serde(default)]
    pub origin: V3,
    pub n: u32,
    pub spacing: f64,
}

/// A Lamorlette–Foster fire (`[[fire]]`); every key is optional (see `motes::FireSource`).
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct FireSpec {
    pub position: Option<V3>,
    pub flames: Option<Spanned<u32>>,
    pub spread: Option<Spanned<f32>>,
    pub spine_points: Option<Spanned<u32>>,
    pub spawn_interval: Option<Spanned<f32>>,
    pub spine_lifetime: Option<Spanned<f32>>,
    pub wind: Option<V3>,
    pub buoyancy: Option<Spanned<f32>>,
    pub cooling: Option<Spanned<f32>>,
    pub diffusion: Option<Spanned<f32>>,
    pub height: Option<Spanned<f32>>,
    pub break_rate: Option<Spanned<f32>>,
    /// Profile radius over the spine, base to tip: stops spread evenly.
    pub radius: Option<Spanned<Vec<f32>>>,
    pub samples: Option<Spanned<u32>>,
    pub margin: Option<Spanned<f32>>,
    pub falloff: Option<Spanned<f32>>,
    pub brightness: Option<Spanned<f32>>,
    /// Basis colour over the spine, base to tip: stops spread evenly.
    pub color: Option<Spanned<Vec<ColorSpec>>>,
    pub smoke_height: Option<Spanned<f32>>,
    pub smoke_color: Option<Spanned<ColorSpec>>,
    pub size: Option<Spanned<f32>>,
}

/// An emitter fired by another emitter's particles; emitters are named by their `name`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct SubEmitterSpec {
    pub parent: Spanned<String>,
    pub child: Spanned<String>,
    /// `"birth"`, `"death"` (default), `"collision"` or `"periodic"` (with `interval`).
    pub on: Option<Spanned<String>>,
    pub interval: Option<Spanned<f32>>,
    pub count: Option<u32>,
    pub probability: Option<Spanned<f32>>,
    pub inherit_velocity: Option<f32>,
    #[serde(default)]
    pub inherit_color: bool,
}

/// A mesh prop: drawn by `motes render`, optionally also a collider.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct PropSpec {
    pub mesh: MeshSpec,
    pub position: Option<Spanned<PositionSpec>>,
    pub rotation: Option<Spanned<RotationSpec>>,
    pub scale: Option<CurveSpec>,
    pub spin: Option<Spanned<SpinSpec>>,
    pub color: Option<Spanned<ColorSpec>>,
    pub texture: Option<Spanned<String>>,
    /// Also a collider of its own shape, with the default response.
    #[serde(default)]
    pub collide: bool,
    /// A mesh file's solidity as a collider: closed (the default) or a two-sided sheet.
    pub solid: Option<bool>,
    pub collider: Option<PropColliderSpec>,
    /// The emitter whose moving frame the prop's placement is in.
    pub frame: Option<Spanned<String>>,
    /// The kinematic chain it rides on (at the tip, or on `link`).
    pub chain: Option<Spanned<String>>,
    /// Which link of the chain: 0 the first joint's; default the tip.
    pub link: Option<Spanned<u32>>,
    /// A grid of copies of this prop.
    pub copies: Option<Spanned<crate::copies::CopiesSpec>>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum MeshSpec {
    Sphere {
        radius: Spanned<f32>,
        slices: Option<u32>,
        stacks: Option<u32>,
    },
    Cylinder {
        radius: Spanned<f32>,
        height: Spanned<f32>,
        taper: Option<f32>,
        slices: Option<u32>,
    },
    Torus {
        major: Spanned<f32>,
        minor: Spanned<f32>,
        slices: Option<u32>,
        stacks: Option<u32>,
    },
    /// A mesh file (OBJ or PLY) or a built-in mesh (`builtin:house`).
    File(Spanned<String>),
    /// Lecture 001's procedural surfaces.
    Revolution {
        profile: Spanned<Vec<[f32; 2]>>,
        slices: Option<u32>,
    },
    Tube {
        points: Spanned<Vec<V3>>,
        radius: Spanned<f32>,
        sides: Option<u32>,
        segments: Option<u32>,
    },
    RibbonCandy {
        radius: Spanned<f32>,
        height: Spanned<f32>,
        amplitude: Option<f32>,
        waves: Option<u32>,
        segments: Option<u32>,
    },
    DoubleHelix {
        radius: Spanned<f32>,
        height: Spanned<f32>,
        turns: Option<f32>,
        segments: Option<u32>,
    },
    Mobius {
        radius: Spanned<f32>,
        width: Spanned<f32>,
        segments: Option<u32>,
    },
    VaultedRoof {
        half: Spanned<f32>,
        height: Spanned<f32>,
        segments: Option<u32>,
    },
    Coons {
        corners: Spanned<[V3; 4]>,
        bulge: Option<[f32; 4]>,
        segments: Option<u32>,
    },
    Platonic {
        solid: Spanned<String>,
        radius: Spanned<f32>,
    },
    /// A box of half-extents `half` about its origin.
    #[serde(rename = "box")]
    Cuboid {
        half: Spanned<V3>,
    },
    HeightField(Box<HeightFieldSpec>),
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct PropColliderSpec {
    /// The emitters whose particles it stops (a layer); default all.
    pub emitters: Option<Spanned<Vec<Spanned<String>>>>,
    pub penalty: Option<Spanned<PenaltySpec>>,
    pub resilience: Option<Spanned<f32>>,
    pub friction: Option<Spanned<f32>>,
    #[serde(default)]
    pub kill: bool,
}

/// A `[[layer]]` table: how some emitters' particles are drawn.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct LayerSpec {
    /// The emitters whose particles the layer draws.
    pub emitters: Spanned<Vec<Spanned<String>>>,
    pub style: Option<Spanned<String>>,
    pub blend: Option<Spanned<String>>,
    pub size_scale: Option<Spanned<f32>>,
    pub stretch: Option<f32>,
    pub point_pixels: Option<f32>,
    /// Ribbons: the width at the tail over the width at the head. Default 0.25.
    pub taper: Option<f32>,
    pub texture: Option<Spanned<String>>,
    /// How much the particle's colour tints its sprite's texture, in [0, 1] (Xcode's colour
    /// blend factor).
    pub color_blend: Option<Spanned<f32>>,
    pub falloff: Option<Spanned<String>>,
    pub soft: Option<Spanned<f32>>,
    pub flipbook: Option<Spanned<FlipbookSpec>>,
    /// Coloured transparency: per channel, the share of the light behind that passes.
    pub transmit: Option<Spanned<ColorSpec>>,
}

/// How `motes render` draws the scene.
#[derive(Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct RenderSpec {
    pub width: Option<Spanned<u32>>,
    pub height: Option<Spanned<u32>>,
    pub background: Option<Spanned<ColorSpec>>,
    pub style: Option<Spanned<String>>,
    pub blend: Option<Spanned<String>>,
    pub size_scale: Option<Spanned<f32>>,
    pub stretch: Option<f32>,
    pub point_pixels: Option<f32>,
    /// Ribbons: the width at the tail over the width at the head. Default 0.25.
    pub taper: Option<f32>,
    pub threshold: Option<f32>,
    pub texture: Option<Spanned<String>>,
    /// How much the particle's colour tints its sprite's texture, in [0, 1].
    pub color_blend: Option<Spanned<f32>>,
    pub density: Option<f32>,
    pub exposure: Option<Spanned<f32>>,
    /// `"clamp"`, `"exponential"` or `"filmic"`.
    pub tone: Option<Spanned<String>>,
    pub bloom: Option<Spanned<BloomSpec>>,
    /// Seconds: the time `motes render out.png` draws by default.
    pub still: Option<Spanned<f32>>,
    /// How splats fall off to their rim.
    pub falloff: Option<Spanned<String>>,
    /// Metres of depth over which particles fade into the props behind them.
    pub soft: Option<Spanned<f32>>,
    /// The sprite texture as a sheet of frames.
    pub flipbook: Option<Spanned<FlipbookSpec>>,
    /// Seconds of motion a splat is smeared over.
    pub motion_blur: Option<Spanned<f32>>,
    /// A directional light that shades particles as spheres.
    pub light: Option<Spanned<LightSpec>>,
    /// Coloured transparency of alpha-blended particles.
    pub transmit: Option<Spanned<ColorSpec>>,
    /// How the particles drawn as `volume` become a medium.
    pub volume: Option<Spanned<VolumeSpec>>,
    pub camera: Option<CameraSpec>,
}

/// `volume = { light, resolution, absorption, emission, hot, cold, smoke, step }`: the
/// medium the `volume` style's particles make.
#[derive(Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct VolumeSpec {
    /// `"color"` or `"blackbody"`.
    pub light: Option<Spanned<String>>,
    pub resolution: Option<Spanned<u32>>,
    pub absorption: Option<Spanned<f32>>,
    pub emission: Option<Spanned<f32>>,
    /// Kelvin at birth and at the end of life (black-body light).
    pub hot: Option<Spanned<f32>>,
    pub cold: Option<Spanned<f32>>,
    pub smoke: Option<Spanned<ColorSpec>>,
    /// The march's step, voxels.
    pub step: Option<Spanned<f32>>,
    /// Coloured transparency: the share of each channel's optical depth the medium lacks.
    pub transmit: Option<Spanned<ColorSpec>>,
}

/// `light = { direction, ambient }`: particles shaded as spheres.
#[derive(Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct LightSpec {
    pub direction: Option<V3>,
    pub ambient: Option<Spanned<f32>>,
}

/// `flipbook = { rows, cols, by, fps, blend }`: a sprite texture as a sheet of frames.
#[derive(Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct FlipbookSpec {
    pub rows: Option<Spanned<u32>>,
    pub cols: Option<Spanned<u32>>,
    /// `"age"`, `"rate"` or `"random"`.
    pub by: Option<Spanned<String>>,
    pub fps: Option<Spanned<f32>>,
    pub blend: Option<bool>,
}

/// `bloom = { threshold, intensity, radius }`: glow of the light above a threshold.
#[derive(Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct BloomSpec {
    pub threshold: Option<Spanned<f32>>,
    pub intensity: Option<Spanned<f32>>,
    pub radius: Option<Spanned<f32>>,
}

#[derive(Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    pub eye: Option<V3>,
    pub target: Option<V3>,
    pub up: Option<Spanned<V3>>,
    pub fov_deg: Option<Spanned<f32>>,
    pub ortho_height: Option<Spanned<f32>>,
    pub orbit_period: Option<f32>,
    pub path: Option<Spanned<Vec<EyeKey>>>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct EyeKey {
    pub t: f32,
    pub eye: V3,
    /// Where the camera looks at this key (every key or none).
    pub target: Option<V3>,
    /// How the path leaves this key: linear (default), hold, smooth, spline or bspline.
    pub ease: Option<String>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    pub dt: Option<Spanned<f64>>,
    pub precision: Option<Spanned<String>>,
    pub substeps: Option<Spanned<u32>>,
    pub duration: Option<Spanned<f32>>,
    pub steps: Option<Spanned<u64>>,
    pub fps: Option<Spanned<f32>>,
    pub seed: Option<u64>,
    pub integrator: Option<Spanned<String>>,
    pub capacity: Option<Spanned<u64>>,
    pub contact_speed: Option<Spanned<f32>>,
    pub trail: Option<Spanned<u32>>,
    /// Most particles the scene should hold; emitters give way by priority.
    pub particle_budget: Option<Spanned<u64>>,
}

/// A number, or keys `[[t, value], ...]` over time, or `{ keys = [[t, value], ...], ease }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum CurveSpec {
    Constant(f32),
    Keys(Vec<[f32; 2]>),
    Eased(EasedCurve),
}

/// `{ keys = [[t, value], ...], ease = "smooth" }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct EasedCurve {
    pub keys: Vec<[f32; 2]>,
    pub ease: Option<String>,
}

/// A number, or `{ mean, range }` (uniform), or `{ mean, deviation }` (normal).
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum DistSpec {
    Constant(f32),
    Table(DistTable),
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct DistTable {
    pub mean: CurveSpec,
    pub range: Option<CurveSpec>,
    pub deviation: Option<CurveSpec>,
}

/// `"#rrggbb"`, `"#rrggbbaa"` (sRGB, as colour pickers give) or `[r, g, b, a]` (linear).
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum ColorSpec {
    Hex(String),
    Linear([f32; 4]),
}

#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum ColorDistSpec {
    One(ColorSpec),
    Table(ColorDistTable),
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct ColorDistTable {
    pub mean: ColorSpec,
    #[serde(default)]
    pub range: [f32; 4],
}

#[derive(Deserialize, Debug, Clone)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    Point,
    Line {
        a: V3,
        b: V3,
    },
    Box {
        half: V3,
        #[serde(default)]
        surface: bool,
    },
    Sphere {
        radius: Spanned<f32>,
        #[serde(default)]
        surface: bool,
    },
    Disk {
        radius: Spanned<f32>,
    },
    Circle {
        radius: Spanned<f32>,
    },
    Cone {
        angle_deg: Spanned<f32>,
    },
    GenesisRing {
        radius: Spanned<f32>,
        growth: f32,
    },
    Fountain {
        steps: u32,
        rays: u32,
        step_deg: Spanned<f32>,
    },
    /// On a mesh's surface by area (or inside it by volume).
    Mesh {
        file: Spanned<String>,
        #[serde(default)]
        volume: bool,
        /// Births take the file's vertex colours (times the emitter's colour).
        #[serde(default)]
        colors: bool,
    },
    /// On a height field's surface by area.
    HeightField(Box<Spanned<HeightFieldSpec>>),
}

/// `"normal"` or an axis `[x, y, z]`.
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum DirectionSpec {
    Named(String),
    Axis(V3),
}

/// A fixed position, or keys `[{ t, value = [x, y, z] }, ...]`.
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum PositionSpec {
    Fixed(V3),
    Keys(Vec<PositionKey>),
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct PositionKey {
    pub t: f32,
    pub value: V3,
    /// How the path leaves this key: linear (default), hold, smooth, spline or bspline.
    pub ease: Option<String>,
}

/// `{ axis, angle_deg }`, or keys `[{ t, axis, angle_deg }, ...]`.
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum RotationSpec {
    Fixed(AxisAngle),
    Keys(Vec<RotationKey>),
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct AxisAngle {
    pub axis: V3,
    pub angle_deg: f32,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct RotationKey {
    pub t: f32,
    pub axis: V3,
    pub angle_deg: f32,
    /// How the rotation leaves this key: linear (default), hold or smooth (spline and bspline
    /// ease a rotation as smooth).
    pub ease: Option<String>,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct BurstSpec {
    #[serde(default)]
    pub time: f32,
    pub count: u32,
    pub interval: Option<Spanned<f32>>,
    pub cycles: Option<u32>,
}

#[derive(Deserialize, Debug, Default, Clone)]
#[serde(deny_unknown_fields)]
pub struct EmitterSpec {
    pub name: Option<Spanned<String>>,
    /// The kinematic chain it rides on (at the tip, or on `link`).
    pub chain: Option<Spanned<String>>,
    /// Which link of the chain: 0 the first joint's; default the tip.
    pub link: Option<Spanned<u32>>,
    /// Births per metre of the keyed path the emitter travels.
    pub per_metre: Option<Spanned<f32>>,
    pub shape: Option<ShapeSpec>,
    pub position: Option<Spanned<PositionSpec>>,
    pub rotation: Option<Spanned<RotationSpec>>,
    pub scale: Option<CurveSpec>,
    pub direction: Option<Spanned<DirectionSpec>>,
    pub spread_deg: Option<Spanned<f32>>,
    pub speed: Option<Spanned<DistSpec>>,
    pub lifetime: Option<Spanned<DistSpec>>,
    pub mass: Option<Spanned<DistSpec>>,
    pub size: Option<Spanned<DistSpec>>,
    pub rotation_deg: Option<Spanned<DistSpec>>,
    pub spin_deg: Option<Spanned<DistSpec>>,
    pub color: Option<Spanned<ColorDistSpec>>,
    pub rate: Option<Spanned<CurveSpec>>,
    #[serde(default)]
    pub bursts: Vec<Spanned<BurstSpec>>,
    pub max_alive: Option<u64>,
    pub inherit_velocity: Option<f32>,
    pub start: Option<f32>,
    pub duration: Option<Spanned<f32>>,
    pub color_over_life: Option<Spanned<Vec<StopSpec<ColorSpec>>>>,
    pub alpha_over_life: Option<Spanned<Vec<StopSpec<f32>>>>,
    pub size_over_life: Option<Spanned<Vec<StopSpec<f32>>>>,
    /// Name of the emitter whose particles carry this one as a child system.
    pub attach: Option<Spanned<String>>,
    /// "world" (the default) or "local": whether its particles move with it.
    pub space: Option<Spanned<String>>,
    /// Under a particle budget, higher priorities emit first.
    pub priority: Option<i32>,
    /// Growth of the diameter, m/s: a number or `{ mean, range }` (Xcode's scale speed).
    pub size_speed: Option<Spanned<DistSpec>>,
    /// "always" (the default) or "when_visible".
    pub simulate: Option<Spanned<String>>,
    /// Level of detail by distance from the camera.
    pub lod: Option<Spanned<LodSpec>>,
    /// A fixed box in the emitter's frame, for culling, instead of one computed from its
    /// particles.
    pub bounds: Option<Spanned<BoundsSpec>>,
    /// A grid of copies of this emitter.
    pub copies: Option<Spanned<crate::copies::CopiesSpec>>,
    /// Named numbers its formulas use.
    pub params: Option<crate::formula_config::ParamsSpec>,
    /// Formulas run on each newborn.
    pub spawn: Option<Spanned<crate::formula_config::FormulasSpec>>,
    /// Formulas run after every step.
    pub update: Option<Spanned<crate::formula_config::FormulasSpec>>,
}

pub use crate::forces::ForceSpec;

/// `lod = { distance = 10, min_fraction = 0.05 }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct LodSpec {
    pub distance: Spanned<f32>,
    pub min_fraction: Option<Spanned<f32>>,
}

/// `bounds = { min = [..], max = [..] }`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct BoundsSpec {
    pub min: V3,
    pub max: V3,
}

/// A stop of an over-life ramp: a value (stops spread evenly over the life), or `[t, value]`
/// at normalised age t.
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum StopSpec<T> {
    Even(T),
    At(f32, T),
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct ColliderSpec {
    /// The emitters whose particles it stops (a layer); default all.
    pub emitters: Option<Spanned<Vec<Spanned<String>>>>,
    pub plane: Option<PlaneSpec>,
    pub sphere: Option<SphereColliderSpec>,
    #[serde(rename = "box")]
    pub aabb: Option<BoxColliderSpec>,
    pub capsule: Option<CapsuleSpec>,
    pub cylinder: Option<CylinderColliderSpec>,
    pub torus: Option<TorusColliderSpec>,
    pub height_field: Option<Spanned<HeightFieldSpec>>,
    pub mesh: Option<Spanned<MeshFileSpec>>,
    /// Where the collider's frame is (fixed or keyed), like an emitter's.
    pub position: Option<Spanned<PositionSpec>>,
    pub rotation: Option<Spanned<RotationSpec>>,
    pub scale: Option<CurveSpec>,
    pub spin: Option<Spanned<SpinSpec>>,
    pub penalty: Option<Spanned<PenaltySpec>>,
    /// The emitter whose moving frame the collider's shape and placement are in.
    pub frame: Option<Spanned<String>>,
}

/// `penalty = { stiffness, damping, reach }`: collision by repulsion instead of an exact bounce.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct PenaltySpec {
    pub stiffness: Spanned<f32>,
    pub damping: Option<Spanned<f32>>,
    pub reach: Option<Spanned<f32>>,
}

/// `spin = { axis = [0, 0, 1], deg_per_s = 720 }`: a steady rotation about an axis through the
/// collider's origin.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct SpinSpec {
    pub axis: Spanned<V3>,
    pub deg_per_s: Spanned<f32>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct CapsuleSpec {
    #[serde(default)]
    pub a: V3,
    pub b: Spanned<V3>,
    pub radius: Spanned<f32>,
    pub resilience: Option<Spanned<f32>>,
    pub friction: Option<Spanned<f32>>,
    #[serde(default)]
    pub kill: bool,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct CylinderColliderSpec {
    pub radius: Spanned<f32>,
    pub top_radius: Option<Spanned<f32>>,
    pub height: Spanned<f32>,
    pub resilience: Option<Spanned<f32>>,
    pub friction: Option<Spanned<f32>>,
    #[serde(default)]
    pub kill: bool,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct TorusColliderSpec {
    pub major: Spanned<f32>,
    pub minor: Spanned<f32>,
    pub resilience: Option<Spanned<f32>>,
    pub friction: Option<Spanned<f32>>,
    #[serde(default)]
    pub kill: bool,
}

/// A height field: from a grey-scale PNG, fractal noise, or one of lecture 001's formulas.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct HeightFieldSpec {
    pub image: Option<Spanned<String>>,
    pub noise: Option<Spanned<NoiseSpec>>,
    pub formula: Option<Spanned<String>>,
    /// Footprint along x and z, metres, centred on the collider's position.
    pub size: Spanned<[f32; 2]>,
    /// Heights of black and white (image) or of the lowest and highest sample (noise); the
    /// base height of a formula.
    pub heights: Option<Spanned<[f32; 2]>>,
    pub amplitude: Option<Spanned<f32>>,
    pub width: Option<Spanned<f32>>,
    /// Samples per side for noise and formulas.
    pub resolution: Option<Spanned<u32>>,
    pub resilience: Option<Spanned<f32>>,
    pub friction: Option<Spanned<f32>>,
    #[serde(default)]
    pub kill: bool,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Cycles per metre of the first octave.
    pub frequency: Spanned<f32>,
    pub octaves: Option<Spanned<u32>>,
    pub gain: Option<Spanned<f32>>,
    #[serde(default)]
    pub seed: u64,
}

/// A triangle mesh from an OBJ or PLY file (or a built-in one), solid or two-sided.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct MeshFileSpec {
    pub file: Spanned<String>,
    /// Closed with an inside (the default), or a two-sided sheet.
    pub solid: Option<bool>,
    /// Collide with a signed-distance grid of this many cells along the longest side, baked
    /// from the (closed) mesh, instead of the triangles.
    pub sdf: Option<Spanned<u32>>,
    pub resilience: Option<Spanned<f32>>,
    pub friction: Option<Spanned<f32>>,
    #[serde(default)]
    pub kill: bool,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    #[serde(default)]
    pub point: V3,
    pub normal: Spanned<V3>,
    pub resilience: Option<Spanned<f32>>,
    pub friction: Option<Spanned<f32>>,
    #[serde(default)]
    pub kill: bool,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct SphereColliderSpec {
    #[serde(default)]
    pub center: V3,
    pub radius: Spanned<f32>,
    #[serde(default)]
    pub container: bool,
    pub resilience: Option<Spanned<f32>>,
    pub friction: Option<Spanned<f32>>,
    #[serde(default)]
    pub kill: bool,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct BoxColliderSpec {
    pub min: Spanned<V3>,
    pub max: V3,
    #[serde(default)]
    pub container: bool,
    pub resilience: Option<Spanned<f32>>,
    pub friction: Option<Spanned<f32>>,
    #[serde(default)]
    pub kill: bool,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct KillSpec {
    /// The emitters whose particles it kills (a layer); default all.
    pub emitters: Option<Spanned<Vec<Spanned<String>>>>,
    pub inside_box: Option<RegionBox>,
    pub outside_box: Option<RegionBox>,
    pub inside_sphere: Option<RegionSphere>,
    pub outside_sphere: Option<RegionSphere>,
    pub distance_from_source: Option<Spanned<f32>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RegionBox {
    pub min: Spanned<V3>,
    pub max: V3,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct RegionSphere {
    #[serde(default)]
    pub center: V3,
    pub radius: Spanned<f32>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// A CSV or PLY file (relative to the scene file) whose columns are named.
    pub file: Spanned<String>,
}
