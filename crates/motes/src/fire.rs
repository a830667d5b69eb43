//! Lamorlette and Foster's fire model (lecture 000), the parts that are not ordinary particles:
//! a flame's spine (its control points are particles) joined by a uniform cubic B-spline, a
//! generalised cylinder profile around it, and the fire particles that sample the space near the
//! profile with the density D(x) = 1/(1 + |x − x′|) by rejection, each with brightness
//! E = k·D/n. The spine particles themselves move by x ← x + w + b(T) + d(T) ([`advance_spine`]).

use crate::curve::Curve;
use crate::rng::Stream;
use glam::{Vec3, Vec4};

/// A point of the uniform cubic B-spline through control points `p` at parameter `s` in [0, 1]
/// (the end points are repeated so the curve starts and ends at them).
#[must_use]
pub fn bspline(p: &[Vec3], s: f32) -> Vec3 {
    match p.len() {
        0 => Vec3::ZERO,
        1 => p[0],
        n => {
            let segments = (n - 1) as f32;
            let x = s.clamp(0.0, 1.0) * segments;
            let i = (x.floor() as usize).min(n - 2);
            let t = x - i as f32;
            let at = |k: isize| p[(i as isize + k).clamp(0, n as isize - 1) as usize];
            let (p0, p1, p2, p3) = (at(-1), at(0), at(1), at(2));
            let (t2, t3) = (t * t, t * t * t);
            let b0 = (1.0 - t).powi(3) / 6.0;
            let b1 = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
            let b2 = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
            let b3 = t3 / 6.0;
            p0 * b0 + p1 * b1 + p2 * b2 + p3 * b3
        }
    }
}

/// The profile of a flame: a generalised cylinder of radius `radius(s)` around the spine.
#[derive(Clone, Debug, PartialEq)]
pub struct Flame {
    /// Spine control points, base first, metres.
    pub spine: Vec<Vec3>,
    /// Radius over the spine parameter s in [0, 1], metres. Default tapering 0.3 → 0.
    pub radius: Curve<f32>,
    /// The length that counts as one unit of distance in D, metres. Default 1.
    pub unit: f32,
}

/// A fire particle: where, its density D and brightness E = k·D/n.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FireSample {
    /// Position, metres.
    pub position: Vec3,
    /// D(x) = 1/(1 + distance to the profile surface).
    pub density: f32,
    /// E = k·D/n.
    pub brightness: f32,
    /// Spine parameter of the nearest profile point, 0 at the base and 1 at the tip.
    pub s: f32,
    /// The lecture's temperature T = age: the age of the spine there, seconds (interpolated
    /// between its particles); 0 from [`Flame::sample`], which has no spine particles.
    pub age: f32,
}

impl Flame {
    /// A flame around `spine` with the default tapering profile.
    #[must_use]
    pub fn new(spine: Vec<Vec3>) -> Self {
        Flame { spine, radius: Curve::keys([(0.0, 0.3), (0.3, 0.25), (1.0, 0.0)]), unit: 1.0 }
    }

    /// Distance from `x` to the profile surface (0 on or inside it), found against the spine
    /// sampled at `samples` points: |x − c(s*)| − r(s*) for the nearest spine point c(s*).
    #[must_use]
    pub fn distance_to_surface(&self, x: Vec3, samples: usize) -> f32 {
        let mut profile = Vec::new();
        self.profile(samples, 1.0, &mut profile);
        nearest(&profile, x).0
    }

    /// The density of lecture 000, D(x) = 1/(1 + |x − x′|), distance in units of `unit`.
    #[must_use]
    pub fn density(&self, x: Vec3) -> f32 {
        1.0 / (1.0 + self.distance_to_surface(x, PROFILE_SAMPLES) / self.unit)
    }

    /// The spine sampled at `samples + 1` evenly spaced parameters: (point, radius × `scale`).
    pub fn profile(&self, samples: usize, scale: f32, out: &mut Vec<(Vec3, f32)>) {
        out.clear();
        let samples = samples.max(1);
        out.extend((0..=samples).map(|k| {
            let s = k as f32 / samples as f32;
            (bspline(&self.spine, s), self.radius.eval(s) * scale)
        }));
    }

    /// Samples fire particles: `n` candidates uniform in the flame's bounding box grown by
    /// `margin` metres, each kept when D(x) > a uniform random number, with brightness k·D/n.
    pub fn sample(&self, n: usize, margin: f32, k: f32, rng: &mut Stream, out: &mut Vec<FireSample>) {
        let mut profile = Vec::new();
        self.profile(PROFILE_SAMPLES, 1.0, &mut profile);
        let how = Sampling { n, margin, k, unit: self.unit };
        sample_profile(&profile, &how, rng, |_| true, out);
    }
}

/// Spine samples used for distances to a flame's profile.
const PROFILE_SAMPLES: usize = 48;

/// Distance from `x` to a sampled profile's surface (0 inside) and the spine parameter s of the
/// nearest sample.
fn nearest(profile: &[(Vec3, f32)], x: Vec3) -> (f32, f32) {
    let mut best = (f32::INFINITY, 0usize);
    for (k, (c, _)) in profile.iter().enumerate() {
        let d = (x - *c).length_squared();
        if d < best.0 {
            best = (d, k);
        }
    }
    let s = best.1 as f32 / (profile.len().max(2) - 1) as f32;
    ((best.0.sqrt() - profile.get(best.1).map_or(0.0, |p| p.1)).max(0.0), s)
}

/// How to sample a flame: `n` candidates, the margin around the profile (metres), the factor k
/// of E = k·D/n, and the unit of distance in D (metres).
struct Sampling {
    n: usize,
    margin: f32,
    k: f32,
    unit: f32,
}

/// The rejection sampler over a sampled profile: candidates uniform in its bounding box grown
/// by `margin`, kept when `keep(x)` and D(x) exceeds a uniform random number.
fn sample_profile(
    profile: &[(Vec3, f32)],
    how: &Sampling,
    rng: &mut Stream,
    keep: impl Fn(Vec3) -> bool,
    out: &mut Vec<FireSample>,
) {
    let &Sampling { n, margin, k, unit } = how;
    if profile.is_empty() {
        return;
    }
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for &(c, r) in profile {
        lo = lo.min(c - Vec3::splat(r));
        hi = hi.max(c + Vec3::splat(r));
    }
    let (lo, hi) = (lo - Vec3::splat(margin), hi + Vec3::splat(margin));
    for _ in 0..n {
        let x = lo + (hi - lo) * Vec3::new(rng.unit(), rng.unit(), rng.unit());
        let (dist, s) = nearest(profile, x);
        let d = 1.0 / (1.0 + dist / unit);
        if d > rng.unit() && keep(x) {
            out.push(FireSample { position: x, density: d, brightness: k * d / n as f32, s, age: 0.0 });
        }
    }
}

/// How spine particles move: x ← x + (w + b(T))·Δt + d(T), temperature T = age (lecture 000,
/// with the per-frame displacements written as rates so that the motion does not depend on Δt).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpineMotion {
    /// Wind w, m/s. Default zero.
    pub wind: Vec3,
    /// Buoyancy b at T = 0, m/s upwards; it falls off as e^(−T/cooling). Default 1.2.
    pub buoyancy: f32,
    /// Seconds over which the buoyancy of a cooling particle falls by e. Default 1.
    pub cooling: f32,
    /// Diffusion d: a random walk of this many m/√s at T = 0, growing as √(1 + T). Default 0.15.
    pub diffusion: f32,
}

impl Default for SpineMotion {
    fn default() -> Self {
        SpineMotion { wind: Vec3::ZERO, buoyancy: 1.2, cooling: 1.0, diffusion: 0.15 }
    }
}

/// Moves spine particles by `dt` seconds: `pos[i] += (w + b(T_i))·dt + d(T_i)` with
/// `T_i = ages[i]` and d a uniform random step of scale `diffusion·√(dt·(1 + T))` on each axis.
pub fn advance_spine(m: &SpineMotion, pos: &mut [Vec3], ages: &[f32], dt: f32, rng: &mut Stream) {
    for (x, &t) in pos.iter_mut().zip(ages) {
        *x += spine_displacement(m, t, dt, rng);
    }
}

fn spine_displacement(m: &SpineMotion, age: f32, dt: f32, rng: &mut Stream) -> Vec3 {
    let b = Vec3::Y * (m.buoyancy * (-age / m.cooling.max(1e-6)).exp());
    let d = Vec3::new(rng.signed(), rng.signed(), rng.signed()) * (m.diffusion * (dt * (1.0 + age)).sqrt());
    (m.wind + b) * dt + d
}

/// The lifespan after the top of a flame breaks away above its height H: α³ seconds with α
/// uniform in [0, 1] (lecture 000).
pub fn breakaway_lifespan(rng: &mut Stream) -> f32 {
    let a = rng.unit();
    a * a * a
}

/// A fire: flames standing on a base, each a spine of particles joined by a B-spline, sampled
/// into fire particles every step (Lamorlette and Foster, lecture 000).
///
/// Each flame's base spawns a spine particle every `spawn_interval` seconds until it holds
/// `spine_points`; spine particles move by [`SpineMotion`] and die after `spine_lifetime`. When
/// a flame's top is higher than `height` above the base, at a random moment (rate
/// `break_rate`) the part above `height` breaks away and lives α³ more seconds, shrinking. Every
/// step the flames and the broken pieces are sampled with [`Flame`]'s density by rejection:
/// those samples are the fire's particles (tag [`FireSource::tag`]), alive for one step, coloured
/// by `color` at their spine parameter with alpha E = k·D/n, or `smoke_color` above
/// `smoke_height`. Samples inside a solid collider are discarded.
#[derive(Clone, Debug, PartialEq)]
pub struct FireSource {
    /// Centre of the base, metres. Default origin.
    pub position: Vec3,
    /// Flames on the base. Default 5.
    pub flames: u32,
    /// Radius of the disk (in the xz plane) the flames stand on, metres. Default 0.25.
    pub spread: f32,
    /// Most spine particles per flame. Default 10.
    pub spine_points: u32,
    /// Seconds between spine particles of one flame. Default 0.06.
    pub spawn_interval: f32,
    /// Lifetime of a spine particle, seconds. Default 1.2.
    pub spine_lifetime: f32,
    /// How spine particles move.
    pub motion: SpineMotion,
    /// Height H above the base above which tops break away, metres. Default 0.8.
    pub height: f32,
    /// Rate of break-aways of a flame taller than H, per second. Default 4.
    pub break_rate: f32,
    /// Profile radius over the spine parameter s (0 base, 1 tip), metres. Default 0.18 → 0.
    pub radius: Curve<f32>,
    /// Candidates n per flame per step. Default 1500.
    pub samples: u32,
    /// Candidates are drawn in the flame's bounding box grown by this much, metres. Default 0.3.
    pub margin: f32,
    /// One unit of distance in D(x) = 1/(1 + |x − x′|), metres: how fast the glow falls off
    /// outside the profile. Default 0.03.
    pub falloff: f32,
    /// The animator's factor k in E = k·D/n; a particle's alpha is min(E, 1). Default 600.
    pub brightness: f32,
    /// Basis colour over the spine parameter (the "reference photo" of the lecture), linear
    /// RGBA. Default white-yellow at the base through orange to deep red.
    pub color: Curve<Vec4>,
    /// Height above the base from which samples are smoke, metres. Default 1.3.
    pub smoke_height: f32,
    /// Smoke colour, linear RGBA (alpha multiplies E). Default dark grey.
    pub smoke_color: Vec4,
    /// Fire particle size, metres. Default 0.06.
    pub size: f32,
}

impl Default for FireSource {
    fn default() -> Self {
        FireSource {
            position: Vec3::ZERO,
            flames: 5,
            spread: 0.25,
            spine_points: 10,
            spawn_interval: 0.06,
            spine_lifetime: 1.2,
            motion: SpineMotion::default(),
            height: 0.8,
            break_rate: 4.0,
            radius: Curve::keys([(0.0, 0.12), (0.25, 0.18), (1.0, 0.0)]),
            samples: 1500,
            margin: 0.3,
            falloff: 0.03,
            brightness: 600.0,
            color: Curve::keys([
                (0.0, Vec4::new(1.0, 0.9, 0.6, 1.0)),
                (0.35, Vec4::new(1.0, 0.55, 0.1, 1.0)),
                (1.0, Vec4::new(0.6, 0.08, 0.02, 1.0)),
            ]),
            smoke_height: 1.3,
            smoke_color: Vec4::new(0.12, 0.12, 0.12, 0.6),
            size: 0.06,
        }
    }
}

impl FireSource {
    /// The tag of the particles of fire number `index`: counted down from `u32::MAX − 1`, clear
    /// of every emitter's tag and of [`crate::particles::NO_EMITTER`] (particles added by hand).
    #[must_use]
    pub fn tag(index: usize) -> u32 {
        u32::MAX - 1 - index as u32
    }

    /// Whether `tag` belongs to the particles of one of `count` fires.
    #[must_use]
    pub fn is_fire_tag(tag: u32, count: usize) -> bool {
        count > 0 && tag != u32::MAX && tag >= u32::MAX - count as u32
    }
}

/// One flame's spine: particles oldest (top) first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Spine {
    /// Spine particle positions, metres, the oldest (the top) first.
    pub points: Vec<Vec3>,
    /// Their birth times, seconds.
    pub births: Vec<f32>,
}

/// A flame's top after it broke away.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// Its spine particles.
    pub spine: Spine,
    /// When it broke away, seconds.
    pub broke_at: f32,
    /// Its lifespan α³, seconds.
    pub lifespan: f32,
    /// Where it began on its flame's spine, as a spine parameter (its own parameter 0 maps
    /// there, 1 to the tip): its colours continue the flame's.
    pub s0: f32,
}

/// The running state of one fire.
#[derive(Clone, Debug)]
pub struct FireState {
    /// Each flame's base, metres, and spine.
    pub flames: Vec<(Vec3, Spine)>,
    /// Broken-away tops still alive.
    pub pieces: Vec<Piece>,
    /// When each flame spawns its next spine particle, seconds.
    pub(crate) next_spawn: Vec<f32>,
    pub(crate) rng: Stream,
}

impl FireState {
    /// The state at time 0: flame bases spread on the disk, no spine particles yet.
    #[must_use]
    pub fn new(source: &FireSource, seed: u64, index: usize) -> Self {
        let mut rng = Stream::new(seed, FIRE_STREAM + index as u64);
        let n = source.flames as usize;
        let flames = (0..n)
            .map(|k| {
                // Evenly around the disk with a random radius, so the fire has no gaps.
                let a = std::f32::consts::TAU * (k as f32 + 0.5 * rng.unit()) / n.max(1) as f32;
                let r = source.spread * rng.unit().sqrt();
                (source.position + Vec3::new(r * a.cos(), 0.0, r * a.sin()), Spine::default())
            })
            .collect();
        let next_spawn = (0..n).map(|_| rng.unit() * source.spawn_interval).collect();
        FireState { flames, pieces: Vec::new(), next_spawn, rng }
    }

    /// Advances spines and pieces from `t0` to `t1`: motion, deaths, spawns and break-aways.
    pub(crate) fn advance(&mut self, src: &FireSource, t0: f32, t1: f32) {
        let dt = t1 - t0;
        let rng = &mut self.rng;
        for ((base, spine), next) in self.flames.iter_mut().zip(&mut self.next_spawn) {
            move_spine(&src.motion, spine, t0, dt, rng);
            // The oldest particles die first: they are at the front.
            let dead = spine.births.iter().take_while(|&&b| t1 - b >= src.spine_lifetime).count();
            spine.points.drain(..dead);
            spine.births.drain(..dead);
            // At most a flame's worth of spawns per step; the clock then skips ahead (an f32 clock
            // late in a long run might not advance by a tiny interval at all).
            let interval = src.spawn_interval.max(1e-4);
            let mut spawned = 0;
            while *next <= t1 && spawned <= src.spine_points {
                if spine.points.len() < src.spine_points as usize {
                    spine.points.push(*base);
                    spine.births.push(*next);
                }
                *next += interval;
                spawned += 1;
            }
            if *next <= t1 {
                *next = t1 + interval;
            }
            let top = spine.points.first().map_or(0.0, |p| p.y - base.y);
            if top > src.height && rng.unit() < 1.0 - (-src.break_rate * dt).exp() {
                let len = spine.points.len();
                let k = spine.points.iter().take_while(|p| p.y - base.y > src.height).count().max(1);
                let piece =
                    Spine { points: spine.points.drain(..k).collect(), births: spine.births.drain(..k).collect() };
                let s0 = if len > 1 { (len - k) as f32 / (len - 1) as f32 } else { 0.0 };
                self.pieces.push(Piece { spine: piece, broke_at: t1, lifespan: breakaway_lifespan(rng), s0 });
            }
        }
        self.pieces.retain(|p| t1 < p.broke_at + p.lifespan);
        for p in &mut self.pieces {
            move_spine(&src.motion, &mut p.spine, t0, dt, rng);
        }
    }
}

/// Stream index of fire `0`'s random numbers (emitters and sub-emitters use lower ones).
const FIRE_STREAM: u64 = 0xF1_0000;

fn move_spine(m: &SpineMotion, spine: &mut Spine, t0: f32, dt: f32, rng: &mut Stream) {
    for (x, &b) in spine.points.iter_mut().zip(&spine.births) {
        *x += spine_displacement(m, (t0 - b).max(0.0), dt, rng);
    }
}

/// The birth time of a spine (particles oldest first, the tip) at parameter `s` of its curve
/// from the base (0) to the tip (1), linear between its particles.
fn spine_birth_at(births: &[f32], s: f32) -> f32 {
    let n = births.len();
    if n < 2 {
        return births.first().copied().unwrap_or(0.0);
    }
    // From the base: births[n − 1] is the base, births[0] the tip.
    let f = s.clamp(0.0, 1.0) * (n - 1) as f32;
    let k = (f as usize).min(n - 2);
    let (a, b) = (births[n - 1 - k], births[n - 2 - k]);
    a + (b - a) * (f - k as f32)
}

/// Scratch of the sampling stage, kept between steps.
#[derive(Clone, Debug, Default)]
pub(crate) struct FireScratch {
    spine: Vec<Vec3>,
    profile: Vec<(Vec3, f32)>,
    samples: Vec<FireSample>,
    doomed: Vec<usize>,
}

impl crate::system::ParticleSystem {
    /// Stage: remove the previous step's fire particles (no death events: they are a sampling
    /// of the flames, not particles with a life).
    pub(crate) fn clear_fire_particles(&mut self) {
        let n = self.fires.len();
        if n == 0 {
            return;
        }
        let tags = self.state.particles.tags();
        let doomed = &mut self.scratch.fire_scratch.doomed;
        doomed.clear();
        doomed.extend((0..tags.len()).rev().filter(|&i| FireSource::is_fire_tag(tags[i], n)));
        self.state.particles.swap_remove_many(doomed.iter().copied());
    }

    /// Stage: advance every fire's spines from `t0` to `t1` and, when `sample`, sample the flames
    /// into fire particles born at `t1`.
    pub(crate) fn burn_fires(&mut self, t0: f32, t1: f32, sample: bool) {
        while self.state.fire_states.len() < self.fires.len() {
            let i = self.state.fire_states.len();
            self.state.fire_states.push(FireState::new(&self.fires[i], self.settings.seed, i));
        }
        let mut scratch = std::mem::take(&mut self.scratch.fire_scratch);
        // Fire particles die at the next step's start (cleared, not killed by age): their births
        // and lifetimes must not pull the age scan's bound forward.
        let earliest_death = self.state.particles.earliest_death();
        for (i, (src, state)) in self.fires.iter().zip(&mut self.state.fire_states).enumerate() {
            state.advance(src, t0, t1);
            if !sample {
                continue;
            }
            let colliders = &self.colliders;
            let outside = |x: Vec3| colliders.iter().all(|c| c.shape.signed_distance(x) >= 0.0);
            scratch.samples.clear();
            let flames = state.flames.iter().map(|(_, s)| (s, 1.0, 0.0));
            let pieces =
                state.pieces.iter().map(|p| (&p.spine, (p.broke_at + p.lifespan - t1) / p.lifespan.max(1e-6), p.s0));
            for (spine, scale, s0) in flames.chain(pieces) {
                if spine.points.is_empty() {
                    continue;
                }
                scratch.spine.clear();
                scratch.spine.extend(spine.points.iter().rev());
                let flame =
                    Flame { spine: std::mem::take(&mut scratch.spine), radius: src.radius.clone(), unit: src.falloff };
                flame.profile(PROFILE_SAMPLES, scale.clamp(0.0, 1.0), &mut scratch.profile);
                scratch.spine = flame.spine;
                let n = src.samples as usize;
                let how = Sampling { n, margin: src.margin, k: src.brightness, unit: src.falloff };
                let first = scratch.samples.len();
                sample_profile(&scratch.profile, &how, &mut state.rng, outside, &mut scratch.samples);
                for f in &mut scratch.samples[first..] {
                    f.age = t1 - spine_birth_at(&spine.births, f.s);
                    f.s = s0 + (1.0 - s0) * f.s;
                }
            }
            for f in &scratch.samples {
                // Born as old as the spine where they are, living as long as a spine particle:
                // their normalised age is the temperature a volume renders.
                let age = f.age.max(0.0).min(src.spine_lifetime);
                let e = f.brightness.min(1.0);
                let smoke = f.position.y - src.position.y > src.smoke_height;
                let c = if smoke { src.smoke_color } else { src.color.eval(f.s) };
                let color = Vec4::new(c.x, c.y, c.z, c.w * e);
                let p = crate::particles::NewParticle {
                    position: f.position,
                    lifetime: src.spine_lifetime,
                    birth: t1 - age,
                    color,
                    size: src.size,
                    tag: FireSource::tag(i),
                    ..Default::default()
                };
                if self.state.particles.push(p).is_none() {
                    break;
                }
            }
        }
        self.scratch.fire_scratch = scratch;
        self.state.particles.set_earliest_death(earliest_death);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bspline_starts_and_ends_near_its_ends_and_stays_on_a_line() {
        let p: Vec<Vec3> = (0..6).map(|k| Vec3::new(0.0, k as f32, 0.0)).collect();
        for k in 0..=20 {
            let c = bspline(&p, k as f32 / 20.0);
            assert!(c.x.abs() < 1e-6 && c.z.abs() < 1e-6 && (0.0..=5.0).contains(&c.y));
        }
        assert!((bspline(&p, 0.0) - p[0]).length() < 0.2);
        assert!((bspline(&p, 1.0) - p[5]).length() < 0.2);
    }

    /// Sampled densities follow D: among candidates at distance d from the profile, the fraction
    /// kept is 1/(1 + d), within three standard errors, in every distance bin.
    #[test]
    fn sampled_densities_follow_d() {
        let spine: Vec<Vec3> = (0..6).map(|k| Vec3::new(0.1 * (k as f32).sin(), 0.3 * k as f32, 0.0)).collect();
        let flame = Flame::new(spine);
        let mut rng = Stream::new(3, 3);
        let bins = 6;
        let (mut tried, mut kept) = (vec![0usize; bins], vec![0usize; bins]);
        for _ in 0..40_000 {
            let x = Vec3::new(rng.signed() * 2.0, rng.unit() * 2.5 - 0.5, rng.signed() * 2.0);
            let dist = flame.distance_to_surface(x, 48);
            let b = ((dist / 0.25) as usize).min(bins - 1);
            if b == bins - 1 {
                continue;
            }
            tried[b] += 1;
            if 1.0 / (1.0 + dist) > rng.unit() {
                kept[b] += 1;
            }
        }
        for b in 1..bins - 1 {
            // The bin [b, b+1)·0.25 m: D from 1/(1 + 0.25 b) down to 1/(1 + 0.25 (b + 1)).
            let (d_hi, d_lo) = (1.0 / (1.0 + 0.25 * b as f64), 1.0 / (1.0 + 0.25 * (b + 1) as f64));
            let frac = kept[b] as f64 / tried[b] as f64;
            let se = (0.25 / tried[b] as f64).sqrt();
            assert!(
                frac <= d_hi + 3.0 * se && frac >= d_lo - 3.0 * se,
                "bin {b}: kept {frac:.3}, D in [{d_lo:.3}, {d_hi:.3}]"
            );
        }
        // And the sampler itself keeps candidates by the same rule, brightness k·D/n.
        let mut out = Vec::new();
        flame.sample(5000, 0.5, 100.0, &mut rng, &mut out);
        assert!(!out.is_empty());
        for s in &out {
            assert!((s.density - flame.density(s.position)).abs() < 1e-6);
            assert!((s.brightness - 100.0 * s.density / 5000.0).abs() < 1e-6);
        }
    }

    #[test]
    fn spine_rises_with_buoyancy_and_drifts_with_the_wind() {
        let m = SpineMotion { wind: Vec3::new(0.1, 0.0, 0.0), buoyancy: 0.5, cooling: 1.0, diffusion: 0.0 };
        let mut pos = vec![Vec3::ZERO; 2];
        let mut rng = Stream::new(1, 1);
        advance_spine(&m, &mut pos, &[0.0, 1.0], 0.1, &mut rng);
        assert!((pos[0] - Vec3::new(0.01, 0.05, 0.0)).length() < 1e-6);
        assert!((pos[1].y - 0.05 * (-1.0f32).exp()).abs() < 1e-6, "a cooler particle rises slower");
        let l = breakaway_lifespan(&mut rng);
        assert!((0.0..=1.0).contains(&l));
    }
}
