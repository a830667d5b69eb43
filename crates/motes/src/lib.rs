//! # motes — the simulation core
//!
//! Particles in columns, emitters with shapes and stochastic birth processes, forces as data,
//! a choice of integrators, continuous collisions, and one step that reads like the main loop
//! of a particle system. No I/O, no rendering: scene files, renderers and tools build on this.
//!
//! ## A fountain in twenty lines
//!
//! ```
//! use motes::prelude::*;
//!
//! let mut sys = ParticleSystem::new(Settings { dt: 1.0 / 240.0, seed: 7, ..Default::default() });
//! sys.emitters.push(Emitter {
//!     shape: Shape::Cone { angle: 12f32.to_radians() },
//!     rate: 900.0.into(),                          // particles per second, Poisson per step
//!     speed: Distribution::uniform(6.0, 1.0),      // m/s, mean ± range
//!     lifetime: Distribution::uniform(2.4, 0.3),   // seconds
//!     ..Default::default()
//! });
//! sys.forces.push(ForceKind::Gravity(Vec3::new(0.0, -9.81, 0.0)).into());
//! sys.colliders.push(Collider {
//!     resilience: 0.3,
//!     friction: 0.2,
//!     ..Collider::new(ColliderShape::Plane { point: Vec3::ZERO, normal: Vec3::Y })
//! });
//! for _ in 0..240 {
//!     let stats = sys.step().expect("a fountain does not blow up");
//!     assert!(stats.alive <= sys.settings.capacity);
//! }
//! // No drop is below the ground, and the events say who bounced where.
//! assert!(sys.particles().positions().iter().all(|p| p.y >= 0.0));
//! println!("{} alive, {} collisions in the last step", sys.particles().len(), sys.events().collisions.len());
//! ```
//!
//! ## Where things are
//!
//! - [`Particles`]: the struct-of-arrays store. Ids ([`ParticleId`]) last; indices do not.
//! - [`Emitter`]: shape ([`Shape`]), transform, direction and spread, initial [`Distribution`]s,
//!   rate and [`Burst`]s. Each emitter draws from its own seeded stream.
//! - [`Force`] / [`ForceKind`]: gravity, drag in three forms, Lorentz, attractors, springs to an
//!   anchor, curl noise, the vortex, flow fields and the spiral.
//! - [`Integrator`]: Euler, midpoint, Heun, RK4, symplectic Euler and velocity Verlet, all over
//!   the [`OdeSystem`] solver interface.
//! - [`Collider`]: planes, spheres and boxes, solid or containers, with friction and resilience.
//! - [`ParticleSystem::step`]: the main loop, in `step.rs`. Events land in [`Events`].
//!
//! Same scene and seed, same bits: tiles have a fixed size, emitters and kills run in a fixed
//! order, and no sum depends on the thread count.

#![warn(missing_docs)]

pub mod animate;
pub mod attractor;
pub mod bounds;
mod carry_over;
pub mod chain;
mod collide;
pub mod collider;
pub mod color;
pub mod curl_noise;
pub mod curve;
pub mod diagnostics;
pub mod distribution;
pub mod drag;
pub mod emitter;
pub mod events;
pub mod expr;
pub mod expr_force;
pub mod fire;
pub mod flow;
pub mod force;
pub mod formulas;
pub mod gust;
pub mod height_field;
pub mod integrator;
pub mod interaction;
mod kernels;
pub mod kill;
pub mod lorentz;
pub mod mesh_source;
pub mod network;
pub mod outline;
pub mod over_life;
pub mod particles;
pub mod profile;
pub mod radial;
pub mod rng;
pub mod scalability;
pub mod scope;
pub mod sdf;
pub mod sdf_grid;
pub mod shape;
pub mod snapshot;
pub mod speed_limit;
pub mod spiral;
mod staged;
mod step;
pub mod sub_emitter;
pub mod surface;
pub mod system;
mod tile;
pub mod transform;
pub mod tri_mesh;
pub mod trigger;
pub mod vortex;

pub use attractor::{AnchorSpring, PointAttractor};
pub use bounds::{Aabb, Bounds, Frustum};
pub use collider::{Collider, ColliderShape, EmitterFrame, Hit, Motion, Penalty};
pub use curl_noise::CurlNoise;
pub use curve::{Curve, Ease, Key};
pub use diagnostics::Diagnostics;
pub use distribution::{ColorDistribution, Distribution};
pub use drag::{LinearDrag, QuadraticDrag, StokesDrag};
pub use emitter::{Burst, Direction, Emitter, EmitterState, Space};
pub use events::{BirthEvent, CollisionEvent, DeathCause, DeathEvent, Events};
pub use expr::{ExprError, Program};
pub use expr_force::{ExprForce, Meaning};
pub use fire::{FireSource, FireState, Flame, Piece, Spine, SpineMotion};
pub use flow::{Field, FlowField};
pub use force::{Force, ForceClass, ForceKind, ForceLaw};
pub use formulas::{Attribute, Formula, Formulas};
pub use glam::{DVec3, Quat, Vec2, Vec3, Vec4};
pub use gust::Gust;
pub use height_field::{HeightField, HeightFormula};
pub use integrator::{Integrator, OdeSystem, Scratch, StepSize};
pub use interaction::{Interaction, SubStep};
pub use kernels::simd_level;
pub use kill::{KillRule, KillWhen, Region};
pub use lorentz::Lorentz;
pub use mesh_source::MeshSource;
pub use network::Network;
pub use outline::{Outline, OutlineError};
pub use over_life::OverLife;
pub use particles::{NewParticle, ParticleId, Particles};
pub use radial::RadialAcceleration;
pub use scalability::{Lod, Simulate};
pub use scope::Scope;
pub use sdf::Primitive;
pub use sdf_grid::SdfGrid;
pub use shape::Shape;
pub use snapshot::SnapshotError;
pub use speed_limit::SpeedLimit;
pub use spiral::Spiral;
pub use sub_emitter::{SubEmitter, Trigger};
pub use surface::Surface;
pub use system::{BlowUp, ParticleSystem, Precision, Settings, StepStats};
pub use transform::{AnimatedTransform, Pose};
pub use tri_mesh::{MeshError, TriMesh};
pub use vortex::{Falloff, Vortex};

/// Everything a scene needs, in one import.
pub mod prelude {
    pub use crate::{
        AnchorSpring, AnimatedTransform, Burst, Collider, ColliderShape, ColorDistribution, CurlNoise, Curve,
        Direction, Distribution, Emitter, Falloff, Field, FlowField, Force, ForceKind, Gust, Integrator, KillRule,
        KillWhen, LinearDrag, Lorentz, NewParticle, OdeSystem, OverLife, ParticleSystem, PointAttractor, Precision,
        QuadraticDrag, Quat, RadialAcceleration, Region, Scope, Scratch, Settings, Shape, SpeedLimit, Spiral,
        StokesDrag, SubEmitter, Trigger, Vec3, Vec4, Vortex,
    };
}
