//! The hot loops over whole columns, compiled for the wide vector units the CPU has.
//!
//! The default x86-64 target has only SSE2; these loops are compiled a second and third time
//! with AVX2 and AVX-512 enabled, and the widest the CPU supports is picked once at run time
//! (`is_x86_feature_detected!`). The loops do the same IEEE operations in the same order on every
//! path (Rust never fuses a multiply and an add on its own, and sums use fixed lanes), so the
//! choice changes speed, not bits. Setting the environment variable `MOTES_NO_SIMD` (to
//! anything) before the first step forces the portable loop, for comparing paths.

#![allow(clippy::needless_range_loop)] // Index loops over fixed lanes are how these vectorise.

use crate::events::DeathCause;
use glam::Vec3;
use std::sync::atomic::{AtomicU8, Ordering};

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
#[repr(u8)]
enum Isa {
    Baseline = 1,
    Avx2 = 2,
    Avx512 = 3,
}

static ISA: AtomicU8 = AtomicU8::new(0);

fn isa() -> Isa {
    match ISA.load(Ordering::Relaxed) {
        1 => Isa::Baseline,
        2 => Isa::Avx2,
        3 => Isa::Avx512,
        _ => {
            let found = detect();
            ISA.store(found as u8, Ordering::Relaxed);
            found
        }
    }
}

fn detect() -> Isa {
    if std::env::var_os("MOTES_NO_SIMD").is_some() {
        return Isa::Baseline;
    }
    #[cfg(target_arch = "x86_64")]
    {
        if is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512vl") {
            return Isa::Avx512;
        }
        if is_x86_feature_detected!("avx2") {
            return Isa::Avx2;
        }
    }
    Isa::Baseline
}

/// The name of the instruction set the kernels run with ("avx512", "avx2" or "baseline").
#[must_use]
pub fn simd_level() -> &'static str {
    match isa() {
        Isa::Avx512 => "avx512",
        Isa::Avx2 => "avx2",
        Isa::Baseline => "baseline",
    }
}

/// Defines a public function that runs `$body` compiled for the best ISA available.
macro_rules! dispatched {
    ($(#[$doc:meta])* fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? => $body:ident) => {
        $(#[$doc])*
        pub(crate) fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f,avx512vl,avx2,avx,sse4.2")]
                fn wide512($($arg: $ty),*) $(-> $ret)? { $body($($arg),*) }
                #[target_feature(enable = "avx2,avx,sse4.2")]
                fn wide256($($arg: $ty),*) $(-> $ret)? { $body($($arg),*) }
                match isa() {
                    // SAFETY: the CPU supports the features these were compiled for.
                    Isa::Avx512 => return unsafe { wide512($($arg),*) },
                    Isa::Avx2 => return unsafe { wide256($($arg),*) },
                    Isa::Baseline => {}
                }
            }
            $body($($arg),*)
        }
    };
}

fn flat(v: &[Vec3]) -> &[f32] {
    // SAFETY: Vec3 is #[repr(C)] with three f32 fields and no padding.
    unsafe { std::slice::from_raw_parts(v.as_ptr().cast::<f32>(), v.len() * 3) }
}

fn flat_mut(v: &mut [Vec3]) -> &mut [f32] {
    // SAFETY: as for `flat`.
    unsafe { std::slice::from_raw_parts_mut(v.as_mut_ptr().cast::<f32>(), v.len() * 3) }
}

/// A 3-periodic pattern of one vector over 16 particles (48 floats).
fn pattern(v: Vec3) -> [f32; 48] {
    std::array::from_fn(|i| v[i % 3])
}

dispatched! {
    /// Symplectic Euler under uniform acceleration only: v += a·h, then x += v·h.
    fn uniform_symplectic(pos: &mut [Vec3], vel: &mut [Vec3], ah: Vec3, h: f32) => uniform_symplectic_body
}

#[inline(always)]
fn uniform_symplectic_body(pos: &mut [Vec3], vel: &mut [Vec3], ah: Vec3, h: f32) {
    let p = flat_mut(pos);
    let v = flat_mut(vel);
    if ah == Vec3::ZERO {
        // Free flight: velocities do not change, so do not write them back.
        for (pp, vv) in p.iter_mut().zip(v.iter()) {
            *pp += *vv * h;
        }
        return;
    }
    let a = pattern(ah);
    let mut pc = p.chunks_exact_mut(48);
    let mut vc = v.chunks_exact_mut(48);
    for (pp, vv) in (&mut pc).zip(&mut vc) {
        for k in 0..48 {
            let nv = vv[k] + a[k];
            vv[k] = nv;
            pp[k] += nv * h;
        }
    }
    for (k, (pp, vv)) in pc.into_remainder().iter_mut().zip(vc.into_remainder()).enumerate() {
        let nv = *vv + a[k];
        *vv = nv;
        *pp += nv * h;
    }
}

dispatched! {
    /// Symplectic Euler with accumulated forces: v += (f/m + a)·h, then x += v·h.
    fn forced_symplectic(pos: &mut [Vec3], vel: &mut [Vec3], force: &[Vec3], mass: &[f32], a: Vec3, h: f32) => forced_symplectic_body
}

#[inline(always)]
fn forced_symplectic_body(pos: &mut [Vec3], vel: &mut [Vec3], force: &[Vec3], mass: &[f32], a: Vec3, h: f32) {
    for (((x, v), f), m) in pos.iter_mut().zip(vel.iter_mut()).zip(force).zip(mass) {
        let dvh = (*f / *m + a) * h;
        let nv = *v + dvh;
        *v = nv;
        *x += nv * h;
    }
}

dispatched! {
    /// Clear forces, add linear drag −b·v, then `forced_symplectic`, in one pass.
    fn drag_symplectic(pos: &mut [Vec3], vel: &mut [Vec3], force: &mut [Vec3], mass: &[f32], b: f32, a: Vec3, h: f32) => drag_symplectic_body
}

#[inline(always)]
fn drag_symplectic_body(pos: &mut [Vec3], vel: &mut [Vec3], force: &mut [Vec3], mass: &[f32], b: f32, a: Vec3, h: f32) {
    for (((x, v), f), m) in pos.iter_mut().zip(vel.iter_mut()).zip(force.iter_mut()).zip(mass) {
        // The same operations as clear_forces, LinearDrag::apply and forced_symplectic.
        let acc = Vec3::ZERO - *v * b;
        *f = acc;
        let dvh = (acc / *m + a) * h;
        let nv = *v + dvh;
        *v = nv;
        *x += nv * h;
    }
}

dispatched! {
    /// Linear drag −b·v added into the accumulators.
    fn linear_drag(vel: &[Vec3], force: &mut [Vec3], b: f32) => linear_drag_body
}

#[inline(always)]
fn linear_drag_body(vel: &[Vec3], force: &mut [Vec3], b: f32) {
    let v = flat(vel);
    let f = flat_mut(force);
    for (f, v) in f.iter_mut().zip(v) {
        *f -= *v * b;
    }
}

dispatched! {
    /// Marks (sets to 1) the particles whose position is not inside the box `[min, max]`.
    fn flag_outside_box(pos: &[Vec3], min: Vec3, max: Vec3, flags: &mut [u8]) => flag_outside_box_body
}

#[inline(always)]
fn flag_outside_box_body(pos: &[Vec3], min: Vec3, max: Vec3, flags: &mut [u8]) {
    for (f, p) in flags.iter_mut().zip(pos) {
        let out = (p.x < min.x) | (p.x > max.x) | (p.y < min.y) | (p.y > max.y) | (p.z < min.z) | (p.z > max.z);
        *f |= out as u8;
    }
}

dispatched! {
    /// Marks the particles on the solid side of the plane through `point` with normal `n`.
    fn flag_behind_plane(pos: &[Vec3], point: Vec3, n: Vec3, flags: &mut [u8]) => flag_behind_plane_body
}

#[inline(always)]
fn flag_behind_plane_body(pos: &[Vec3], point: Vec3, n: Vec3, flags: &mut [u8]) {
    for (f, p) in flags.iter_mut().zip(pos) {
        let d = (p.x - point.x) * n.x + (p.y - point.y) * n.y + (p.z - point.z) * n.z;
        *f |= (d < 0.0) as u8;
    }
}

dispatched! {
    /// Marks the particles whose segment `prev → pos` crosses into the plane faster than the
    /// resting-contact speed `rest` (the impacts that are events).
    fn flag_plane_impacts(prev: &[Vec3], pos: &[Vec3], vel: &[Vec3], point: Vec3, n: Vec3, rest: f32, flags: &mut [u8]) => flag_plane_impacts_body
}

#[inline(always)]
fn flag_plane_impacts_body(
    prev: &[Vec3],
    pos: &[Vec3],
    vel: &[Vec3],
    point: Vec3,
    n: Vec3,
    rest: f32,
    flags: &mut [u8],
) {
    let dot = |u: Vec3| u.x * n.x + u.y * n.y + u.z * n.z;
    for (((f, p0), p1), v) in flags.iter_mut().zip(prev).zip(pos).zip(vel) {
        let crosses = (dot(*p0 - point) >= 0.0) & (dot(*p1 - point) < 0.0);
        *f = (crosses & (-dot(*v) > rest)) as u8;
    }
}

dispatched! {
    /// True if any position is not finite or any velocity component exceeds `limit` in
    /// magnitude (or is NaN).
    fn unhealthy(pos: &[Vec3], vel: &[Vec3], limit: f32) -> bool => unhealthy_body
}

#[inline(always)]
fn unhealthy_body(pos: &[Vec3], vel: &[Vec3], limit: f32) -> bool {
    // OR-reductions are associative, so these vectorise; NaN fails both comparisons.
    #[allow(clippy::eq_op)] // x − x is 0 exactly for finite x, NaN otherwise.
    let bad_pos = flat(pos).iter().fold(false, |b, &x| b | (x - x != 0.0));
    let bad_vel = flat(vel).iter().fold(false, |b, &v| b | (v.abs() > limit) | v.is_nan());
    bad_pos | bad_vel
}

dispatched! {
    /// Pushes `(index, Age)` for every particle with `t1 − birth > lifetime`, in index order,
    /// and returns the earliest `birth + lifetime` among the others.
    fn age_scan(births: &[f32], lives: &[f32], t1: f32, dead: &mut Vec<(usize, DeathCause)>) -> f32 => age_scan_body
}

#[inline(always)]
fn age_scan_body(births: &[f32], lives: &[f32], t1: f32, dead: &mut Vec<(usize, DeathCause)>) -> f32 {
    const W: usize = 16;
    let mut soonest = [f32::INFINITY; W];
    let mut note = |soonest: &mut [f32; W], base: usize, b: &[f32], l: &[f32]| {
        // Branch-free first: most runs hold no death.
        let mut any = [false; W];
        for k in 0..W {
            any[k] = t1 - b[k] > l[k];
            let d = b[k] + l[k];
            soonest[k] = if d < soonest[k] { d } else { soonest[k] };
        }
        if any.iter().any(|&a| a) {
            for k in 0..W {
                if any[k] {
                    dead.push((base + k, DeathCause::Age));
                }
            }
        }
    };
    let n = births.len().min(lives.len());
    let full = n - n % W;
    for base in (0..full).step_by(W) {
        note(&mut soonest, base, &births[base..base + W], &lives[base..base + W]);
    }
    // The tail, padded with immortals.
    let (mut b, mut l) = ([0.0f32; W], [f32::INFINITY; W]);
    b[..n - full].copy_from_slice(&births[full..n]);
    l[..n - full].copy_from_slice(&lives[full..n]);
    note(&mut soonest, full, &b, &l);
    // The dead are in `soonest` too, which only makes it a lower bound: good enough, and the
    // next scan tightens it.
    soonest.iter().fold(f32::INFINITY, |a, &b| if b < a { b } else { a })
}

/// The response of one plane, for every particle of a tile at once (see `collider.rs` for the
/// model): ε is the resilience, `keep` = 1 − μ, `rest` the resting-contact speed.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PlaneResponse {
    pub point: Vec3,
    pub normal: Vec3,
    pub resilience: f32,
    /// Coulomb's friction coefficient μ.
    pub friction: f32,
    pub rest: f32,
}

/// Coulomb friction at an impact that changes the normal velocity by `dvn` (m/s, ≥ 0; the
/// normal impulse over the mass): the factor that scales the tangential velocity `vt`, so that
/// the tangential impulse is at most μ times the normal one, 1 − μ·Δv_N/|v_T| (0 once it stops
/// the particle: static friction holds it).
#[inline(always)]
pub(crate) fn coulomb_keep(mu: f32, dvn: f32, vt: Vec3) -> f32 {
    let speed = vt.length();
    if speed > 0.0 { (1.0 - mu * dvn / speed).max(0.0) } else { 1.0 }
}

dispatched! {
    /// Continuous collision with a single plane along each segment `prev → pos`, in place and
    /// branch-free: time of impact, v' = k·v_T − ε·v_N (v_N = 0 in resting contact) with
    /// Coulomb's k = max(0, 1 − μ·(1 + ε)|v_N|/|v_T|), the rest of the segment reflected the
    /// same way, and points that end behind the plane put back on it. Particles that do not
    /// touch the plane are left alone.
    fn plane_response(prev: &[Vec3], pos: &mut [Vec3], vel: &mut [Vec3], r: PlaneResponse) => plane_response_body
}

#[inline(always)]
fn plane_response_body(prev: &[Vec3], pos: &mut [Vec3], vel: &mut [Vec3], r: PlaneResponse) {
    for ((p0, p1), v) in prev.iter().zip(pos.iter_mut()).zip(vel.iter_mut()) {
        plane_response_one(*p0, p1, v, &r);
    }
}

/// The plane response of one particle (the vector loop's body, for particles taken one by one).
#[inline(always)]
pub(crate) fn plane_response_one(p0: Vec3, p1: &mut Vec3, v: &mut Vec3, r: &PlaneResponse) {
    let (a, n) = (r.point, r.normal);
    let dot = |u: Vec3| u.x * n.x + u.y * n.y + u.z * n.z;
    let (x1, v0) = (*p1, *v);
    let d0 = dot(p0 - a);
    let d1 = dot(x1 - a);
    let hit = (d0 >= 0.0) & (d1 < 0.0);
    let s = (d0 / (d0 - d1)).clamp(0.0, 1.0);
    let q = p0 + (x1 - p0) * s;
    let vn = dot(v0);
    let contact = -vn <= r.rest;
    let bounce = if contact { 0.0 } else { r.resilience };
    let vt = v0 - n * vn;
    let keep = coulomb_keep(r.friction, (-vn).max(0.0) * (1.0 + bounce), vt);
    let v_hit = if vn < 0.0 { vt * keep - n * (vn * bounce) } else { v0 };
    let rem = x1 - q;
    let rn = dot(rem);
    let end = q + (rem - n * rn) * keep - n * (rn.min(0.0) * bounce);
    // Whether it hit or started behind the plane, a point that ends behind it goes back on it.
    let x2 = if hit { end } else { x1 };
    let v2 = if hit { v_hit } else { v0 };
    let de = dot(x2 - a);
    let x3 = if de < 0.0 { x2 - n * de } else { x2 };
    let vn2 = dot(v2);
    let v3 = if de < 0.0 && vn2 < 0.0 { v2 - n * vn2 } else { v2 };
    let de3 = dot(x3 - a);
    let nudge = f32::EPSILON * x3.abs().max_element().max(1.0);
    *p1 = if de3 < 0.0 { x3 + n * (nudge - de3) } else { x3 };
    *v = v3;
}

/// The response of an axis-aligned box container without friction: each axis independently,
/// which is exact when μ = 0 (a bounce changes only the velocity normal to the wall hit).
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoxResponse {
    pub min: Vec3,
    pub max: Vec3,
    pub resilience: f32,
    pub rest: f32,
}

dispatched! {
    /// Reflects every coordinate that ended beyond a wall of the box back inside it, with the
    /// remaining travel and the velocity scaled by −ε, or stops it on the wall in resting
    /// contact; then clamps to the box.
    fn box_container_response(pos: &mut [Vec3], vel: &mut [Vec3], r: BoxResponse) => box_container_response_body
}

#[inline(always)]
fn box_container_response_body(pos: &mut [Vec3], vel: &mut [Vec3], r: BoxResponse) {
    let (lo, hi) = (pattern(r.min), pattern(r.max));
    let mut pc = flat_mut(pos).chunks_exact_mut(48);
    let mut vc = flat_mut(vel).chunks_exact_mut(48);
    for (pp, vv) in (&mut pc).zip(&mut vc) {
        for k in 0..48 {
            box_axis_response(&mut pp[k], &mut vv[k], lo[k], hi[k], r.resilience, r.rest);
        }
    }
    for (k, (x, v)) in pc.into_remainder().iter_mut().zip(vc.into_remainder()).enumerate() {
        box_axis_response(x, v, lo[k], hi[k], r.resilience, r.rest);
    }
}

/// The box response of one particle (the vector loop's body, for particles taken one by one).
#[inline(always)]
pub(crate) fn box_container_response_one(p: &mut Vec3, v: &mut Vec3, r: &BoxResponse) {
    for a in 0..3 {
        box_axis_response(&mut p[a], &mut v[a], r.min[a], r.max[a], r.resilience, r.rest);
    }
}

#[inline(always)]
fn box_axis_response(x: &mut f32, v: &mut f32, lo: f32, hi: f32, e: f32, rest: f32) {
    // As the general path: faster than `rest` into the wall, a bounce; slower, resting contact
    // (normal speed zeroed); already moving back inside, the position is put on the wall and the
    // velocity kept.
    let (mut x1, mut v1) = (*x, *v);
    let over = x1 > hi;
    let bounce = v1 > rest;
    x1 = if over { if bounce { hi - e * (x1 - hi) } else { hi } } else { x1 };
    v1 = if over { if bounce { -e * v1 } else { v1.min(0.0) } } else { v1 };
    let under = x1 < lo;
    let bounce = -v1 > rest;
    x1 = if under { if bounce { lo - e * (x1 - lo) } else { lo } } else { x1 };
    v1 = if under { if bounce { -e * v1 } else { v1.max(0.0) } } else { v1 };
    *x = x1.max(lo).min(hi);
    *v = v1;
}

dispatched! {
    /// Marks the particles that symplectic Euler under the acceleration step `ah` would carry
    /// out of the box `[min, max]`, from the state before the step.
    fn flag_box_exits(pos: &[Vec3], vel: &[Vec3], ah: Vec3, h: f32, min: Vec3, max: Vec3, flags: &mut [u8]) => flag_box_exits_body
}

#[inline(always)]
fn flag_box_exits_body(pos: &[Vec3], vel: &[Vec3], ah: Vec3, h: f32, min: Vec3, max: Vec3, flags: &mut [u8]) {
    for ((f, p), v) in flags.iter_mut().zip(pos).zip(vel) {
        let x = *p + (*v + ah) * h;
        let out = (x.x < min.x) | (x.x > max.x) | (x.y < min.y) | (x.y > max.y) | (x.z < min.z) | (x.z > max.z);
        *f = out as u8;
    }
}

dispatched! {
    /// `uniform_symplectic` and `box_container_response` in one pass.
    fn bounce_in_box(pos: &mut [Vec3], vel: &mut [Vec3], ah: Vec3, h: f32, r: BoxResponse) => bounce_in_box_body
}

#[inline(always)]
fn bounce_in_box_body(pos: &mut [Vec3], vel: &mut [Vec3], ah: Vec3, h: f32, r: BoxResponse) {
    let (a, lo, hi) = (pattern(ah), pattern(r.min), pattern(r.max));
    let mut pc = flat_mut(pos).chunks_exact_mut(48);
    let mut vc = flat_mut(vel).chunks_exact_mut(48);
    for (pp, vv) in (&mut pc).zip(&mut vc) {
        for k in 0..48 {
            let nv = vv[k] + a[k];
            let mut x = pp[k] + nv * h;
            let mut v = nv;
            box_axis_response(&mut x, &mut v, lo[k], hi[k], r.resilience, r.rest);
            pp[k] = x;
            vv[k] = v;
        }
    }
    for (k, (pp, vv)) in pc.into_remainder().iter_mut().zip(vc.into_remainder()).enumerate() {
        let nv = *vv + a[k];
        let mut x = *pp + nv * h;
        let mut v = nv;
        box_axis_response(&mut x, &mut v, lo[k], hi[k], r.resilience, r.rest);
        *pp = x;
        *vv = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dispatched_paths_agree_bit_for_bit() {
        let n = 1000;
        let pos0: Vec<Vec3> = (0..n).map(|i| Vec3::new(i as f32 * 0.01, -(i as f32) * 0.003, 0.5)).collect();
        let vel0: Vec<Vec3> = (0..n).map(|i| Vec3::new((i % 7) as f32 - 3.0, 0.1 * i as f32, -1.0)).collect();
        let mass: Vec<f32> = (0..n).map(|i| 1.0 + (i % 5) as f32).collect();
        let run = || {
            let (mut p, mut v) = (pos0.clone(), vel0.clone());
            uniform_symplectic(&mut p, &mut v, Vec3::new(0.0, -0.0981, 0.0), 0.01);
            let f = vec![Vec3::new(0.3, 0.2, 0.1); n];
            forced_symplectic(&mut p, &mut v, &f, &mass, Vec3::Y, 0.01);
            let bad = unhealthy(&p, &v, 1e8);
            (p, v, bad)
        };
        let wide = run();
        ISA.store(Isa::Baseline as u8, Ordering::Relaxed);
        let base = run();
        ISA.store(0, Ordering::Relaxed);
        assert!(wide == base, "vector and scalar paths differ");
    }
}
