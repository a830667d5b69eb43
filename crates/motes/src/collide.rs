//! The collision stage: continuous detection and response along each particle's step segment
//! against every collider of its layers, then a projection that leaves no particle inside a
//! solid. Common single-collider cases (a floor, a box container) run vectorised.

use crate::collider::{Collider, ColliderShape};
use crate::events::CollisionEvent;
use crate::integrator::{Integrator, StepSize};
use crate::kernels;
use crate::particles::ParticleId;
use crate::tile::{StepCtx, TILE, Tile, TileOutput};
use crate::transform::Pose;
use glam::Vec3;

/// Most bounces followed within one step before the particle is projected out.
const MAX_BOUNCES: usize = 4;

/// Marks the particles whose step may have met collider `c`: the end point is in the solid
/// (half-spaces and containers cannot be crossed otherwise), or the segment's bounding box
/// overlaps the solid's (bounded shapes, which a fast particle could pass through). A placed or
/// moving collider is flagged by its world box over the step.
fn flag_candidates(c: &Collider, pose: Option<(Pose, Pose)>, prev: &[Vec3], pos: &[Vec3], flags: &mut [u8]) {
    use crate::collider::ColliderShape as S;
    if let Some((a, b)) = pose {
        match c.shape.bounds() {
            Some((lo, hi)) => {
                let (a0, a1) = a.bounds_of(lo, hi);
                let (b0, b1) = b.bounds_of(lo, hi);
                overlap_flags(prev, pos, a0.min(b0), a1.max(b1), flags);
            }
            None => flags.fill(1),
        }
        return;
    }
    match c.shape {
        S::Plane { point, normal } => kernels::flag_behind_plane(pos, point, normal, flags),
        S::Box { min, max, container: true } => kernels::flag_outside_box(pos, min, max, flags),
        S::Sphere { center, radius, container: true } => {
            for (f, p) in flags.iter_mut().zip(pos) {
                *f |= ((*p - center).length_squared() > radius * radius) as u8;
            }
        }
        S::Sphere { center, radius, container: false } => {
            overlap_flags(prev, pos, center - radius, center + radius, flags)
        }
        S::Box { min, max, container: false } => overlap_flags(prev, pos, min, max, flags),
        S::HeightField(ref f) => {
            for ((flag, a), b) in flags.iter_mut().zip(prev).zip(pos) {
                *flag |= f.may_hit(*a, *b) as u8;
            }
        }
        S::Primitive(_) | S::Mesh(_) | S::Sdf(_) => {
            let (lo, hi) = c.shape.bounds().expect("bounded");
            overlap_flags(prev, pos, lo, hi, flags)
        }
    }
}

fn overlap_flags(prev: &[Vec3], pos: &[Vec3], min: Vec3, max: Vec3, flags: &mut [u8]) {
    for ((f, a), b) in flags.iter_mut().zip(prev).zip(pos) {
        let lo = a.min(*b);
        let hi = a.max(*b);
        *f |= (lo.cmple(max).all() & hi.cmpge(min).all()) as u8;
    }
}

/// Stage: continuous collision detection and response along each particle's step segment,
/// then a projection that leaves no particle inside a solid.
pub(crate) fn collide_and_constrain<D: StepSize>(
    ctx: &StepCtx<'_>,
    tile: &mut Tile<'_>,
    dt: D,
    prev: &[Vec3],
    out: &mut TileOutput,
) {
    if let (Some(h), [c]) = (dt.uniform(), ctx.colliders)
        && let ColliderShape::Plane { point, normal } = c.shape
        && c.motion.is_none()
        && c.penalty.is_none()
        && !c.kill
        && c.scope.is_all()
    {
        return collide_with_one_plane(ctx, tile, h, prev, c, point, normal, out);
    }
    if let (Some(h), [c]) = (dt.uniform(), ctx.colliders)
        && let ColliderShape::Box { min, max, container: true } = c.shape
        && c.motion.is_none()
        && c.penalty.is_none()
        && !c.kill
        && c.friction == 0.0
        && c.scope.is_all()
    {
        return collide_with_box_container(ctx, tile, h, prev, c, min, max, out);
    }
    let n = tile.len();
    let mut flags = [0u8; TILE];
    let flags = &mut flags[..n];
    for (ci, c) in ctx.colliders.iter().enumerate().filter(|(_, c)| c.penalty.is_none()) {
        flag_candidates(c, ctx.poses.get(ci).copied().flatten(), prev, tile.pos, flags);
    }
    // Only velocity Verlet's kept forces ask (`touched`), and only where interactions act.
    if !ctx.interaction_forces.is_empty() || ctx.integrator == Integrator::VelocityVerlet {
        out.touched |= flags.iter().any(|&f| f != 0);
    }
    for_each_flagged(flags, |i| {
        let killed = collide_particle(
            ctx,
            prev[i],
            &mut tile.pos[i],
            &mut tile.vel[i],
            dt.at(i),
            (tile.id[i], tile.tag[i]),
            out,
        );
        if let Some(c) = killed {
            out.killed.push((tile.first + i, c));
        }
    });
}

/// The common case of a single plane (a floor), vectorised: events first, from the state before
/// the response, then the response for every particle at once.
#[allow(clippy::too_many_arguments)]
fn collide_with_one_plane(
    ctx: &StepCtx<'_>,
    tile: &mut Tile<'_>,
    h: f32,
    prev: &[Vec3],
    c: &Collider,
    point: Vec3,
    normal: Vec3,
    out: &mut TileOutput,
) {
    let n = tile.len();
    let mut flags = [0u8; TILE];
    let flags = &mut flags[..n];
    kernels::flag_plane_impacts(prev, tile.pos, tile.vel, point, normal, ctx.rest_speed, flags);
    for_each_flagged(flags, |i| {
        let (p0, p1, v) = (prev[i], tile.pos[i], tile.vel[i]);
        let d0 = (p0 - point).dot(normal);
        let d1 = (p1 - point).dot(normal);
        let s = (d0 / (d0 - d1)).clamp(0.0, 1.0);
        out.collisions.push(CollisionEvent {
            id: ParticleId(tile.id[i]),
            tag: tile.tag[i],
            collider: 0,
            time: s * h,
            point: p0 + (p1 - p0) * s,
            normal,
            normal_speed: -v.dot(normal),
        });
    });
    flags.fill(0);
    kernels::flag_behind_plane(tile.pos, point, normal, flags);
    let behind = count_flagged(flags);
    out.touched |= behind > 0;
    let r =
        kernels::PlaneResponse { point, normal, resilience: c.resilience, friction: c.friction, rest: ctx.rest_speed };
    // Many in contact (a floor full of resting particles): one vector pass over all; few: only
    // those. Both run the same arithmetic per particle.
    if behind * 8 > n {
        kernels::plane_response(prev, tile.pos, tile.vel, r);
    } else {
        for_each_flagged(flags, |i| kernels::plane_response_one(prev[i], &mut tile.pos[i], &mut tile.vel[i], &r));
    }
}

/// Calls `f` with the index of every non-zero flag, skipping clear runs eight at a time.
fn for_each_flagged(flags: &[u8], mut f: impl FnMut(usize)) {
    for (chunk, w) in flags.chunks(8).enumerate() {
        if w.len() == 8 && u64::from_ne_bytes(w.try_into().expect("8 bytes")) == 0 {
            continue;
        }
        for (j, _) in w.iter().enumerate().filter(|(_, b)| **b != 0) {
            f(chunk * 8 + j);
        }
    }
}

fn count_flagged(flags: &[u8]) -> usize {
    flags.iter().map(|&b| (b != 0) as usize).sum()
}

/// A frictionless box container alone (particles.c), vectorised axis by axis: events first,
/// from the state before the response, then the response for every particle at once.
#[allow(clippy::too_many_arguments)]
fn collide_with_box_container(
    ctx: &StepCtx<'_>,
    tile: &mut Tile<'_>,
    h: f32,
    prev: &[Vec3],
    c: &Collider,
    min: Vec3,
    max: Vec3,
    out: &mut TileOutput,
) {
    let n = tile.len();
    let mut flags = [0u8; TILE];
    let flags = &mut flags[..n];
    kernels::flag_outside_box(tile.pos, min, max, flags);
    let outside = count_flagged(flags);
    out.touched |= outside > 0;
    for_each_flagged(flags, |i| {
        box_container_events(
            prev[i],
            tile.pos[i],
            tile.vel[i],
            min,
            max,
            ctx.rest_speed,
            h,
            (tile.id[i], tile.tag[i]),
            out,
        );
    });
    let r = kernels::BoxResponse { min, max, resilience: c.resilience, rest: ctx.rest_speed };
    if outside * 8 > n {
        kernels::box_container_response(tile.pos, tile.vel, r);
    } else {
        for_each_flagged(flags, |i| kernels::box_container_response_one(&mut tile.pos[i], &mut tile.vel[i], &r));
    }
}

/// Stages integrate and collide, fused for particles in a frictionless box under uniform
/// accelerations: the impacts are found from the state before the step (and recorded), then one
/// vector pass advances and reflects every particle. The arithmetic is that of
/// `uniform_symplectic` followed by `box_container_response`.
pub(crate) fn integrate_and_collide_in_box(
    ctx: &StepCtx<'_>,
    tile: &mut Tile<'_>,
    r: kernels::BoxResponse,
    out: &mut TileOutput,
) {
    let h = ctx.h;
    let ah = ctx.plan.uniform * h;
    let n = tile.len();
    let mut flags = [0u8; TILE];
    let flags = &mut flags[..n];
    kernels::flag_box_exits(tile.pos, tile.vel, ah, h, r.min, r.max, flags);
    for_each_flagged(flags, |i| {
        let (p0, v) = (tile.pos[i], tile.vel[i] + ah);
        box_container_events(p0, p0 + v * h, v, r.min, r.max, r.rest, h, (tile.id[i], tile.tag[i]), out);
    });
    kernels::bounce_in_box(tile.pos, tile.vel, ah, h, r);
    for (rot, w) in tile.rotation.iter_mut().zip(tile.spin) {
        *rot += *w * h;
    }
}

/// The impacts (faster than `rest`) on the walls of the box container `[min, max]` of a
/// particle moving in a straight line from `p0` to `p1` at velocity `v` during `h` seconds.
#[allow(clippy::too_many_arguments)]
fn box_container_events(
    p0: Vec3,
    p1: Vec3,
    v: Vec3,
    min: Vec3,
    max: Vec3,
    rest: f32,
    h: f32,
    (id, tag): (u64, u32),
    out: &mut TileOutput,
) {
    let d = p1 - p0;
    for a in 0..3 {
        let (wall, sign) = if p1[a] > max[a] {
            (max[a], -1.0)
        } else if p1[a] < min[a] {
            (min[a], 1.0)
        } else {
            continue;
        };
        let normal_speed = -sign * v[a];
        if normal_speed <= rest || d[a] == 0.0 {
            continue;
        }
        let s = ((wall - p0[a]) / d[a]).clamp(0.0, 1.0);
        let mut normal = Vec3::ZERO;
        normal[a] = sign;
        out.collisions.push(CollisionEvent {
            id: ParticleId(id),
            tag,
            collider: 0,
            time: s * h,
            point: p0 + d * s,
            normal,
            normal_speed,
        });
    }
}

/// Where a particle's segment first meets a collider.
#[derive(Clone, Copy, Debug)]
struct Contact {
    /// Fraction of the segment.
    s: f32,
    /// The impact point, world space (lifted off the surface by a hair for the shapes found
    /// numerically).
    point: Vec3,
    /// Unit normal into free space, world space.
    normal: Vec3,
    /// Velocity of the collider's surface at the impact, for a placed or moving collider.
    velocity: Option<Vec3>,
    /// The impact point carried with the surface to the end of the step (lifted off it like
    /// `point`); `point` itself for a still collider.
    carried: Vec3,
    /// `point` is lifted off a surface found numerically.
    lifted: bool,
}

/// A lift off the surface at `q`, a few ulps of its coordinates.
fn hair(q: Vec3) -> f32 {
    8.0 * f32::EPSILON * q.abs().max_element().max(1.0)
}

/// The first impact of the segment `start → end` on collider `ci`, the segment starting at the
/// fraction `g0` of the step and ending at its end.
fn contact(ctx: &StepCtx<'_>, ci: usize, c: &Collider, start: Vec3, end: Vec3, g0: f32) -> Option<Contact> {
    match ctx.poses.get(ci).copied().flatten() {
        None => {
            let hit = c.shape.first_hit(start, end)?;
            let mut point = start + (end - start) * hit.s;
            if c.shape.lifts_off() {
                point += hit.normal * hair(point);
            }
            Some(Contact {
                s: hit.s,
                point,
                normal: hit.normal,
                velocity: None,
                carried: point,
                lifted: c.shape.lifts_off(),
            })
        }
        Some((p0, p1)) => {
            // The segment in the collider's frame: its start where the collider was then, its
            // end where the collider is at the end of the step.
            let (la, lb) = (p0.lerp(&p1, g0).to_local(start), p1.to_local(end));
            let hit = c.shape.first_hit(la, lb)?;
            let lq = la + (lb - la) * hit.s;
            let pose = p0.lerp(&p1, g0 + (1.0 - g0) * hit.s);
            let normal = pose.direction(hit.normal).normalize_or(hit.normal);
            let mut point = pose.point(lq);
            if c.shape.lifts_off() {
                point += normal * hair(point);
            }
            let velocity = if ctx.h > 0.0 { (p1.point(lq) - p0.point(lq)) / ctx.h } else { Vec3::ZERO };
            let end_normal = p1.direction(hit.normal).normalize_or(hit.normal);
            let mut carried = p1.point(lq);
            if c.shape.lifts_off() {
                carried += end_normal * hair(carried);
            }
            Some(Contact { s: hit.s, point, normal, velocity: Some(velocity), carried, lifted: c.shape.lifts_off() })
        }
    }
}

/// Follows one particle's segment through its collisions. Returns the collider that killed it.
///
/// The response acts on the velocity relative to the surface, v_rel = v − v_c: the normal part
/// is reversed and scaled by the resilience, the tangential part loses what Coulomb friction
/// takes. The rest of the segment is reflected the same way, relative to the moving surface.
fn collide_particle(
    ctx: &StepCtx<'_>,
    p0: Vec3,
    p1: &mut Vec3,
    v: &mut Vec3,
    dt: f32,
    (id, tag): (u64, u32),
    out: &mut TileOutput,
) -> Option<u32> {
    let (mut start, mut end) = (p0, *p1);
    // Fraction of this particle's step already travelled when the current segment starts.
    let mut done = 0.0f32;
    let step_start = ctx.h - dt;
    let of_step = |done: f32| if ctx.h > 0.0 { ((step_start + done * dt) / ctx.h).clamp(0.0, 1.0) } else { 1.0 };
    let mut exhausted = true;
    for _ in 0..MAX_BOUNCES {
        let g0 = of_step(done);
        let mut best: Option<(usize, Contact)> = None;
        // The colliders of this particle's layers only.
        for (ci, c) in ctx.colliders.iter().enumerate().filter(|(_, c)| c.scope.contains(tag) && c.penalty.is_none()) {
            if let Some(hit) = contact(ctx, ci, c, start, end, g0)
                && best.is_none_or(|(_, b)| hit.s < b.s)
            {
                best = Some((ci, hit));
            }
        }
        let Some((ci, hit)) = best else {
            exhausted = false;
            break;
        };
        let c = &ctx.colliders[ci];
        let n = hit.normal;
        let q = hit.point;
        done += hit.s * (1.0 - done);
        let rel = match hit.velocity {
            Some(w) => *v - w,
            None => *v,
        };
        let vn = rel.dot(n);
        let normal_speed = (-vn).max(0.0);
        let contact = normal_speed <= ctx.rest_speed;
        if !contact || c.kill {
            out.collisions.push(CollisionEvent {
                id: ParticleId(id),
                tag,
                collider: ci as u32,
                time: step_start + done * dt,
                point: q,
                normal: n,
                normal_speed,
            });
        }
        if c.kill {
            *p1 = q;
            return Some(ci as u32);
        }
        let bounce = if contact { 0.0 } else { c.resilience };
        // Coulomb: the tangential impulse at most μ times the normal one, (1 + ε)·m·|v_N|.
        let vt = rel - n * vn;
        let keep_t = kernels::coulomb_keep(c.friction, normal_speed * (1.0 + bounce), vt);
        if vn < 0.0 {
            let after = vt * keep_t - n * (vn * bounce);
            *v = match hit.velocity {
                Some(w) => w + after,
                None => after,
            };
        }
        // The rest of the segment, relative to the surface (which carries it along).
        let carry = hit.velocity.map(|w| w * ((1.0 - done) * dt));
        let r = match carry {
            Some(k) => end - q - k,
            None => end - q,
        };
        let rn = r.dot(n);
        let r_after = (r - n * rn) * keep_t - n * (rn.min(0.0) * bounce);
        start = q;
        end = match carry {
            Some(k) => q + k + r_after,
            None => q + r_after,
        };
    }
    // Out of bounces: if the last reflected segment still meets a solid, stop on it.
    let g0 = of_step(done);
    if let Some(hit) = ctx
        .colliders
        .iter()
        .enumerate()
        .filter(|(_, c)| c.scope.contains(tag) && c.penalty.is_none())
        .filter_map(|(ci, c)| contact(ctx, ci, c, start, end, g0))
        .min_by(|a, b| a.s.total_cmp(&b.s))
    {
        // Stop on it: where the segment met it (lifted off a numerically found surface), or,
        // for a moving collider, where that point of its surface is at the end of the step.
        end = match hit.velocity {
            None if hit.lifted => hit.point,
            None => start + (end - start) * hit.s,
            Some(_) => hit.carried,
        };
        let rel = *v - hit.velocity.unwrap_or(Vec3::ZERO);
        let vn = rel.dot(hit.normal);
        if vn < 0.0 {
            *v -= hit.normal * vn;
        }
    }
    *p1 = end;
    constrain(ctx, p1, v, tag, exhausted);
    None
}

/// Pushes a point that ended inside a solid (after the bounce limit, or by rounding) back to
/// the surface, and removes any velocity into it (the solids of the particle's layers, tag
/// `tag`). Placed and moving colliders are taken at their pose at the end of the step, and the
/// velocity removed is the part into the surface relative to the surface's own.
///
/// Meshes are tested only when it may matter (their inside test casts a ray): when the bounces
/// ran out (`exhausted`) or the mesh moves.
fn constrain(ctx: &StepCtx<'_>, p: &mut Vec3, v: &mut Vec3, tag: u32, exhausted: bool) {
    for _ in 0..2 {
        let mut moved = false;
        for (ci, c) in ctx.colliders.iter().enumerate().filter(|(_, c)| c.scope.contains(tag) && c.penalty.is_none()) {
            let pose = ctx.poses.get(ci).copied().flatten();
            if pose.is_some() || c.shape.lifts_off() {
                let moving = pose.is_some_and(|(a, b)| a != b);
                if matches!(c.shape, ColliderShape::Mesh(_)) && !(exhausted || moving) {
                    continue;
                }
                moved |= constrain_general(ctx, c, pose, p, v);
                continue;
            }
            let mut d = c.shape.signed_distance(*p);
            if d >= 0.0 {
                continue;
            }
            moved = true;
            if let ColliderShape::Box { min, max, container: true } = c.shape {
                // Beyond a container's corner the nearest point is found axis by axis.
                for a in 0..3 {
                    if p[a] > max[a] {
                        p[a] = max[a];
                        v[a] = v[a].min(0.0);
                    } else if p[a] < min[a] {
                        p[a] = min[a];
                        v[a] = v[a].max(0.0);
                    }
                }
                continue;
            }
            let mut tries = 0;
            while d < 0.0 && tries < 5 {
                let n = c.shape.normal_at(*p);
                let nudge =
                    if tries == 0 { 0.0 } else { f32::EPSILON * p.abs().max_element().max(1.0) * (1 << tries) as f32 };
                *p += n * (nudge - d);
                let vn = v.dot(n);
                if vn < 0.0 {
                    *v -= n * vn;
                }
                d = c.shape.signed_distance(*p);
                tries += 1;
            }
        }
        if !moved {
            break;
        }
    }
}

/// [`constrain`] for the shapes found numerically and for placed or moving colliders: the
/// shape's own projection, in its frame at the end of the step. Returns whether `p` moved.
fn constrain_general(ctx: &StepCtx<'_>, c: &Collider, pose: Option<(Pose, Pose)>, p: &mut Vec3, v: &mut Vec3) -> bool {
    let local = pose.map_or(*p, |(_, b)| b.to_local(*p));
    let Some((lq, ln)) = c.shape.project_out(local) else { return false };
    let (q, n, w) = match pose {
        None => (lq, ln, Vec3::ZERO),
        Some((a, b)) => {
            let w = if ctx.h > 0.0 { (b.point(lq) - a.point(lq)) / ctx.h } else { Vec3::ZERO };
            (b.point(lq), b.direction(ln).normalize_or(ln), w)
        }
    };
    *p = q + n * hair(q);
    let vn = (*v - w).dot(n);
    if vn < 0.0 {
        *v -= n * vn;
    }
    true
}
