//! Emitters: particle sources with a shape, a transform, random initial attributes and a
//! stochastic birth process.
//!
//! An [`Emitter`] is plain configuration. Its running state (random stream, alive count) lives
//! in [`EmitterState`], owned by the system, so the same description can be cloned, edited and
//! saved without carrying a half-used generator along.

use crate::curve::Curve;
use crate::distribution::{ColorDistribution, Distribution};
use crate::particles::{NewParticle, Particles};
use crate::rng::Stream;
use crate::shape::Shape;
use crate::transform::AnimatedTransform;
use glam::Vec3;

/// Which way newborn particles leave the emitter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Direction {
    /// Along the shape's normal at the birth point (see [`Shape`]).
    #[default]
    Normal,
    /// Along a fixed axis in the emitter's local frame (normalised when used).
    Axis(Vec3),
}

/// Where an emitter's particles live once born.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Space {
    /// In the world: they stay where they were born as the emitter moves on (smoke left
    /// behind).
    #[default]
    World,
    /// In the emitter's frame: they move and turn with it (its translation and rotation; its
    /// scale is not applied to living particles), their velocities relative to it (a jet
    /// engine's flame on a moving plane). Forces act on them in the world unless a force is
    /// given the emitter's frame ([`crate::Force::frame`]).
    Local,
}

/// A burst: `count` particles at once at emitter time `time`, repeated every `interval`
/// seconds for `cycles` times in all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Burst {
    /// Emitter time of the first burst, seconds. Default 0.
    pub time: f32,
    /// Particles per burst. Default 10.
    pub count: u32,
    /// Seconds between repeats. Default 1.
    pub interval: f32,
    /// Number of bursts; 0 repeats forever. Default 1.
    pub cycles: u32,
}

impl Default for Burst {
    fn default() -> Self {
        Burst { time: 0.0, count: 10, interval: 1.0, cycles: 1 }
    }
}

impl Burst {
    /// How many of this burst's firings fall in emitter time `[t0, t1)`, and the first one's
    /// index.
    fn firings(&self, t0: f32, t1: f32) -> std::ops::Range<u64> {
        if t1 <= self.time {
            return 0..0;
        }
        let interval = self.interval.max(1e-6) as f64;
        let rel0 = (t0 - self.time) as f64 / interval;
        let rel1 = (t1 - self.time) as f64 / interval;
        let first = rel0.max(0.0).ceil() as u64;
        let mut end = if rel1 == rel1.ceil() { rel1 as u64 } else { rel1.ceil() as u64 };
        if self.cycles > 0 {
            end = end.min(self.cycles as u64);
        }
        first..end.max(first)
    }
}

/// A particle source.
#[derive(Clone, Debug, PartialEq)]
pub struct Emitter {
    /// A name for messages and tools. Default "emitter".
    pub name: String,
    /// Where particles are born, in the local frame. Default [`Shape::Point`].
    pub shape: Shape,
    /// The local frame over emitter time. Default identity.
    pub transform: AnimatedTransform,
    /// Direction of the initial velocity. Default [`Direction::Normal`].
    pub direction: Direction,
    /// Half-angle in radians of the cone of directions about `direction`. Default 0.
    pub spread: f32,
    /// Initial speed in m/s. Default 1.
    pub speed: Distribution,
    /// Lifetime in seconds. Default 2.
    pub lifetime: Distribution,
    /// Mass in kg (draws are clamped to at least 1e-9). Default 1.
    pub mass: Distribution,
    /// Diameter in metres (clamped to at least 0). Default 0.05.
    pub size: Distribution,
    /// Initial rotation in radians. Default 0.
    pub rotation: Distribution,
    /// Spin in rad/s. Default 0.
    pub spin: Distribution,
    /// Initial colour. Default opaque white.
    pub color: ColorDistribution,
    /// Birth rate in particles per second over emitter time; births per step are Poisson.
    /// Default 0.
    pub rate: Curve<f32>,
    /// Births per metre the emitter's keyed position travels, on top of the rate: one exactly
    /// every 1/`per_metre` metres of its path, at the instant it gets there, so a moving torch
    /// leaves an evenly spaced trail whatever its speed. Default 0 (none).
    pub per_metre: f32,
    /// Bursts on top of the rate. Default none.
    pub bursts: Vec<Burst>,
    /// Most particles of this emitter alive at once; `None` is unlimited. Default `None`.
    pub max_alive: Option<usize>,
    /// Fraction of the emitter's own velocity that newborns inherit. Default 0.
    pub inherit_velocity: f32,
    /// Simulation time (seconds) at which emitter time 0 falls. Default 0.
    pub start: f32,
    /// Seconds of emitter time during which it emits; `None` is forever. Default `None`.
    pub duration: Option<f32>,
    /// Colour, alpha and size over the life of this emitter's particles. Default none.
    pub over_life: crate::over_life::OverLife,
    /// World or local simulation space. Default [`Space::World`].
    pub space: Space,
    /// How its bounds are found, for culling. Default computed from its particles.
    pub bounds: crate::bounds::Bounds,
    /// Whether it is simulated out of view ([`crate::scalability`]). Default always.
    pub simulate: crate::scalability::Simulate,
    /// Level of detail by distance from the view ([`crate::scalability`]). Default none.
    pub lod: Option<crate::scalability::Lod>,
    /// Under a particle budget, higher priorities emit first ([`crate::Settings::budget`]).
    /// Default 0.
    pub priority: i32,
    /// Attributes written as formulas, at birth and after every step
    /// ([`crate::formulas`]). Default none.
    pub formulas: crate::formulas::Formulas,
    /// A hierarchical system (Sims's Particle Dreams): with `Some(k)` the emitter runs once per
    /// living particle of emitter `k`, its transform taken in that particle's frame (origin at
    /// the particle, +Y along its velocity), and its particles keep following that frame as the
    /// parent moves and turns, their own velocities relative to it. Default `None`.
    pub attach: Option<u32>,
}

/// The frame of a parent particle that an attached emitter works in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Frame {
    /// Origin, metres.
    pub origin: Vec3,
    /// Orientation (+Y to the parent's heading).
    pub rotation: glam::Quat,
    /// The parent's velocity, m/s.
    pub velocity: Vec3,
    /// The parent's id.
    pub parent: u64,
}

impl Frame {
    /// The frame of a particle at `origin` moving at `velocity` (+Y along the velocity; the
    /// identity while it is at rest).
    pub(crate) fn of(origin: Vec3, velocity: Vec3, parent: u64) -> Self {
        let heading = velocity.normalize_or(Vec3::Y);
        Frame { origin, rotation: glam::Quat::from_rotation_arc(Vec3::Y, heading), velocity, parent }
    }
}

impl Default for Emitter {
    fn default() -> Self {
        Emitter {
            name: "emitter".into(),
            shape: Shape::Point,
            transform: AnimatedTransform::default(),
            direction: Direction::Normal,
            spread: 0.0,
            speed: Distribution::Constant(1.0),
            lifetime: Distribution::Constant(2.0),
            mass: Distribution::Constant(1.0),
            size: Distribution::Constant(0.05),
            rotation: Distribution::Constant(0.0),
            spin: Distribution::Constant(0.0),
            color: ColorDistribution::default(),
            rate: Curve::Constant(0.0),
            per_metre: 0.0,
            bursts: Vec::new(),
            max_alive: None,
            inherit_velocity: 0.0,
            start: 0.0,
            duration: None,
            over_life: crate::over_life::OverLife::default(),
            formulas: crate::formulas::Formulas::default(),
            space: Space::World,
            bounds: crate::bounds::Bounds::Computed,
            simulate: crate::scalability::Simulate::Always,
            lod: None,
            priority: 0,
            attach: None,
        }
    }
}

/// The running state of one emitter.
#[derive(Clone, Debug)]
pub struct EmitterState {
    /// The emitter's own random stream.
    pub rng: Stream,
    /// Particles of this emitter alive now.
    pub alive: usize,
    /// Particles emitted so far.
    pub emitted: u64,
    /// Births refused because the system was full.
    pub dropped: u64,
    /// Scratch: birth offsets within the current step (kept to avoid allocating per step).
    offsets: Vec<f32>,
}

impl EmitterState {
    /// The state of emitter number `index` in a scene seeded with `seed`.
    #[must_use]
    pub fn new(seed: u64, index: usize) -> Self {
        EmitterState::restored(Stream::new(seed, index as u64), 0, 0, 0)
    }

    /// A state from its saved parts (see `snapshot.rs`).
    #[must_use]
    pub fn restored(rng: Stream, alive: usize, emitted: u64, dropped: u64) -> Self {
        EmitterState { rng, alive, emitted, dropped, offsets: Vec::new() }
    }
}

/// One step's worth of emission for one emitter.
pub(crate) struct EmitStep<'a> {
    /// Simulation time at the start of the step, seconds.
    pub t0: f32,
    /// Simulation time at the end of the step, seconds (the next step's `t0`, bit for bit).
    pub t1: f32,
    /// The emitter's index, used as the particles' tag.
    pub tag: u32,
    /// Remaining time in the step per newborn, pushed in birth order.
    pub remaining: &'a mut Vec<f32>,
    /// Newborn ids and their emitter, in birth order.
    pub births: &'a mut Vec<crate::events::BirthEvent>,
    /// Births the scene's budget still allows (`usize::MAX` without one).
    pub budget: usize,
    /// The share of the rate kept and the factor on newborn sizes (level of detail).
    pub detail: (f32, f32),
}

impl Emitter {
    /// The expected number of births in emitter time `[a, b)` from the rate alone (midpoint rule).
    fn expected_births(&self, a: f32, b: f32) -> f64 {
        if b <= a {
            return 0.0;
        }
        let r = self.rate.eval(0.5 * (a + b)).max(0.0);
        r as f64 * (b - a) as f64
    }

    /// How many births it may ask for in the step `[t0, t1)` at rate share `detail`, for the
    /// budget to make room: the rate's Poisson count four standard deviations up (so a draw
    /// above it is rarer than one in 30,000) and its bursts' counts.
    pub(crate) fn demand(&self, t0: f32, t1: f32, detail: f32) -> usize {
        let Some((a, b)) = self.active(t0, t1) else { return 0 };
        let mean = self.expected_births(a, b) * f64::from(detail);
        let rate = if mean > 0.0 { (mean + 4.0 * mean.sqrt() + 1.0).ceil() as usize } else { 0 };
        let bursts = self.bursts.iter().fold(0u64, |sum, burst| {
            let f = burst.firings(a, b);
            sum.saturating_add((f.end - f.start).saturating_mul(u64::from(burst.count)))
        });
        let per_metre = if self.per_metre > 0.0 {
            let path = &self.transform.translation;
            let metres = (path.arc_length(b) - path.arc_length(a)).max(0.0);
            (f64::from(self.per_metre) * metres).ceil() as usize
        } else {
            0
        };
        rate.saturating_add(bursts as usize).saturating_add(per_metre)
    }

    /// The emitter-time interval of the step that falls in the emitter's active window.
    fn active(&self, t0: f32, t1: f32) -> Option<(f32, f32)> {
        let a = (t0 - self.start).max(0.0);
        let mut b = t1 - self.start;
        if let Some(d) = self.duration {
            b = b.min(d);
        }
        (b > a).then_some((a, b))
    }

    /// Emits this step's particles into `particles`.
    pub(crate) fn emit(
        &self,
        state: &mut EmitterState,
        particles: &mut Particles,
        step: EmitStep<'_>,
        frame: Option<Frame>,
    ) {
        let Some((a, b)) = self.active(step.t0, step.t1) else { return };
        let rng = &mut state.rng;
        let mut offsets = std::mem::take(&mut state.offsets);
        offsets.clear();
        // Births wait while the emitter has max_alive particles, and cannot pass the store's
        // capacity: at most `room` are made, whatever the rate or the burst count (the others
        // are counted as dropped at once, so a rate of 1e12 costs no more than one of `room`).
        let alive_room = self.max_alive.map_or(usize::MAX, |m| m.saturating_sub(state.alive));
        let room = alive_room.min(particles.room()).min(step.budget);
        // Rate: a Poisson count, birth times uniform over the active part of the step.
        let n = rng.poisson(self.expected_births(a, b) * f64::from(step.detail.0));
        let mut asked = n;
        if n <= 4 * room as u64 + 1024 {
            for _ in 0..n {
                offsets.push(a + (b - a) * rng.unit());
            }
        } else {
            // Far more births than room: only the earliest `room` of the n uniform birth times
            // can be made, and they are drawn directly, in order (the k-th order statistic
            // follows from the (k−1)-th: the least of n − k uniforms above it), O(room).
            let mut u = 0.0f64;
            for k in 0..room as u64 {
                let v = rng.unit() as f64;
                // 1 − (1 − v)^(1/m), without cancellation for m up to u64::MAX.
                u += (1.0 - u) * -f64::exp_m1(f64::ln_1p(-v) / (n - k) as f64);
                offsets.push(a + (b - a) * u as f32);
            }
        }
        // Distance: births at every 1/ρ metres of the path in [a, b), found from the path's
        // length (no state to carry, so a resumed run places them the same).
        if self.per_metre > 0.0 && frame.is_none() {
            let path = &self.transform.translation;
            let rho = self.per_metre as f64;
            let (k0, k1) = ((rho * path.arc_length(a)).floor() as u64, (rho * path.arc_length(b)).floor() as u64);
            let count = k1.saturating_sub(k0);
            asked = asked.saturating_add(count);
            for k in (k0.saturating_add(1)..=k1).take(room.saturating_add(1)) {
                // Level of detail keeps the k-th birth with a chance of its share, by a hash
                // of k: the same births whatever the steps.
                if step.detail.0 < 1.0 && crate::rng::hash_unit(k, 0x10D) >= step.detail.0 {
                    continue;
                }
                if let Some(tau) = path.time_at_length(k as f64 / rho) {
                    offsets.push(tau.clamp(a, b));
                }
            }
        }
        for burst in &self.bursts {
            for k in burst.firings(a, b) {
                let tb = burst.time + k as f32 * burst.interval;
                // Level of detail: the burst's share, rounded.
                let count = if step.detail.0 < 1.0 {
                    (f64::from(burst.count) * f64::from(step.detail.0)).round() as usize
                } else {
                    burst.count as usize
                };
                asked = asked.saturating_add(count as u64);
                offsets.extend(std::iter::repeat_n(tb, count.min(room)));
            }
        }
        offsets.sort_by(f32::total_cmp);
        offsets.truncate(room);
        // Births past max_alive wait (they are not made); those the full store refuses count.
        let wanted = asked.min(alive_room as u64);
        state.dropped = state.dropped.saturating_add(wanted.saturating_sub(offsets.len() as u64));
        for &tau in &offsets {
            let mut p = self.sample_particle_in(tau, step.tag, frame.as_ref(), rng);
            if step.detail.1 != 1.0 {
                p.size *= step.detail.1;
            }
            let birth = self.start + tau;
            match particles.push(NewParticle { birth, ..p }) {
                Some(id) => {
                    if let Some(f) = &frame {
                        particles.set_parent(particles.len() - 1, f.parent);
                    }
                    state.alive += 1;
                    state.emitted += 1;
                    // max/min, not clamp: a non-finite step (reported as a blow-up later) must not panic here.
                    step.remaining.push((step.t1 - birth).min(step.t1 - step.t0).max(0.0));
                    step.births.push(crate::events::BirthEvent {
                        id,
                        emitter: step.tag,
                        position: p.position,
                        velocity: p.velocity,
                        color: p.color,
                    });
                }
                None => state.dropped += 1,
            }
        }
        state.offsets = offsets;
    }

    /// One newborn at emitter time `tau`, its birth time left to the caller.
    /// A newborn at emitter time `tau`; with `at`, the emitter's origin is moved there (a
    /// sub-emitter fired by another particle) and its own motion is not inherited.
    pub(crate) fn sample_particle_at(&self, tau: f32, tag: u32, at: Option<Vec3>, rng: &mut Stream) -> NewParticle {
        let frame =
            at.map(|origin| Frame { origin, rotation: glam::Quat::IDENTITY, velocity: Vec3::ZERO, parent: u64::MAX });
        self.sample_particle_in(tau, tag, frame.as_ref(), rng)
    }

    /// A newborn at emitter time `tau`, the emitter's transform taken inside `frame` if given.
    fn sample_particle_in(&self, tau: f32, tag: u32, frame: Option<&Frame>, rng: &mut Stream) -> NewParticle {
        let mut pose = self.transform.pose(tau);
        if let Some(f) = frame {
            pose.translation = f.origin + f.rotation * pose.translation;
            pose.rotation = f.rotation * pose.rotation;
            // Velocities of attached systems are relative to the parent's frame.
            pose.velocity = Vec3::ZERO;
        }
        let (local, normal, tint) = self.shape.sample_tinted(tau, rng);
        let axis = match self.direction {
            Direction::Normal => normal,
            Direction::Axis(a) => a.normalize_or(Vec3::Y),
        };
        let dir = rng.cone(pose.direction(axis), self.spread);
        let speed = self.speed.sample(tau, rng);
        NewParticle {
            position: pose.point(local),
            velocity: dir * speed + pose.velocity * self.inherit_velocity,
            mass: self.mass.sample(tau, rng).max(1e-9),
            birth: 0.0,
            lifetime: self.lifetime.sample(tau, rng),
            // Drawn here, in field order, so the streams stay as they were.
            color: {
                let c = self.color.sample(tau, rng);
                tint.map_or(c, |t| t * c)
            },
            size: self.size.sample(tau, rng).max(0.0),
            rotation: self.rotation.sample(tau, rng),
            spin: self.spin.sample(tau, rng),
            tag,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn burst_firings_cover_half_open_steps() {
        let b = Burst { time: 0.0, count: 5, interval: 0.5, cycles: 3 };
        let dt = 0.1f32;
        let fired: u64 = (0..40).map(|i| b.firings(i as f32 * dt, (i + 1) as f32 * dt).count() as u64).sum();
        assert_eq!(fired, 3);
        let forever = Burst { cycles: 0, ..b };
        assert_eq!(forever.firings(0.0, 2.0), 0..4);
    }
}
