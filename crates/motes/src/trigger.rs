//! Trigger volumes: regions that fire actions when the observer (the camera a walker looks
//! through) or a particle enters them — the bus of lecture 001, whose spheres explode when the
//! walker reaches them.
//!
//! A trigger watches either the observer ([`crate::ParticleSystem::observer`], or the view's eye
//! when none is set) or the particles of a layer, and fires when what it watches enters its
//! region: on the step at whose end something is inside and at whose start nothing was. Its
//! actions then
//! - kill the particles of a layer (cause [`crate::DeathCause::Trigger`]: their death
//!   sub-emitters fire, so a sphere of particles bursts into debris),
//! - start an emitter (its clock, bursts and keys included, starts at the firing: an emitter a
//!   trigger starts is held until then) or stop one,
//! - switch a force on (off until then) or off.
//!
//! A trigger fires once, or every time something enters when `once` is false. What fired when
//! is part of the run's state (checkpoints and live edits keep it), and the actions are applied
//! as settings (an emitter's `start`, a force's window) from those times, so a resumed run is
//! the same run.

use crate::kill::Region;
use crate::system::ParticleSystem;
use crate::{DeathCause, Scope};

/// What a trigger watches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Watch {
    /// The observer: the camera's eye (a walker), as the front end sets it.
    Observer,
    /// Any particle of these emitters.
    Particles(Scope),
}

/// What a trigger does when it fires.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// Kills every particle of these emitters (their death sub-emitters fire).
    Kill(Scope),
    /// Starts emitter `k`: its emitter time 0 becomes the firing time.
    Start(u32),
    /// Stops emitter `k` from emitting.
    Stop(u32),
    /// Switches force `k` on from the firing time.
    ForceOn(u32),
    /// Switches force `k` off from the firing time.
    ForceOff(u32),
}

/// A trigger volume.
#[derive(Clone, Debug, PartialEq)]
pub struct TriggerVolume {
    /// Its name, for messages.
    pub name: String,
    /// The volume.
    pub region: Region,
    /// What it watches.
    pub watch: Watch,
    /// What it does.
    pub actions: Vec<Action>,
    /// Fires only the first time (default) or every time something enters.
    pub once: bool,
}

/// Where a trigger stands: part of the run's state.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriggerState {
    /// Whether what it watches was inside at the end of the last step.
    pub inside: bool,
    /// Simulation times (s) at which it fired, in order.
    pub fired: Vec<f32>,
}

/// The settings triggers change, as the scene configured them: what every replay of the
/// firings starts from.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Baseline {
    /// (emitter, start, duration) of every emitter a trigger starts or stops.
    emitters: Vec<(u32, f32, Option<f32>)>,
    /// (force, start, end) of every force a trigger switches.
    forces: Vec<(u32, Option<f32>, Option<f32>)>,
}

impl ParticleSystem {
    /// Emitters and forces that a trigger starts or switches on are held until it fires: the
    /// settings they start from. The first call records the configured settings every later
    /// one (and every replay of past firings) starts from. Scene loaders call this once the
    /// triggers are in place.
    pub fn hold_triggered(&mut self) {
        // Every target's configured settings, recorded the first time it is seen (a trigger
        // added later gets its entry then).
        let mut b = self.trigger_baseline.take().unwrap_or_default();
        for a in self.triggers.iter().flat_map(|t| &t.actions) {
            match *a {
                Action::Start(k) | Action::Stop(k) => {
                    if let Some(e) = self.emitters.get(k as usize)
                        && !b.emitters.iter().any(|x| x.0 == k)
                    {
                        b.emitters.push((k, e.start, e.duration));
                    }
                }
                Action::ForceOn(k) | Action::ForceOff(k) => {
                    if let Some(f) = self.forces.get(k as usize)
                        && !b.forces.iter().any(|x| x.0 == k)
                    {
                        b.forces.push((k, f.start, f.end));
                    }
                }
                Action::Kill(_) => {}
            }
        }
        for &(k, start, duration) in &b.emitters {
            if let Some(e) = self.emitters.get_mut(k as usize) {
                (e.start, e.duration) = (start, duration);
            }
        }
        for &(k, start, end) in &b.forces {
            if let Some(f) = self.forces.get_mut(k as usize) {
                (f.start, f.end) = (start, end);
            }
        }
        self.trigger_baseline = Some(b);
        for a in self.triggers.iter().flat_map(|t| &t.actions) {
            match *a {
                Action::Start(k) => {
                    if let Some(e) = self.emitters.get_mut(k as usize) {
                        e.start = f32::INFINITY;
                    }
                }
                Action::ForceOn(k) => {
                    if let Some(f) = self.forces.get_mut(k as usize) {
                        f.start = Some(f32::INFINITY);
                    }
                }
                _ => {}
            }
        }
    }

    /// The configured settings of emitter `k` and force `k`, before any trigger changed them.
    /// (The current value where no baseline was recorded: a system whose triggers were never
    /// held.)
    fn configured_duration(&self, k: u32) -> Option<f32> {
        match self.trigger_baseline.as_ref().and_then(|b| b.emitters.iter().find(|x| x.0 == k)) {
            Some(x) => x.2,
            None => self.emitters.get(k as usize).and_then(|e| e.duration),
        }
    }

    fn configured_end(&self, k: u32) -> Option<f32> {
        match self.trigger_baseline.as_ref().and_then(|b| b.forces.iter().find(|x| x.0 == k)) {
            Some(x) => x.2,
            None => self.forces.get(k as usize).and_then(|f| f.end),
        }
    }

    /// Stage: every trigger whose watched point or particles entered its region during the
    /// step fires its actions at `t1` (the step's end).
    pub(crate) fn fire_triggers(&mut self, t1: f32) {
        if self.triggers.is_empty() {
            return;
        }
        self.state.triggers.resize_with(self.triggers.len(), TriggerState::default);
        let observer = self.observer.or(self.view.as_ref().map(|v| v.eye));
        for k in 0..self.triggers.len() {
            let t = &self.triggers[k];
            let inside = match t.watch {
                Watch::Observer => observer.is_some_and(|p| t.region.contains(p)),
                Watch::Particles(scope) => {
                    let p = &self.state.particles;
                    p.positions().iter().zip(p.tags()).any(|(x, tag)| scope.contains(*tag) && t.region.contains(*x))
                }
            };
            let state = &mut self.state.triggers[k];
            let entered = inside && !state.inside;
            state.inside = inside;
            if !entered || (t.once && !state.fired.is_empty()) {
                continue;
            }
            state.fired.push(t1);
            let actions = t.actions.clone();
            for a in actions {
                self.apply_action(a, t1, k as u32);
            }
        }
    }

    /// Applies one action of trigger `trigger` fired at `time`.
    fn apply_action(&mut self, a: Action, time: f32, trigger: u32) {
        match a {
            Action::Kill(scope) => {
                self.scratch.dead.clear();
                let p = &self.state.particles;
                for (i, tag) in p.tags().iter().enumerate() {
                    if scope.contains(*tag) {
                        self.scratch.dead.push((i, DeathCause::Trigger(trigger)));
                    }
                }
                self.remove_dead(|_, _, _| time);
            }
            Action::Start(_) | Action::Stop(_) | Action::ForceOn(_) | Action::ForceOff(_) => {
                self.apply_setting(a, time);
            }
        }
    }

    /// The setting an action changes, from a firing at `time`. Starting an emitter restarts
    /// its configured duration from then; switching a force on lasts until its configured end
    /// (if that is later) or for ever.
    fn apply_setting(&mut self, a: Action, time: f32) {
        match a {
            Action::Start(k) => {
                let duration = self.configured_duration(k);
                if let Some(e) = self.emitters.get_mut(k as usize) {
                    (e.start, e.duration) = (time, duration);
                }
            }
            Action::Stop(k) => {
                if let Some(e) = self.emitters.get_mut(k as usize)
                    && e.start.is_finite()
                {
                    e.duration = Some((time - e.start).max(0.0));
                }
            }
            Action::ForceOn(k) => {
                let end = self.configured_end(k).filter(|&e| e > time);
                if let Some(f) = self.forces.get_mut(k as usize) {
                    (f.start, f.end) = (Some(time), end);
                }
            }
            Action::ForceOff(k) => {
                if let Some(f) = self.forces.get_mut(k as usize) {
                    f.end = Some(time);
                }
            }
            Action::Kill(_) => {}
        }
    }

    /// Re-applies the settings of every past firing (after a restore or a live edit), in the
    /// order they fired.
    pub(crate) fn reapply_triggers(&mut self) {
        self.hold_triggered();
        let mut firings: Vec<(f32, usize)> =
            self.state.triggers.iter().enumerate().flat_map(|(k, s)| s.fired.iter().map(move |&t| (t, k))).collect();
        firings.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (time, k) in firings {
            let Some(t) = self.triggers.get(k) else { continue };
            for a in t.actions.clone() {
                self.apply_setting(a, time);
            }
        }
    }

    /// Where each trigger stands (whether something is inside, when it fired).
    #[must_use]
    pub fn trigger_states(&self) -> &[TriggerState] {
        &self.state.triggers
    }
}
