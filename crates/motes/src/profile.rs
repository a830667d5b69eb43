//! Where a step's time goes: wall time per stage of the step (the stages `step.rs` names, in
//! its order) and the particles each handled, summed over the sub-steps since profiling was
//! turned on. Off by default; when off, the step reads no clock.

use crate::system::ParticleSystem;
use std::time::Instant;

/// The stages of a sub-step as the profile counts them, in the order they run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Removing the last step's fire samples.
    ClearFire,
    /// Parking and waking emitters that simulate only when visible.
    PauseUnseen,
    /// Sorting the forces into the groups the stages apply.
    PlanForces,
    /// Killing particles past their lifetime.
    KillExpired,
    /// Emission, spawn formulas and particles dead at birth.
    Emit,
    /// Reordering the store for the interactions.
    Reorder,
    /// Forces between particles.
    Interact,
    /// Forces, integration and collisions, tile by tile (or the whole store at once).
    Advance,
    /// Particles following their parents and emitters.
    Follow,
    /// The interactions' constraints (pins, tearing).
    Constrain,
    /// Kills on contact with colliders.
    ContactKills,
    /// Trigger volumes.
    Triggers,
    /// Sub-emitters.
    SubEmitters,
    /// Over-life ramps.
    OverLife,
    /// Update formulas.
    UpdateFormulas,
    /// Fires: spines moved and flames sampled into particles.
    Fire,
    /// Position histories (trails).
    History,
    /// The end of the sub-step: the precision switch before it, an interaction's fault and
    /// (in debug builds) the store's invariants after it.
    Checks,
}

/// The number of [`Stage`]s.
pub const STAGES: usize = 18;

impl Stage {
    /// Every stage, in order.
    pub const ALL: [Stage; STAGES] = [
        Stage::ClearFire,
        Stage::PauseUnseen,
        Stage::PlanForces,
        Stage::KillExpired,
        Stage::Emit,
        Stage::Reorder,
        Stage::Interact,
        Stage::Advance,
        Stage::Follow,
        Stage::Constrain,
        Stage::ContactKills,
        Stage::Triggers,
        Stage::SubEmitters,
        Stage::OverLife,
        Stage::UpdateFormulas,
        Stage::Fire,
        Stage::History,
        Stage::Checks,
    ];

    /// A short name, as a profile table prints it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Stage::ClearFire => "clear fire samples",
            Stage::PauseUnseen => "pause unseen",
            Stage::PlanForces => "plan forces",
            Stage::KillExpired => "kill expired",
            Stage::Emit => "emit",
            Stage::Reorder => "reorder",
            Stage::Interact => "interactions",
            Stage::Advance => "forces, integrate, collide",
            Stage::Follow => "follow parents, emitters",
            Stage::Constrain => "constraints",
            Stage::ContactKills => "contact kills",
            Stage::Triggers => "triggers",
            Stage::SubEmitters => "sub-emitters",
            Stage::OverLife => "over life",
            Stage::UpdateFormulas => "update formulas",
            Stage::Fire => "fire",
            Stage::History => "history",
            Stage::Checks => "checks",
        }
    }
}

/// One stage's totals.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTime {
    /// Wall time, seconds.
    pub seconds: f64,
    /// Particles the stage handled (the store's size when it began or when it ended, the
    /// larger), summed over sub-steps: seconds over this is the time per particle.
    pub particles: u64,
}

/// Time per stage since profiling was turned on.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Profile {
    /// Sub-steps counted.
    pub substeps: u64,
    stages: [StageTime; STAGES],
}

impl Profile {
    /// Each stage with its totals, in step order.
    pub fn stages(&self) -> impl Iterator<Item = (Stage, StageTime)> + '_ {
        Stage::ALL.iter().map(|&s| (s, self.stages[s as usize]))
    }

    /// The totals of `stage`.
    #[must_use]
    pub fn stage(&self, stage: Stage) -> StageTime {
        self.stages[stage as usize]
    }

    /// All stages' time, seconds.
    #[must_use]
    pub fn total(&self) -> f64 {
        self.stages.iter().map(|s| s.seconds).sum()
    }
}

impl ParticleSystem {
    /// Turns profiling on (with every total at zero) or off. Off by default.
    pub fn set_profiling(&mut self, on: bool) {
        self.profile = on.then(Box::default);
    }

    /// The time per stage since profiling was turned on; `None` when it is off.
    #[must_use]
    pub fn profile(&self) -> Option<&Profile> {
        self.profile.as_deref()
    }

    /// A clock for [`ParticleSystem::lap`] (the time and the store's size a stage began
    /// with): started when profiling is on.
    pub(crate) fn lap_clock(&self) -> Option<(Instant, usize)> {
        self.profile.as_ref().map(|_| (Instant::now(), self.state.particles.len()))
    }

    /// Adds the time since `clock` to `stage` and restarts the clock (nothing when off).
    pub(crate) fn lap(&mut self, clock: &mut Option<(Instant, usize)>, stage: Stage) {
        if let (Some((at, len)), Some(p)) = (clock.as_mut(), self.profile.as_mut()) {
            let now = Instant::now();
            let end = self.state.particles.len();
            let s = &mut p.stages[stage as usize];
            s.seconds += (now - *at).as_secs_f64();
            s.particles += (*len).max(end) as u64;
            (*at, *len) = (now, end);
        }
    }

    /// Counts a sub-step (nothing when off).
    pub(crate) fn count_substep(&mut self) {
        if let Some(p) = self.profile.as_mut() {
            p.substeps += 1;
        }
    }
}
