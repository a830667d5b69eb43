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
use crate::scope::Scope;
use glam::Vec3;
use std::cell::RefCell;

/// Particles per tile.
pub(crate) const TILE: usize = 1024;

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
    /// The colliders that push by a penalty force (collision by repulsion) instead of
    /// bouncing, as forces through the accumulator.
    pub penalties: Vec<Collider>,
}

impl ForcePlan {
    /// True if any force adds into the accumulator.
    pub(crate) fn has_accumulating(&self) -> bool {
        self.interaction_forces
            || !self.penalties.is_empty()
            || !self.accumulating.is_empty()
            || self.carried.iter().any(|f| {
                matches!(f.kind.class(), crate::force::ForceClass::Accumulating | crate::force::ForceClass::Uniform)
            })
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
    /// Each moving collider's poses at the start and the end of the step (`None`: still, in
    /// world space), indexed like `colliders`.
    pub poses: &'a [Option<(crate::transform::Pose, crate::transform::Pose)>],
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
            poses: &[],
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
            [c] if simple
                && !c.kill
                && c.friction == 0.0
                && c.scope.is_all()
                && c.motion.is_none()
                && c.penalty.is_none() =>
            {
                match c.shape {
                    crate::collider::ColliderShape::Box { min, max, container: true } => {
                        Some(kernels::BoxResponse { min, max, resilience: c.resilience, rest: rest_speed })
                    }
                    _ => None,
                }
            }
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
    pub(crate) fn len(&self) -> usize {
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
        crate::collide::collide_and_constrain(ctx, tile, dt, prev, out);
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
        crate::collide::integrate_and_collide_in_box(ctx, &mut tile, r, out);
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
        crate::collide::collide_and_constrain(ctx, tile, dt, prev, out);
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
    for c in &ctx.plan.penalties {
        c.add_penalty_forces(t, tile.pos, tile.vel, |i| c.scope.contains(tile.tag[i]), tile.force);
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
