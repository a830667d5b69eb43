//! The simulation on its own thread, so the window never waits for it.
//!
//! The interface sends [`Command`]s; the worker steps the system at the pace asked for and
//! publishes the newest [`Frame`] (particle positions, colours, sizes, velocities) and one
//! [`Sample`] of diagnostics per step. When the simulation is slower than the display the
//! window keeps drawing the last frame it has and stays responsive.
//!
//! Seeking uses determinism: going back restores the nearest checkpoint before the target (a
//! copy of the whole system kept every second of simulated time, thinned when there are many)
//! or, when there is none, re-runs from the start; going forward steps on. An edit drops the
//! checkpoints (they hold the scene as it was), so a seek back after an edit re-runs the edited
//! scene from the start; the status bar says which was done.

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
    /// scene at time 0), or restart with it when `restart`.
    Replace {
        /// The edited scene's system at time 0.
        system: Box<ParticleSystem>,
        /// Restart instead of carrying the running state over.
        restart: bool,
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
        });
        let s = shared.clone();
        let thread = std::thread::Builder::new()
            .name("motes-sim".into())
            .spawn(move || Sim::new(system, play, s).run(rx))
            .expect("spawn the simulation thread");
        Worker { commands: tx, shared, thread: Some(thread) }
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
        *self.shared.repaint.lock().expect("repaint lock") = Some(Box::new(f));
    }

    /// Reads the newest frame.
    pub fn with_frame<R>(&self, f: impl FnOnce(&Frame) -> R) -> R {
        f(&self.shared.frame.lock().expect("frame lock"))
    }

    /// Takes the diagnostics of the steps since the last call.
    #[must_use]
    pub fn take_samples(&self) -> Vec<Sample> {
        std::mem::take(&mut *self.shared.samples.lock().expect("samples lock"))
    }

    /// The worker's status.
    #[must_use]
    pub fn status(&self) -> Status {
        self.shared.status.lock().expect("status lock").clone()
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

struct Sim {
    initial: ParticleSystem,
    system: ParticleSystem,
    checkpoints: Vec<(f64, ParticleSystem)>,
    checkpoint_every: f64,
    playing: bool,
    speed: f32,
    shared: Arc<Shared>,
    serial: u64,
}

impl Sim {
    fn new(system: ParticleSystem, playing: bool, shared: Arc<Shared>) -> Sim {
        let mut sim = Sim {
            initial: system.clone(),
            system,
            checkpoints: Vec::new(),
            checkpoint_every: 1.0,
            playing,
            speed: 1.0,
            shared,
            serial: 0,
        };
        sim.publish();
        sim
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
                        self.system = self.initial.clone();
                        self.checkpoints.clear();
                        self.status(|s| s.seek = "restarted from time 0".into());
                        self.publish();
                    }
                    Command::Seek(t) => {
                        self.seek(t);
                        self.publish();
                    }
                    Command::Replace { system, restart } => {
                        self.initial = (*system).clone();
                        if restart {
                            self.system = *system;
                            self.checkpoints.clear();
                        } else {
                            let mut next = *system;
                            next.carry_over_from(std::mem::replace(
                                &mut self.system,
                                ParticleSystem::new(Default::default()),
                            ));
                            self.system = next;
                            // The history before the edit is the old scene's; a seek back re-runs the new one.
                            self.checkpoints.clear();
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
            let dt = self.system.settings.dt.max(1e-9) as f64;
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

    fn status(&self, f: impl FnOnce(&mut Status)) {
        f(&mut self.shared.status.lock().expect("status lock"));
    }

    /// One step with its diagnostics; false (and the cause reported) if it blew up.
    fn step_once(&mut self) -> bool {
        let started = Instant::now();
        match self.system.step() {
            Ok(stats) => {
                let sample = Sample {
                    time: stats.time,
                    alive: stats.alive,
                    born: stats.born,
                    died: stats.died,
                    collisions: stats.collisions,
                    kinetic: self.system.kinetic_energy(),
                    potential: potential_energy(&self.system),
                    momentum: self.system.momentum(),
                    step_seconds: started.elapsed().as_secs_f64(),
                    dt: self.system.settings.dt as f64,
                };
                let mut samples = self.shared.samples.lock().expect("samples lock");
                if samples.len() < 100_000 {
                    samples.push(sample);
                }
                drop(samples);
                self.maybe_checkpoint();
                true
            }
            Err(blow_up) => {
                let message = blow_up.to_string();
                self.status(|s| s.blow_up = Some(message));
                false
            }
        }
    }

    fn maybe_checkpoint(&mut self) {
        let t = self.system.time();
        // Half a step of slack: the clock is a sum of f32 steps.
        let slack = 0.5 * self.system.settings.dt as f64;
        let next = self.checkpoints.last().map_or(0.0, |(last, _)| *last) + self.checkpoint_every;
        let due = t + slack >= next;
        if !due {
            return;
        }
        self.checkpoints.push((t, self.system.clone()));
        if self.checkpoints.len() > MAX_CHECKPOINTS {
            let mut k = 0;
            self.checkpoints.retain(|_| {
                k += 1;
                k % 2 == 0
            });
            self.checkpoint_every *= 2.0;
        }
        let times: Vec<f64> = self.checkpoints.iter().map(|(t, _)| *t).collect();
        self.status(|s| s.checkpoints = times);
    }

    fn seek(&mut self, target: f64) {
        let now = self.system.time();
        let how = if target < now - 1e-9 {
            match self.checkpoints.iter().rev().find(|(t, _)| *t <= target + 1e-9) {
                Some((t, sys)) => {
                    let t = *t;
                    self.system = sys.clone();
                    format!("seek to {target:.2} s: from the checkpoint at {t:.2} s")
                }
                None => {
                    self.system = self.initial.clone();
                    format!("seek to {target:.2} s: re-ran from the start")
                }
            }
        } else {
            format!("seek to {target:.2} s: stepped on from {now:.2} s")
        };
        let started = self.system.time();
        let dt = self.system.settings.dt as f64;
        while self.system.time() + dt * 0.5 <= target {
            if !self.step_once() {
                break;
            }
        }
        let ran = self.system.time() - started;
        self.status(|s| s.seek = format!("{how} ({ran:.2} s simulated)"));
    }

    fn publish(&mut self) {
        self.serial += 1;
        {
            let p = self.system.particles();
            let mut f = self.shared.frame.lock().expect("frame lock");
            f.time = self.system.time();
            f.positions.clear();
            f.positions.extend_from_slice(p.positions());
            f.velocities.clear();
            f.velocities.extend_from_slice(p.velocities());
            f.colors.clear();
            f.colors.extend_from_slice(p.colors());
            f.sizes.clear();
            f.sizes.extend_from_slice(p.sizes());
            f.serial = self.serial;
        }
        if let Some(f) = &*self.shared.repaint.lock().expect("repaint lock") {
            f();
        }
    }
}

/// Potential energy: Σ −m·g·x for the uniform gravity forces active now, plus the interactions'.
#[must_use]
pub fn potential_energy(sys: &ParticleSystem) -> f64 {
    let t = sys.time() as f32;
    let g: Vec3 = sys
        .forces
        .iter()
        .filter(|f| f.active_at(t) && f.carrier.is_none())
        .filter_map(|f| match f.kind {
            motes::ForceKind::Gravity(g) => Some(g),
            _ => None,
        })
        .sum();
    let p = sys.particles();
    let gravity: f64 = if g == Vec3::ZERO {
        0.0
    } else {
        p.positions().iter().zip(p.masses()).map(|(x, &m)| -(m as f64) * g.as_dvec3().dot(x.as_dvec3())).sum()
    };
    gravity + sys.interaction_energy()
}
