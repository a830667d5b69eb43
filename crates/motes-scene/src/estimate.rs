//! How many particles a scene will have alive, estimated from its description without running
//! it: the expected births of every emitter (rate, bursts, attached instances, sub-emitter
//! firings), their survival by the lifetime distributions, the fires' samples and the particles
//! the scene starts with. `motes info` prints it; a test holds it within 2× of a run for every
//! built-in scene.
//!
//! Killing planes are counted for particles in free flight: an emitter's particles under a
//! uniform acceleration (gravity) die when their mean launch path reaches a killing plane, if
//! that comes before their lifetime ends. What it leaves out: kill rules, other killing
//! colliders and drags (particles that die early are counted alive to the end of their
//! lifetime), `max_alive` beyond capping the count, and collisions (a collision-triggered
//! sub-emitter is counted as firing once per parent, at its death or flight's end).

use crate::Scene;
use motes::{ColliderShape, Direction, Distribution, ParticleSystem, Shape, Trigger, Vec3};

/// The estimate over a time span.
#[derive(Clone, Debug, PartialEq)]
pub struct AliveEstimate {
    /// The most particles alive at once, and the time (seconds) it is reached.
    pub peak: f64,
    /// When the peak is reached, seconds.
    pub peak_time: f64,
    /// Particles alive at the end of the span.
    pub end: f64,
    /// Each source's own peak: `(name, particles)` for every emitter, fire and the particles
    /// present at the start.
    pub sources: Vec<(String, f64)>,
}

/// Most grid intervals over the span (births are gathered per interval).
const MAX_INTERVALS: usize = 1500;

/// The fraction of a fire's candidate samples its density D(x) accepts (it depends on the
/// profile's shape in its bounding box, the falloff and the margin: 0.65 with a falloff of
/// 0.03 m and a margin of 0.12 m, about 0.37 for the built-in `fire`'s 0.015 m and 0.08 m): each
/// flame gives about this many particles per candidate per step.
const FIRE_ACCEPTANCE: f64 = 0.6;

/// The probability that a lifetime drawn from `d` at emitter time `t` exceeds `age` seconds.
fn survival(d: &Distribution, t: f32, age: f64) -> f64 {
    match d {
        Distribution::Constant(v) => f64::from(u8::from(f64::from(*v) > age)),
        Distribution::Uniform { mean, range } => {
            let (m, r) = (f64::from(mean.eval(t)), f64::from(range.eval(t)).abs());
            if !m.is_finite() {
                return 1.0;
            }
            if r == 0.0 {
                return f64::from(u8::from(m > age));
            }
            ((m + r - age) / (2.0 * r)).clamp(0.0, 1.0)
        }
        Distribution::Normal { mean, deviation } => {
            let (m, s) = (f64::from(mean.eval(t)), f64::from(deviation.eval(t)).abs());
            if !m.is_finite() {
                return 1.0;
            }
            if s == 0.0 {
                return f64::from(u8::from(m > age));
            }
            0.5 * erfc((age - m) / (s * std::f64::consts::SQRT_2))
        }
    }
}

/// The complementary error function (Numerical Recipes' erfcc, relative error below 1.2e-7).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98 + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// The mean launch velocity of emitter `e`'s particles at emitter time 0, m/s, in the world:
/// the speed's mean along the direction (a shape's normals averaged where they have a
/// preferred way: up for points, disks and cones, the rings' mean for the fountain nozzle;
/// none for spheres, boxes, lines and circles, whose normals cancel).
fn launch_velocity(e: &motes::Emitter) -> Vec3 {
    let pose = e.transform.pose(0.0);
    let local = match e.direction {
        Direction::Axis(a) => a.normalize_or_zero(),
        Direction::Normal => match e.shape {
            Shape::Point | Shape::Disk { .. } | Shape::Cone { .. } => Vec3::Y,
            Shape::Fountain { steps, step_angle, .. } => {
                let k = steps.max(1);
                Vec3::Y * (1..=k).map(|i| (i as f32 * step_angle).cos()).sum::<f32>() / k as f32
            }
            _ => Vec3::ZERO,
        },
    };
    pose.rotation * local * e.speed.mean(0.0)
}

/// Seconds until a particle of emitter `e` (tag `tag`) launched from its origin at its mean
/// velocity reaches a killing plane in its scope, under the uniform accelerations in its scope;
/// infinite if none is reached.
fn flight_time(sys: &ParticleSystem, e: &motes::Emitter, tag: u32) -> f64 {
    if e.attach.is_some() {
        return f64::INFINITY;
    }
    let g: Vec3 = sys
        .forces
        .iter()
        .filter(|f| f.scope.contains(tag) && f.start.is_none() && f.end.is_none() && f.carrier.is_none())
        .map(|f| f.kind.uniform_acceleration())
        .sum();
    let x0 = e.transform.pose(0.0).translation;
    let v0 = launch_velocity(e);
    let mut best = f64::INFINITY;
    for c in sys.colliders.iter().filter(|c| c.kill && c.scope.contains(tag)) {
        let ColliderShape::Plane { point, normal } = c.shape else { continue };
        let n = normal.normalize_or_zero();
        // h(t) = h0 + u t + a t²/2 falls to 0.
        let (h0, u, a) = (f64::from((x0 - point).dot(n)), f64::from(v0.dot(n)), f64::from(g.dot(n)));
        if h0 < 0.0 {
            continue;
        }
        let t = if a.abs() < 1e-12 {
            if u < 0.0 { -h0 / u } else { f64::INFINITY }
        } else {
            let disc = u * u - 2.0 * a * h0;
            if disc < 0.0 {
                f64::INFINITY
            } else {
                // The first positive root of (a/2) t² + u t + h0 = 0.
                let r = [(-u - disc.sqrt()) / a, (-u + disc.sqrt()) / a];
                r.into_iter().filter(|t| *t > 0.0).fold(f64::INFINITY, f64::min)
            }
        };
        best = best.min(t);
    }
    best
}

/// Emitter order such that every emitter comes after the emitters it depends on (its attach
/// parent, the parents of the sub-emitters that fire it); emitters in a cycle come last, in
/// index order.
fn order(sys: &ParticleSystem) -> Vec<usize> {
    let n = sys.emitters.len();
    let deps = |e: usize| -> Vec<usize> {
        let mut d: Vec<usize> = sys.emitters[e].attach.map(|p| p as usize).into_iter().collect();
        d.extend(sys.sub_emitters.iter().filter(|s| s.child as usize == e).map(|s| s.parent as usize));
        d.retain(|&p| p < n && p != e);
        d
    };
    let mut done = vec![false; n];
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        for e in 0..n {
            if !done[e] && deps(e).iter().all(|&p| done[p]) {
                done[e] = true;
                out.push(e);
            }
        }
    }
    out.extend((0..n).filter(|&e| !done[e]));
    out
}

/// The particles alive over the first `span` seconds of `scene`, estimated.
#[must_use]
pub fn alive(scene: &Scene, span: f64) -> AliveEstimate {
    let sys = &scene.system;
    let step = scene.step_length().max(1e-9);
    let span = span.max(step);
    let n = ((span / step).ceil() as usize).clamp(1, MAX_INTERVALS);
    let h = span / n as f64;
    // Births in interval j happen at (j + ½)h; alive counts are taken at the end of each interval.
    let at = |j: usize| (j as f64 + 0.5) * h;
    let ends: Vec<f64> = (0..n).map(|m| (m + 1) as f64 * h).collect();
    let ne = sys.emitters.len();
    let mut births: Vec<Vec<f64>> = vec![Vec::new(); ne];
    let mut alive: Vec<Vec<f64>> = vec![Vec::new(); ne];
    let mut deaths: Vec<Vec<f64>> = vec![Vec::new(); ne];
    for e in order(sys) {
        let em = &sys.emitters[e];
        // Expected births of one instance of the emitter per interval (its rate and bursts).
        let mut own = vec![0.0f64; n];
        for (j, b) in own.iter_mut().enumerate() {
            let tau = at(j) - f64::from(em.start);
            if tau >= 0.0 && em.duration.is_none_or(|d| tau < f64::from(d)) {
                *b += f64::from(em.rate.eval(tau as f32).max(0.0)) * h;
                // Births per metre of the keyed path travelled in the interval.
                if em.per_metre > 0.0 {
                    let path = &em.transform.translation;
                    let moved = path.arc_length((tau + h) as f32) - path.arc_length(tau as f32);
                    *b += f64::from(em.per_metre) * moved;
                }
            }
        }
        for burst in &em.bursts {
            let interval = f64::from(burst.interval.max(1e-6));
            let cycles = if burst.cycles == 0 { u64::MAX } else { u64::from(burst.cycles) };
            let mut k = 0u64;
            while k < cycles {
                let t = f64::from(em.start) + f64::from(burst.time) + k as f64 * interval;
                if t >= span {
                    break;
                }
                if t >= 0.0 {
                    own[((t / h) as usize).min(n - 1)] += f64::from(burst.count);
                }
                k += 1;
            }
        }
        let mut b = match em.attach {
            // One instance per living parent.
            Some(p) if (p as usize) < ne && !alive[p as usize].is_empty() => {
                let parents = &alive[p as usize];
                (0..n).map(|j| own[j] * if j == 0 { 0.0 } else { parents[j - 1] }).collect()
            }
            Some(_) => vec![0.0; n],
            None => own,
        };
        for s in sys.sub_emitters.iter().filter(|s| s.child as usize == e) {
            let p = s.parent as usize;
            if p >= ne || births[p].is_empty() {
                continue;
            }
            let per = f64::from(s.count) * f64::from(s.probability.clamp(0.0, 1.0));
            for j in 0..n {
                b[j] += per
                    * match s.trigger {
                        Trigger::Birth => births[p][j],
                        // Born at the end of the step of the death (or hit).
                        Trigger::Death | Trigger::Collision => {
                            if j == 0 {
                                0.0
                            } else {
                                deaths[p][j - 1]
                            }
                        }
                        Trigger::Periodic { interval } => {
                            if j == 0 {
                                0.0
                            } else {
                                alive[p][j - 1] * h / f64::from(interval.max(1e-6))
                            }
                        }
                    };
            }
        }
        // Survival: alive at each interval's end, and deaths per interval (of age, or at the
        // end of the flight to a killing plane).
        let flight = flight_time(sys, em, e as u32);
        let mut a = vec![0.0f64; n];
        let mut d = vec![0.0f64; n];
        for (j, &bj) in b.iter().enumerate() {
            if bj == 0.0 {
                continue;
            }
            let t_emit = (at(j) - f64::from(em.start)).max(0.0) as f32;
            let mut before = 1.0;
            for m in j..n {
                let age = ends[m] - at(j);
                let s = if age >= flight { 0.0 } else { survival(&em.lifetime, t_emit, age) };
                a[m] += bj * s;
                d[m] += bj * (before - s);
                before = s;
                if s == 0.0 {
                    break;
                }
            }
        }
        if let Some(max) = em.max_alive {
            a.iter_mut().for_each(|x| *x = x.min(max as f64));
        }
        births[e] = b;
        alive[e] = a;
        deaths[e] = d;
    }
    // Fires: every step, each flame and each broken piece gives about samples × acceptance
    // particles, alive for that step. Flames grow from nothing at one spine point per
    // spawn_interval; a piece breaks away at `break_rate` once the flame is taller than its
    // height (counted as one more flame while its spine is full).
    let fires: Vec<Vec<f64>> = sys
        .fires
        .iter()
        .map(|f| {
            let per_flame = f64::from(f.samples) * FIRE_ACCEPTANCE;
            let grow = f64::from(f.spawn_interval.max(1e-6)) * 2.0;
            ends.iter()
                .map(|&t| {
                    let flames = f64::from(f.flames) * (t / grow).min(1.0);
                    if t < grow / 2.0 { 0.0 } else { flames * per_flame }
                })
                .collect()
        })
        .collect();
    // The particles the scene starts with (the initial state, lattices, disks, ropes).
    let p = sys.particles();
    let start: Vec<f64> = ends
        .iter()
        .map(|&t| {
            p.births().iter().zip(p.lifetimes()).filter(|&(b, l)| f64::from(*l) > t - f64::from(*b)).count() as f64
        })
        .collect();
    let cap = sys.settings.capacity as f64;
    let total: Vec<f64> = (0..n)
        .map(|m| {
            let e: f64 = alive.iter().map(|a| a.get(m).copied().unwrap_or(0.0)).sum();
            let f: f64 = fires.iter().map(|a| a[m]).sum();
            (e + f + start[m]).min(cap)
        })
        .collect();
    let (mut peak, mut peak_time) = (start.first().copied().unwrap_or(0.0).min(cap), 0.0);
    for (m, &x) in total.iter().enumerate() {
        if x > peak {
            (peak, peak_time) = (x, ends[m]);
        }
    }
    let top = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let mut sources: Vec<(String, f64)> =
        sys.emitters.iter().zip(&alive).map(|(e, a)| (format!("emitter \"{}\"", e.name), top(a))).collect();
    sources.extend(fires.iter().enumerate().map(|(k, f)| (format!("fire {}", k + 1), top(f))));
    if !p.is_empty() {
        sources.push(("particles at the start".into(), p.len() as f64));
    }
    AliveEstimate { peak, peak_time, end: total.last().copied().unwrap_or(0.0), sources }
}
