//! Tiles: fixed-size runs of particles that the per-particle stages of a step work on.
//!
//! Forces on independent particles, integration, velocity modifiers and collisions touch one
//! particle at a time, so the step runs them tile by tile while a tile's columns sit in cache,
//! and runs tiles in parallel. Tiles have a fixed size and write their events into their own
//! buffer, concatenated in tile order afterwards, so the result is bit-identical whatever the
//! thread count.

use crate::collider::Collider;
use crate::events::CollisionEvent;
use crate::force::{Force, ForceInputs, ForceKind};
use crate::integrator::{Integrator, OdeSystem, Scratch, StepSize};
use crate::kernels;
use crate::particles::ParticleId;
use crate::scope::Scope;
use glam::Vec3;
use std::cell::RefCell;

/// Particles per tile.
pub(crate) const TILE: usize = 1024;

/// Most bounces followed within one step before the particle is projected out.
const MAX_BOUNCES: usize = 4;

/// Speed (m/s, per component) above which a particle counts as blown up.
pub(crate) const RUNAWAY_SPEED: f32 = 1.0e8;

/// The active forces of one step, sorted by how they are applied.
#[derive(Clone, Debug, Default)]
pub(crate) struct ForcePlan {
    /// Sum of the uniform accelerations, m/s².
    pub uniform: Vec3,
    /// Indices of forces that add into the accumulator.
    pub accumulating: Vec<usize>,
    /// Indices of kinematic fields (vortex, flow).
    pub kinematic: Vec<usize>,
    /// Indices of velocity modifiers (spiral) and flows (which also set velocities).
    pub modifiers: Vec<usize>,
    /// Second-order forces: one instance per carrying particle, centred on it (with the
    /// carried force's scope).
    pub carried: Vec<Force>,
    /// Interactions' forces are in the interaction-forces column this step.
    pub interaction_forces: bool,
}

impl ForcePlan {
    /// True if any force adds into the accumulator.
    pub(crate) fn has_accumulating(&self) -> bool {
        self.interaction_forces
            || !self.accumulating.is_empty()
            || self.carried.iter().any(|f| f.kind.class() == crate::force::ForceClass::Accumulating)
    }

    /// True if any kinematic field changes dx/dt.
    pub(crate) fn has_kinematic(&self) -> bool {
        !self.kinematic.is_empty() || self.carried.iter().any(|f| f.kind.class() == crate::force::ForceClass::Kinematic)
    }
}

/// What every tile of one step shares.
pub(crate) struct StepCtx<'a> {
    /// Simulation time at the start of the step, seconds.
    pub t0: f32,
    /// Step length, seconds.
    pub h: f32,
    pub forces: &'a [Force],
    pub plan: &'a ForcePlan,
    pub integrator: Integrator,
    pub colliders: &'a [Collider],
    /// Impacts slower than this (m/s) end in resting contact, not a bounce.
    pub rest_speed: f32,
    /// Set when the step is symplectic Euler under uniform accelerations alone, inside one
    /// frictionless box container (particles.c): integration and collision then run fused.
    pub fused_box: Option<kernels::BoxResponse>,
    /// The interactions' forces, one per particle of the store (empty when none).
    pub interaction_forces: &'a [Vec3],
}

impl<'a> StepCtx<'a> {
    /// What a derivative evaluation of the whole store needs of the sub-step `step`: the
    /// forces, the plan and the interactions' forces of this evaluation (no colliders: those
    /// act after integration).
    pub(crate) fn for_derivative(
        step: &crate::interaction::SubStep,
        forces: &'a [Force],
        plan: &'a ForcePlan,
        interaction_forces: &'a [Vec3],
    ) -> Self {
        StepCtx {
            t0: step.t,
            h: step.h,
            forces,
            plan,
            integrator: Integrator::Euler,
            colliders: &[],
            rest_speed: 0.0,
            fused_box: None,
            interaction_forces,
        }
    }

    /// The fused-box response, if this step qualifies for it.
    pub(crate) fn box_fusion(
        integrator: Integrator,
        plan: &ForcePlan,
        colliders: &[Collider],
        rest_speed: f32,
    ) -> Option<kernels::BoxResponse> {
        let simple = integrator == Integrator::SymplecticEuler
            && !plan.has_accumulating()
            && !plan.has_kinematic()
            && plan.modifiers.is_empty();
        match colliders {
            [c] if simple && !c.kill && c.friction == 0.0 && c.scope.is_all() => match c.shape {
                crate::collider::ColliderShape::Box { min, max, container: true } => {
                    Some(kernels::BoxResponse { min, max, resilience: c.resilience, rest: rest_speed })
                }
                _ => None,
            },
            _ => None,
        }
    }
}

/// The columns of one tile (or of a run of tiles, before it is split).
pub(crate) struct Tile<'a> {
    /// Global index of the first particle.
    pub first: usize,
    pub pos: &'a mut [Vec3],
    pub vel: &'a mut [Vec3],
    pub force: &'a mut [Vec3],
    /// Rotations, or empty when no particle spins.
    pub rotation: &'a mut [f32],
    pub mass: &'a [f32],
    pub size: &'a [f32],
    /// Spins, or empty when no particle spins.
    pub spin: &'a [f32],
    pub id: &'a [u64],
    pub tag: &'a [u32],
    /// Per-particle step lengths (newborns), or empty for the shared `h`.
    pub dt: &'a [f32],
}

impl<'a> Tile<'a> {
    fn len(&self) -> usize {
        self.pos.len()
    }

    /// Splits into `[0, mid)` and `[mid, len)`.
    pub(crate) fn split_at(self, mid: usize) -> (Tile<'a>, Tile<'a>) {
        let (p0, p1) = self.pos.split_at_mut(mid);
        let (v0, v1) = self.vel.split_at_mut(mid);
        let (f0, f1) = self.force.split_at_mut(mid);
        let (r0, r1) =
            if self.rotation.is_empty() { (&mut [][..], &mut [][..]) } else { self.rotation.split_at_mut(mid) };
        let (m0, m1) = self.mass.split_at(mid);
        let (s0, s1) = self.size.split_at(mid);
        let (w0, w1) = if self.spin.is_empty() { (&[][..], &[][..]) } else { self.spin.split_at(mid) };
        let (i0, i1) = self.id.split_at(mid);
        let (g0, g1) = self.tag.split_at(mid);
        let (d0, d1) = if self.dt.is_empty() { (&[][..], &[][..]) } else { self.dt.split_at(mid) };
        (
            Tile {
                first: self.first,
                pos: p0,
                vel: v0,
                force: f0,
                rotation: r0,
                mass: m0,
                size: s0,
                spin: w0,
                id: i0,
                tag: g0,
                dt: d0,
            },
            Tile {
                first: self.first + mid,
                pos: p1,
                vel: v1,
                force: f1,
                rotation: r1,
                mass: m1,
                size: s1,
                spin: w1,
                id: i1,
                tag: g1,
                dt: d1,
            },
        )
    }
}

/// What one tile reports.
#[derive(Clone, Debug, Default)]
pub(crate) struct TileOutput {
    pub collisions: Vec<CollisionEvent>,
    /// (global index, collider) of particles killed by contact.
    pub killed: Vec<(usize, u32)>,
    /// Global index of the first particle with a non-finite or runaway state.
    pub bad: Option<usize>,
    /// A collider's response moved some particle of the tile (forces computed at the
    /// integrated positions no longer hold at the final ones).
    pub touched: bool,
}

impl TileOutput {
    fn reset(&mut self) {
        self.collisions.clear();
        self.killed.clear();
        self.bad = None;
        self.touched = false;
    }
}

/// Runs `advance_tile` over every tile of `cols`, in parallel when asked. `outputs` must hold
/// one entry per tile.
pub(crate) fn for_each_tile(ctx: &StepCtx<'_>, cols: Tile<'_>, outputs: &mut [TileOutput], parallel: bool) {
    debug_assert_eq!(outputs.len(), cols.len().div_ceil(TILE));
    if outputs.is_empty() {
        return;
    }
    if outputs.len() == 1 {
        advance_tile(ctx, cols, &mut outputs[0]);
        return;
    }
    let mid_tiles = outputs.len() / 2;
    let (left, right) = cols.split_at(mid_tiles * TILE);
    let (out_l, out_r) = outputs.split_at_mut(mid_tiles);
    #[cfg(feature = "parallel")]
    if parallel {
        rayon::join(|| for_each_tile(ctx, left, out_l, true), || for_each_tile(ctx, right, out_r, true));
        return;
    }
    let _ = parallel;
    for_each_tile(ctx, left, out_l, false);
    for_each_tile(ctx, right, out_r, false);
}

/// dx/dt and dv/dt of every particle of `cols` at time `t` (one entry each in `dx`, `dv`),
/// tile by tile, in parallel when asked: the per-particle part of a derivative evaluation of
/// the whole store, once the interactions' forces of this evaluation are in `ctx.interaction_forces`.
pub(crate) fn derivative_tiles(
    ctx: &StepCtx<'_>,
    mut cols: Tile<'_>,
    t: f32,
    dx: &mut [Vec3],
    dv: &mut [Vec3],
    parallel: bool,
) {
    let n = cols.len();
    if n <= TILE {
        if n > 0 {
            tile_derivative(ctx, &mut cols, t, dx, dv);
        }
        return;
    }
    let mid = n.div_ceil(TILE) / 2 * TILE;
    let (left, right) = cols.split_at(mid);
    let (dx_l, dx_r) = dx.split_at_mut(mid);
    let (dv_l, dv_r) = dv.split_at_mut(mid);
    #[cfg(feature = "parallel")]
    if parallel {
        rayon::join(
            || derivative_tiles(ctx, left, t, dx_l, dv_l, true),
            || derivative_tiles(ctx, right, t, dx_r, dv_r, true),
        );
        return;
    }
    let _ = parallel;
    derivative_tiles(ctx, left, t, dx_l, dv_l, false);
    derivative_tiles(ctx, right, t, dx_r, dv_r, false);
}

/// The per-particle stages after an integration of the whole store: spin rotations, modify
/// velocities, collide and constrain (each particle's segment from `prev`, indexed like the
/// store; empty without colliders), check health. Tile by tile, in parallel when asked;
/// `outputs` holds one entry per tile.
pub(crate) fn finish_tiles(
    ctx: &StepCtx<'_>,
    cols: Tile<'_>,
    prev: &[Vec3],
    outputs: &mut [TileOutput],
    parallel: bool,
) {
    debug_assert_eq!(outputs.len(), cols.len().div_ceil(TILE));
    if outputs.is_empty() {
        return;
    }
    if outputs.len() == 1 {
        let mut tile = cols;
        let out = &mut outputs[0];
        out.reset();
        let range = tile.first..tile.first + tile.len();
        if tile.dt.is_empty() {
            finish_tile(ctx, &mut tile, ctx.h, prev.get(range).unwrap_or(&[]), out);
        } else {
            let dt = tile.dt;
            finish_tile(ctx, &mut tile, dt, prev.get(range).unwrap_or(&[]), out);
        }
        check_health(&tile, out);
        return;
    }
    let mid_tiles = outputs.len() / 2;
    let (left, right) = cols.split_at(mid_tiles * TILE);
    let (out_l, out_r) = outputs.split_at_mut(mid_tiles);
    #[cfg(feature = "parallel")]
    if parallel {
        rayon::join(|| finish_tiles(ctx, left, prev, out_l, true), || finish_tiles(ctx, right, prev, out_r, true));
        return;
    }
    let _ = parallel;
    finish_tiles(ctx, left, prev, out_l, false);
    finish_tiles(ctx, right, prev, out_r, false);
}

fn finish_tile<D: StepSize>(ctx: &StepCtx<'_>, tile: &mut Tile<'_>, dt: D, prev: &[Vec3], out: &mut TileOutput) {
    for (i, (r, w)) in tile.rotation.iter_mut().zip(tile.spin).enumerate() {
        *r += *w * dt.at(i);
    }
    modify_velocities(ctx, tile, dt);
    if !ctx.colliders.is_empty() {
        collide_and_constrain(ctx, tile, dt, prev, out);
    }
}

thread_local! {
    static SCRATCH: RefCell<(Scratch, Vec<Vec3>)> = RefCell::new((Scratch::for_len(TILE), Vec::with_capacity(TILE)));
}

/// The per-particle stages of one step on one tile: integrate (whose derivative evaluations
/// clear and accumulate forces), modify velocities, collide and constrain, check health.
fn advance_tile(ctx: &StepCtx<'_>, mut tile: Tile<'_>, out: &mut TileOutput) {
    out.reset();
    if tile.dt.is_empty()
        && let Some(r) = ctx.fused_box
    {
        integrate_and_collide_in_box(ctx, &mut tile, r, out);
        check_health(&tile, out);
        return;
    }
    SCRATCH.with_borrow_mut(|(scratch, prev)| {
        if !ctx.colliders.is_empty() {
            prev.clear();
            prev.extend_from_slice(tile.pos);
        }
        if tile.dt.is_empty() {
            run_stages(ctx, &mut tile, ctx.h, scratch, prev, out);
        } else {
            let dt = tile.dt;
            run_stages(ctx, &mut tile, dt, scratch, prev, out);
        }
    });
    check_health(&tile, out);
}

fn run_stages<D: StepSize>(
    ctx: &StepCtx<'_>,
    tile: &mut Tile<'_>,
    dt: D,
    scratch: &mut Scratch,
    prev: &[Vec3],
    out: &mut TileOutput,
) {
    integrate(ctx, tile, dt, scratch);
    modify_velocities(ctx, tile, dt);
    if !ctx.colliders.is_empty() {
        collide_and_constrain(ctx, tile, dt, prev, out);
    }
}

/// A tile seen through the solver interface.
struct TileSystem<'t, 'a, 'c> {
    tile: &'t mut Tile<'a>,
    ctx: &'t StepCtx<'c>,
}

impl OdeSystem for TileSystem<'_, '_, '_> {
    fn len(&self) -> usize {
        self.tile.len()
    }

    fn state_mut(&mut self) -> (&mut [Vec3], &mut [Vec3]) {
        (self.tile.pos, self.tile.vel)
    }

    fn derivative(&mut self, t: f32, dx: &mut [Vec3], dv: &mut [Vec3]) {
        tile_derivative(self.ctx, self.tile, t, dx, dv);
    }
}

/// dx/dt and dv/dt of one tile's particles at time `t`: clear forces, accumulate forces (the
/// interactions' among them, from `ctx.interaction_forces`), then v and f/m plus the uniform
/// acceleration, and the kinematic fields.
fn tile_derivative(ctx: &StepCtx<'_>, tile: &mut Tile<'_>, t: f32, dx: &mut [Vec3], dv: &mut [Vec3]) {
    let plan = ctx.plan;
    dx.copy_from_slice(tile.vel);
    if !plan.has_accumulating() {
        dv.fill(plan.uniform);
    } else {
        clear_forces(tile.force);
        accumulate_forces(ctx, t, tile);
        for ((a, f), m) in dv.iter_mut().zip(tile.force.iter()).zip(tile.mass) {
            *a = *f / *m + plan.uniform;
        }
    }
    for f in plan.kinematic.iter().map(|&k| &ctx.forces[k]).chain(plan.carried.iter()) {
        let apply = |dx: &mut [Vec3], dv: &mut [Vec3]| f.kind.move_field(t, tile.pos, dx, dv);
        if f.scope.is_all() {
            apply(dx, dv);
        } else {
            // A layer's field moves only its particles.
            scoped2(f.scope, tile.tag, dx, dv, apply);
        }
    }
}

/// Stage: zero the force accumulators.
fn clear_forces(force: &mut [Vec3]) {
    force.fill(Vec3::ZERO);
}

/// Stage: every accumulating force adds into the accumulators, one force at a time over the
/// whole tile.
fn accumulate_forces(ctx: &StepCtx<'_>, t: f32, tile: &mut Tile<'_>) {
    let inputs = ForceInputs { pos: tile.pos, vel: tile.vel, mass: tile.mass, size: tile.size };
    for f in ctx.plan.accumulating.iter().map(|&k| &ctx.forces[k]).chain(&ctx.plan.carried) {
        if f.scope.is_all() {
            f.kind.accumulate(t, &inputs, tile.force);
        } else {
            // Over the whole tile, then kept only for the layer's particles (a select each).
            scoped(f.scope, tile.tag, tile.force, |force| f.kind.accumulate(t, &inputs, force));
        }
    }
    if let Some(ext) = ctx.interaction_forces.get(tile.first..tile.first + tile.force.len()) {
        for (f, e) in tile.force.iter_mut().zip(ext) {
            *f += *e;
        }
    }
}

/// Stage: advance positions and velocities with the system's integrator; spin rotations.
fn integrate<D: StepSize>(ctx: &StepCtx<'_>, tile: &mut Tile<'_>, dt: D, scratch: &mut Scratch) {
    let plan = ctx.plan;
    match dt.uniform() {
        // Symplectic Euler without kinematic fields, one step for all: the same arithmetic as
        // the general path below, fused into one pass over the columns.
        Some(h) if ctx.integrator == Integrator::SymplecticEuler && !plan.has_kinematic() => {
            if !plan.has_accumulating() {
                kernels::uniform_symplectic(tile.pos, tile.vel, plan.uniform * h, h);
            } else if let [k] = plan.accumulating[..]
                && plan.carried.is_empty()
                && !plan.interaction_forces
                && ctx.forces[k].scope.is_all()
                && let ForceKind::LinearDrag(d) = &ctx.forces[k].kind
            {
                // Gravity and drag, the commonest effect: accumulate and integrate in one pass.
                kernels::drag_symplectic(tile.pos, tile.vel, tile.force, tile.mass, d.b, plan.uniform, h);
            } else {
                clear_forces(tile.force);
                accumulate_forces(ctx, ctx.t0, tile);
                kernels::forced_symplectic(tile.pos, tile.vel, tile.force, tile.mass, plan.uniform, h);
            }
        }
        _ => {
            let mut sys = TileSystem { tile, ctx };
            ctx.integrator.step(&mut sys, ctx.t0, ctx.h, dt, scratch);
        }
    }
    for (i, (r, w)) in tile.rotation.iter_mut().zip(tile.spin).enumerate() {
        *r += *w * dt.at(i);
    }
}

/// Stage: the non-physical velocity changes of the main loop (spiral, flow fields).
fn modify_velocities<D: StepSize>(ctx: &StepCtx<'_>, tile: &mut Tile<'_>, dt: D) {
    for &k in &ctx.plan.modifiers {
        let f = &ctx.forces[k];
        let (id, pos) = (tile.id, &*tile.pos);
        let apply = |vel: &mut [Vec3]| f.kind.modify_velocities(ctx.t0 + ctx.h, dt, id, pos, vel);
        if f.scope.is_all() {
            apply(tile.vel);
        } else {
            scoped(f.scope, tile.tag, tile.vel, apply);
        }
    }
}

/// `apply` over a whole tile's column `col`, kept only for the particles in `scope` (tags
/// `tags`): the others get their values from before back. (Its own frame holds the copy, so
/// unscoped steps never pay for it.)
#[inline(never)]
fn scoped(scope: Scope, tags: &[u32], col: &mut [Vec3], apply: impl FnOnce(&mut [Vec3])) {
    let mut before = [Vec3::ZERO; TILE];
    let n = col.len();
    before[..n].copy_from_slice(col);
    apply(col);
    scope.keep_inside(tags, &before[..n], col);
}

/// [`scoped`] for a field that changes two columns (dx/dt and dv/dt).
#[inline(never)]
fn scoped2(scope: Scope, tags: &[u32], a: &mut [Vec3], b: &mut [Vec3], apply: impl FnOnce(&mut [Vec3], &mut [Vec3])) {
    let (mut a0, mut b0) = ([Vec3::ZERO; TILE], [Vec3::ZERO; TILE]);
    let n = a.len();
    a0[..n].copy_from_slice(a);
    b0[..n].copy_from_slice(b);
    apply(a, b);
    scope.keep_inside(tags, &a0[..n], a);
    scope.keep_inside(tags, &b0[..n], b);
}

/// Marks the particles whose step may have met collider `c`: the end point is in the solid
/// (half-spaces and containers cannot be crossed otherwise), or the segment's bounding box
/// overlaps the solid's (spheres and boxes, which a fast particle could pass through).
fn flag_candidates(c: &Collider, prev: &[Vec3], pos: &[Vec3], flags: &mut [u8]) {
    use crate::collider::ColliderShape as S;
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
fn collide_and_constrain<D: StepSize>(
    ctx: &StepCtx<'_>,
    tile: &mut Tile<'_>,
    dt: D,
    prev: &[Vec3],
    out: &mut TileOutput,
) {
    if let (Some(h), [c]) = (dt.uniform(), ctx.colliders)
        && let crate::collider::ColliderShape::Plane { point, normal } = c.shape
        && !c.kill
        && c.scope.is_all()
    {
        return collide_with_one_plane(ctx, tile, h, prev, c, point, normal, out);
    }
    if let (Some(h), [c]) = (dt.uniform(), ctx.colliders)
        && let crate::collider::ColliderShape::Box { min, max, container: true } = c.shape
        && !c.kill
        && c.friction == 0.0
        && c.scope.is_all()
    {
        return collide_with_box_container(ctx, tile, h, prev, c, min, max, out);
    }
    let n = tile.len();
    let mut flags = [0u8; TILE];
    let flags = &mut flags[..n];
    for c in ctx.colliders {
        flag_candidates(c, prev, tile.pos, flags);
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
fn integrate_and_collide_in_box(ctx: &StepCtx<'_>, tile: &mut Tile<'_>, r: kernels::BoxResponse, out: &mut TileOutput) {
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

/// Follows one particle's segment through its collisions. Returns the collider that killed it.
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
    for _ in 0..MAX_BOUNCES {
        let mut best: Option<(usize, crate::collider::Hit)> = None;
        // The colliders of this particle's layers only.
        for (ci, c) in ctx.colliders.iter().enumerate().filter(|(_, c)| c.scope.contains(tag)) {
            if let Some(hit) = c.shape.first_hit(start, end)
                && best.is_none_or(|(_, b)| hit.s < b.s)
            {
                best = Some((ci, hit));
            }
        }
        let Some((ci, hit)) = best else { break };
        let c = &ctx.colliders[ci];
        let n = hit.normal;
        let q = start + (end - start) * hit.s;
        done += hit.s * (1.0 - done);
        let vn = v.dot(n);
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
        let vt = *v - n * vn;
        let keep_t = kernels::coulomb_keep(c.friction, normal_speed * (1.0 + bounce), vt);
        if vn < 0.0 {
            *v = vt * keep_t - n * (vn * bounce);
        }
        let r = end - q;
        let rn = r.dot(n);
        let r_after = (r - n * rn) * keep_t - n * (rn.min(0.0) * bounce);
        start = q;
        end = q + r_after;
    }
    // Out of bounces: if the last reflected segment still meets a solid, stop on it.
    if let Some(hit) = ctx
        .colliders
        .iter()
        .filter(|c| c.scope.contains(tag))
        .filter_map(|c| c.shape.first_hit(start, end))
        .min_by(|a, b| a.s.total_cmp(&b.s))
    {
        end = start + (end - start) * hit.s;
        let vn = v.dot(hit.normal);
        if vn < 0.0 {
            *v -= hit.normal * vn;
        }
    }
    *p1 = end;
    constrain(ctx, p1, v, tag);
    None
}

/// Pushes a point that ended inside a solid (after the bounce limit, or by rounding) back to
/// the surface, and removes any velocity into it (the solids of the particle's layers, tag
/// `tag`).
fn constrain(ctx: &StepCtx<'_>, p: &mut Vec3, v: &mut Vec3, tag: u32) {
    for _ in 0..2 {
        let mut moved = false;
        for c in ctx.colliders.iter().filter(|c| c.scope.contains(tag)) {
            let mut d = c.shape.signed_distance(*p);
            if d >= 0.0 {
                continue;
            }
            moved = true;
            if let crate::collider::ColliderShape::Box { min, max, container: true } = c.shape {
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

/// Stage: check that the tile's state is finite and has not run away.
fn check_health(tile: &Tile<'_>, out: &mut TileOutput) {
    if kernels::unhealthy(tile.pos, tile.vel, RUNAWAY_SPEED) {
        let i = tile
            .vel
            .iter()
            .zip(tile.pos.iter())
            .position(|(v, p)| !p.is_finite() || !v.is_finite() || v.abs().max_element() > RUNAWAY_SPEED)
            .unwrap_or(0);
        out.bad = Some(tile.first + i);
    }
}
