//! The simulation on its own thread, so the window never waits for it.
//!
//! The interface sends [`Command`]s; the worker steps the system at the pace asked for and
//! publishes the newest [`Frame`] (particle positions, colours, sizes, velocities) and one
//! [`Sample`] of diagnostics per step. When the simulation is slower than the display the
//! window keeps drawing the last frame it has and stays responsive.
//!
//! Seeking uses determinism: going back restores the nearest checkpoint before the target (a
//! copy of the whole system kept every second of simulated time, thinned when there are many)
//! or, when there is none, re-runs from the start; going forward steps on. Edits are recorded
//! with their time and replayed by any re-run, so the timeline is one history: an edit made
//! after seeking back replaces the future it branches from. The status bar says what was done.

use glam::{DVec3, Vec3, Vec4};
use motes::ParticleSystem;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// What the interface asks of the simulation.
pub enum Command {
    /// Run at `speed` × real time.
    Play,
    /// Stop stepping.
    Pause,
    /// Take this many steps now, then pause.
    Step(u32),
    /// Simulated seconds per wall-clock second. Default 1.
    Speed(f32),
    /// Start over from the scene's time 0.
    Restart,
    /// Go to this simulation time, seconds.
    Seek(f64),
    /// The scene was edited: carry the running state into this system (built from the edited
    /// scene at time 0), or restart with it when `restart`. The edit is recorded at the current
    /// time, so a seek back and forth replays it.
    Replace {
        /// The edited scene's system at time 0.
        system: Box<ParticleSystem>,
        /// Restart instead of carrying the running state over.
        restart: bool,
        /// The interactions did not change: keep the running ones (their state, such as torn
        /// springs and neighbour lists) instead of the rebuilt ones.
        keep_interactions: bool,
    },
    /// Answer on the channel once every earlier command is done (tests, `--frames`).
    Sync(Sender<()>),
    /// End the thread.
    Quit,
}

/// One step's diagnostics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Simulation time after the step, seconds.
    pub time: f64,
    /// Particles alive.
    pub alive: usize,
    /// Of them, fire particles (the samples of the scene's fires, alive for one step).
    pub fire: usize,
    /// Births during the step.
    pub born: usize,
    /// Deaths during the step.
    pub died: usize,
    /// Collisions during the step.
    pub collisions: usize,
    /// Kinetic energy, J.
    pub kinetic: f64,
    /// Potential energy of uniform gravity (relative to y = 0) and of the interactions, J.
    pub potential: f64,
    /// Total momentum, kg·m/s.
    pub momentum: DVec3,
    /// Wall time of the step, seconds.
    pub step_seconds: f64,
    /// Length of the step, seconds.
    pub dt: f64,
}

/// The particles as the window draws them.
#[derive(Clone, Debug, Default)]
pub struct Frame {
    /// Simulation time, seconds.
    pub time: f64,
    /// Positions, metres.
    pub positions: Vec<Vec3>,
    /// Velocities, m/s.
    pub velocities: Vec<Vec3>,
    /// Linear RGBA colours.
    pub colors: Vec<Vec4>,
    /// Diameters, metres.
    pub sizes: Vec<f32>,
    /// Counts up with every published frame.
    pub serial: u64,
    /// The networks the interactions grow (veins, branches): (interaction index, network),
    /// a new copy only when one has changed.
    pub networks: Vec<(usize, Arc<motes::Network>)>,
}

/// What the worker tells the interface besides frames.
#[derive(Clone, Debug, Default)]
pub struct Status {
    /// Stepping on its own.
    pub playing: bool,
    /// Speed factor.
    pub speed: f32,
    /// How the last seek was done, in words.
    pub seek: String,
    /// The blow-up that paused the simulation, if any.
    pub blow_up: Option<String>,
    /// Earliest time a seek can restore without re-running from 0, seconds.
    pub checkpoints: Vec<f64>,
}

struct Shared {
    frame: Mutex<Frame>,
    samples: Mutex<Vec<Sample>>,
    status: Mutex<Status>,
    /// Wakes the window when a new frame is ready.
    repaint: Mutex<Option<Box<dyn Fn() + Send>>>,
    /// What the window's camera sees: emitters outside it are not published (culled).
    view: Mutex<Option<motes::Frustum>>,
    /// The scene camera, whose view the simulation's levels of detail and simulate-when-
    /// visible emitters read (as `motes render` does, so replays are the same bits).
    scene_view: Mutex<Option<crate::scene_view::SceneView>>,
    /// The walker's eye while the window's camera walks: what trigger volumes watching the
    /// camera see (`None`: the scene camera's eye, as in `motes render`).
    walker: Mutex<Option<glam::Vec3>>,
}

/// The interface's handle on the simulation thread.
pub struct Worker {
    commands: Sender<Command>,
    shared: Arc<Shared>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Worker {
    /// Starts the thread with the scene's system at time 0, paused unless `play`.
    #[must_use]
    pub fn start(system: ParticleSystem, play: bool) -> Worker {
        let (tx, rx) = channel();
        let shared = Arc::new(Shared {
            frame: Mutex::new(Frame::default()),
            samples: Mutex::new(Vec::new()),
            status: Mutex::new(Status { playing: play, speed: 1.0, ..Default::default() }),
            repaint: Mutex::new(None),
            view: Mutex::new(None),
            scene_view: Mutex::new(None),
            walker: Mutex::new(None),
        });
        let s = shared.clone();
        let thread = std::thread::Builder::new()
            .name("motes-sim".into())
            .spawn(move || Sim::new(system, play, s).run(rx))
            .expect("spawn the simulation thread");
        Worker { commands: tx, shared, thread: Some(thread) }
    }

    /// Tells the simulation what the window's camera sees (each painted frame).
    pub fn set_view(&self, view: motes::Frustum) {
        *lock(&self.shared.view) = Some(view);
    }

    /// The walking camera's eye, which the scene's camera triggers then watch (`None` when not
    /// walking: they watch the scene camera).
    pub fn set_walker(&self, eye: Option<glam::Vec3>) {
        *lock(&self.shared.walker) = eye;
    }

    /// The scene camera the simulation reads for levels of detail and simulate-when-visible
    /// emitters (`None`: none of them).
    pub fn set_scene_view(&self, view: Option<crate::scene_view::SceneView>) {
        *lock(&self.shared.scene_view) = view;
    }

    /// Sends a command (ignored once the thread has ended).
    pub fn send(&self, c: Command) {
        let _ = self.commands.send(c);
    }

    /// Waits until every command sent so far is done.
    pub fn sync(&self) {
        let (tx, rx) = channel();
        self.send(Command::Sync(tx));
        let _ = rx.recv_timeout(Duration::from_secs(120));
    }

    /// Calls `f` whenever a new frame is published (to wake the window).
    pub fn on_frame(&self, f: impl Fn() + Send + 'static) {
        *lock(&self.shared.repaint) = Some(Box::new(f));
    }

    /// Reads the newest frame.
    pub fn with_frame<R>(&self, f: impl FnOnce(&Frame) -> R) -> R {
        f(&lock(&self.shared.frame))
    }

    /// Takes the diagnostics of the steps since the last call.
    #[must_use]
    pub fn take_samples(&self) -> Vec<Sample> {
        std::mem::take(&mut *lock(&self.shared.samples))
    }

    /// The worker's status.
    #[must_use]
    pub fn status(&self) -> Status {
        lock(&self.shared.status).clone()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.send(Command::Quit);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Most checkpoints kept; past it every other one goes and the spacing doubles.
const MAX_CHECKPOINTS: usize = 24;
/// Memory the checkpoints may take together, bytes (estimated).
const CHECKPOINT_BUDGET: usize = 512 << 20;

/// An edit made at `time`: from then on the simulation runs `config` (a system at time 0)
/// with the running state carried over.
struct Edit {
    time: f64,
    config: ParticleSystem,
    keep_interactions: bool,
}

/// A copy of the system on the timeline, with how many edits it has seen.
struct Checkpoint {
    time: f64,
    system: ParticleSystem,
    edits_applied: usize,
}

/// The timeline is the scene at time 0 (`origin`) plus the edits made along the way, each at
/// its time: re-running from 0 replays them, so every state the window showed can be reached
/// again, bit for bit, from the start or from any checkpoint.
struct Sim {
    origin: ParticleSystem,
    edits: Vec<Edit>,
    /// Edits already applied to `system`.
    applied: usize,
    system: ParticleSystem,
    checkpoints: Vec<Checkpoint>,
    checkpoint_every: f64,
    playing: bool,
    speed: f32,
    shared: Arc<Shared>,
    serial: u64,
    /// Each emitter's bounds and whether it is culled, for publishing.
    bounds: Vec<motes::Aabb>,
    hidden: Vec<bool>,
}

/// Locks a mutex even if a panicking thread left it poisoned (the data are plain values).
pub(crate) fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl Sim {
    fn new(system: ParticleSystem, playing: bool, shared: Arc<Shared>) -> Sim {
        let mut sim = Sim {
            origin: system.clone(),
            edits: Vec::new(),
            applied: 0,
            system,
            checkpoints: Vec::new(),
            checkpoint_every: 1.0,
            playing,
            speed: 1.0,
            bounds: Vec::new(),
            hidden: Vec::new(),
            shared,
            serial: 0,
        };
        sim.publish();
        sim
    }

    /// The configuration running now (the last edit's, or the origin's), at time 0.
    fn current_config(&self) -> &ParticleSystem {
        self.edits[..self.applied].last().map_or(&self.origin, |e| &e.config)
    }

    fn run(mut self, rx: Receiver<Command>) {
        // Simulated time owed to the clock while playing.
        let mut owed = 0.0f64;
        let mut last = Instant::now();
        loop {
            let command = if self.playing { rx.try_recv().ok() } else { rx.recv().ok().or(Some(Command::Quit)) };
            if let Some(c) = command {
                match c {
                    Command::Play => {
                        self.playing = true;
                        self.status(|s| s.blow_up = None);
                        last = Instant::now();
                        owed = 0.0;
                    }
                    Command::Pause => self.playing = false,
                    Command::Step(n) => {
                        self.playing = false;
                        for _ in 0..n {
                            if !self.step_once() {
                                break;
                            }
                        }
                        self.publish();
                    }
                    Command::Speed(s) => self.speed = s.clamp(0.01, 100.0),
                    Command::Restart => {
                        let config = self.current_config().clone();
                        self.restart_with(config);
                        self.status(|s| s.seek = "restarted from time 0 with the scene as it is now".into());
                        self.publish();
                    }
                    Command::Seek(t) => {
                        self.seek(t);
                        self.publish();
                    }
                    Command::Replace { system, restart, keep_interactions } => {
                        if restart {
                            self.restart_with(*system);
                        } else {
                            self.edit(*system, keep_interactions);
                        }
                        self.publish();
                    }
                    Command::Sync(tx) => {
                        let _ = tx.send(());
                    }
                    Command::Quit => return,
                }
                self.status(|s| {
                    s.playing = self.playing;
                    s.speed = self.speed;
                });
                continue;
            }
            // Playing: catch up with the clock, publishing at least every 30 ms.
            let now = Instant::now();
            owed += now.duration_since(last).as_secs_f64() * self.speed as f64;
            last = now;
            let dt = self.system.settings.dt.max(1e-9);
            if owed < dt {
                std::thread::sleep(Duration::from_secs_f64(((dt - owed) / self.speed as f64).min(0.005)));
                continue;
            }
            let started = Instant::now();
            while owed >= dt && started.elapsed() < Duration::from_millis(30) {
                owed -= dt;
                if !self.step_once() {
                    self.playing = false;
                    self.status(|s| s.playing = false);
                    break;
                }
            }
            // Slower than real time: forget the debt rather than run ever further behind.
            owed = owed.min(dt * 2.0);
            self.publish();
        }
    }

    fn restart_with(&mut self, config: ParticleSystem) {
        self.origin = config.clone();
        self.system = config;
        self.edits.clear();
        self.applied = 0;
        self.checkpoints.clear();
        self.checkpoint_every = 1.0;
        self.status(|s| s.checkpoints.clear());
    }

    /// An edit now: the future of the old timeline (later edits, later checkpoints) is dropped,
    /// the edit recorded at the current time and applied.
    fn edit(&mut self, config: ParticleSystem, keep_interactions: bool) {
        let t = self.system.time();
        self.edits.truncate(self.applied);
        self.checkpoints.retain(|c| c.time <= t + 1e-9);
        self.edits.push(Edit { time: t, config, keep_interactions });
        self.apply_due_edits();
        self.report_checkpoints();
    }

    /// Applies the recorded edits whose time has come (after a step, a restore or a restart).
    fn apply_due_edits(&mut self) {
        while let Some(e) = self.edits.get(self.applied) {
            if e.time > self.system.time() + 1e-9 {
                break;
            }
            let mut next = e.config.clone();
            let mut old = std::mem::replace(&mut self.system, ParticleSystem::new(Default::default()));
            if e.keep_interactions {
                next.interactions = std::mem::take(&mut old.interactions);
            }
            next.carry_over_from(old);
            self.system = next;
            self.applied += 1;
        }
    }

    fn status(&self, f: impl FnOnce(&mut Status)) {
        f(&mut lock(&self.shared.status));
    }

    /// One step with its diagnostics; false (and the cause reported) if it blew up. A panic
    /// inside the library is caught and reported the same way rather than taking the window down.
    fn step_once(&mut self) -> bool {
        let started = Instant::now();
        self.system.view = lock(&self.shared.scene_view).as_ref().map(|v| v.at(self.system.time() as f32));
        self.system.observer = *lock(&self.shared.walker);
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.system.step()));
        match result {
            Ok(Ok(stats)) => {
                let sample = Sample {
                    time: stats.time,
                    alive: stats.alive,
                    fire: {
                        let fires = self.system.fires.len();
                        let tags = self.system.particles().tags();
                        if fires == 0 {
                            0
                        } else {
                            tags.iter().filter(|&&t| motes::FireSource::is_fire_tag(t, fires)).count()
                        }
                    },
                    born: stats.born,
                    died: stats.died,
                    collisions: stats.collisions,
                    kinetic: self.system.kinetic_energy(),
                    potential: self.system.potential_energy(),
                    momentum: self.system.momentum(),
                    step_seconds: started.elapsed().as_secs_f64(),
                    dt: self.system.settings.dt,
                };
                let mut samples = lock(&self.shared.samples);
                if samples.len() < 100_000 {
                    samples.push(sample);
                }
                drop(samples);
                self.apply_due_edits();
                self.maybe_checkpoint();
                true
            }
            Ok(Err(blow_up)) => {
                let message = blow_up.to_string();
                self.status(|s| s.blow_up = Some(message));
                false
            }
            Err(panic) => {
                let what = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_string()))
                    .unwrap_or_default();
                self.status(|s| {
                    s.blow_up =
                        Some(format!("internal error in the step ({what}); restart the scene (R) and please report it"))
                });
                false
            }
        }
    }

    fn maybe_checkpoint(&mut self) {
        let t = self.system.time();
        // Half a step of slack: the clock counts whole steps.
        let slack = 0.5 * self.system.settings.dt;
        let next = self.checkpoints.last().map_or(0.0, |c| c.time) + self.checkpoint_every;
        if t + slack < next {
            return;
        }
        self.checkpoints.push(Checkpoint { time: t, system: self.system.clone(), edits_applied: self.applied });
        // Keep within the count and the memory budget: thin to every other, spacing doubled.
        let p = self.system.particles();
        let per_copy = 64 + p.len() * (96 + 12 * p.history_len().unwrap_or(0));
        let most = (CHECKPOINT_BUDGET / per_copy.max(1)).clamp(2, MAX_CHECKPOINTS);
        if self.checkpoints.len() > most {
            let mut k = 0;
            self.checkpoints.retain(|_| {
                k += 1;
                k % 2 == 0
            });
            self.checkpoint_every *= 2.0;
        }
        self.report_checkpoints();
    }

    fn report_checkpoints(&self) {
        let times: Vec<f64> = self.checkpoints.iter().map(|c| c.time).collect();
        self.status(|s| s.checkpoints = times);
    }

    fn seek(&mut self, target: f64) {
        let now = self.system.time();
        let how = if target < now - 1e-9 {
            match self.checkpoints.iter().rev().find(|c| c.time <= target + 1e-9) {
                Some(c) => {
                    let t = c.time;
                    self.system = c.system.clone();
                    self.applied = c.edits_applied;
                    format!("seek to {target:.2} s: from the checkpoint at {t:.2} s")
                }
                None => {
                    self.system = self.origin.clone();
                    self.applied = 0;
                    format!("seek to {target:.2} s: re-ran from the start")
                }
            }
        } else {
            format!("seek to {target:.2} s: stepped on from {now:.2} s")
        };
        self.apply_due_edits();
        let edits =
            if self.edits.is_empty() { String::new() } else { format!(", replaying {} edits", self.edits.len()) };
        let started = self.system.time();
        let dt = self.system.settings.dt;
        while self.system.time() + dt * 0.5 <= target {
            if !self.step_once() {
                break;
            }
        }
        let ran = self.system.time() - started;
        self.status(|s| s.seek = format!("{how} ({ran:.2} s simulated{edits})"));
    }

    fn publish(&mut self) {
        self.serial += 1;
        // Emitters whose bounds are outside the camera's view are culled: not published.
        let view = *lock(&self.shared.view);
        self.hidden.clear();
        if let Some(v) = view {
            self.system.emitter_bounds(&mut self.bounds);
            self.hidden.extend(self.bounds.iter().map(|b| !v.intersects(b)));
        }
        {
            let p = self.system.particles();
            let mut f = lock(&self.shared.frame);
            f.time = self.system.time();
            f.positions.clear();
            f.velocities.clear();
            f.colors.clear();
            f.sizes.clear();
            if self.hidden.iter().any(|h| *h) {
                let hidden = &self.hidden;
                let seen: Vec<usize> =
                    (0..p.len()).filter(|&i| !hidden.get(p.tags()[i] as usize).copied().unwrap_or(false)).collect();
                f.positions.extend(seen.iter().map(|&i| p.positions()[i]));
                f.velocities.extend(seen.iter().map(|&i| p.velocities()[i]));
                f.colors.extend(seen.iter().map(|&i| p.colors()[i]));
                f.sizes.extend(seen.iter().map(|&i| p.sizes()[i]));
            } else {
                f.positions.extend_from_slice(p.positions());
                f.velocities.extend_from_slice(p.velocities());
                f.colors.extend_from_slice(p.colors());
                f.sizes.extend_from_slice(p.sizes());
            }
            f.serial = self.serial;
            // A network is copied only when it grew, its flows changed (a walker joined) or an
            // edit moved its stem or seeds (its first and last nodes).
            let key = |n: &motes::Network| {
                (
                    n.len(),
                    n.flow.get(n.root as usize).copied().unwrap_or(0.0),
                    n.positions.first().copied(),
                    n.positions.last().copied(),
                )
            };
            let nets: Vec<(usize, &motes::Network)> =
                self.system.interactions.iter().enumerate().filter_map(|(k, i)| i.network().map(|n| (k, n))).collect();
            let same = f.networks.len() == nets.len()
                && f.networks.iter().zip(&nets).all(|((k, a), (j, b))| k == j && key(a) == key(b));
            if !same {
                f.networks = nets.into_iter().map(|(k, n)| (k, Arc::new(n.clone()))).collect();
            }
        }
        if let Some(f) = &*lock(&self.shared.repaint) {
            f();
        }
    }
}
