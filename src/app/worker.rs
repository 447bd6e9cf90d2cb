//! The studio's evolution worker: a background thread that drives
//! [`crate::experiment::run::Runner`] on its own rayon pool, so a run evolved in the studio is
//! exactly the run `hexevo evolve` makes with the same seed and configuration (same
//! `generations.csv`, same run-folder format).
//!
//! The UI sends [`Command`]s and drains [`Event`]s each frame; it never blocks on the worker
//! and never locks anything the worker owns: everything it receives is immutable and shared
//! through an [`Arc`].

use std::path::Path;
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use rayon::prelude::*;

use super::page_worker::RemoteRun;
use super::platform::clock::Instant;
use super::platform::{wait_for, Background, Work, HAS_FILE_SYSTEM, HAS_THREADS, RUNS_IN};

use crate::experiment::run::{RunDir, Runner, SliceProgress};
use crate::ga::snapshots::lock;
use crate::ga::{Snapshots, Summary};
use crate::sim::record_trial;

pub mod messages;
pub mod scope;

pub use messages::{BestDesign, Command, Event, Pace, PopulationPaths, RunSpec, RunState};

/// The handle the UI keeps: commands go out, events come in. On the desktop the worker
/// runs on a thread of its own ([`Background`]) with its own rayon pool. In a browser it
/// runs in a Web Worker of its own ([`super::page_worker::RemoteRun`]); where the browser
/// has no module workers it lives in the page's thread and evolves in slices of
/// [`SLICE_BUDGET`] on the event loop between frames. Either way a generation is
/// evaluated in slices ([`Runner::step_slice`]) and the run is `hexevo evolve`'s, bit for
/// bit.
pub struct WorkerHandle {
    runs: Runs,
}

/// Where the worker runs.
enum Runs {
    /// Here: on a thread, or in the page's thread.
    Here {
        worker: Background<Worker>,
        events: Receiver<Event>,
    },
    /// In a page's Web Worker.
    Remote(RemoteRun),
}

/// How long one slice of the page's GA may run before it yields to the browser (input,
/// frames): a frame that comes due waits at most this long.
pub const SLICE_BUDGET: Duration = Duration::from_millis(25);

/// How long [`WorkerHandle::recv_timeout`] evolves in a page (tests and headless drivers;
/// the page itself evolves in [`SLICE_BUDGET`] slices between frames).
pub const FRAME_BUDGET: Duration = Duration::from_millis(10);

/// Individuals evaluated between two looks at the clock in a sliced generation (the
/// portable batch path steps 4 trials at once; 4 individuals are a few milliseconds).
pub const SLICE: usize = 4;

impl WorkerHandle {
    /// Spawns the worker with a rayon pool of `threads` threads (0 = one per core; a page
    /// has one thread and no pool). `wake` is called after every batch of events (the UI
    /// passes `ctx.request_repaint`).
    pub fn spawn(
        spec: RunSpec,
        threads: usize,
        wake: impl Fn() + Send + 'static,
    ) -> std::io::Result<Self> {
        // A Web Worker of its own where the page has module workers (the desktop has
        // none); else here: a thread, or the page's thread between frames.
        let wake = match RemoteRun::start(&spec, Box::new(wake)) {
            Ok(r) => {
                return Ok(Self {
                    runs: Runs::Remote(r),
                })
            }
            Err(wake) => wake,
        };
        let (etx, erx) = channel();
        let mut worker = Worker::new(spec, etx, wake);
        worker.pool_threads = HAS_THREADS.then_some(threads);
        let worker = Background::start("hexevo-evolution", worker)?.in_slices(SLICE_BUDGET);
        Ok(Self {
            runs: Runs::Here {
                worker,
                events: erx,
            },
        })
    }

    /// Where the GA runs: "thread" (the desktop's worker thread), "web-worker" (a page's
    /// Web Worker) or "page-thread" (a page without module workers, between frames).
    pub fn runs_in(&self) -> &'static str {
        match &self.runs {
            Runs::Here { .. } => RUNS_IN,
            Runs::Remote(_) => "web-worker",
        }
    }

    /// Sends a command (ignored if the worker has ended). In a page it also starts the
    /// page's GA slices if they are not going.
    pub fn send(&self, c: Command) {
        match &self.runs {
            Runs::Here { worker, .. } => {
                worker.send(c);
                worker.kick();
            }
            Runs::Remote(r) => r.send(c),
        }
    }

    /// Every event received since the last call, without waiting.
    pub fn drain(&self) -> Vec<Event> {
        match &self.runs {
            Runs::Here { events, .. } => events.try_iter().collect(),
            Runs::Remote(r) => r.drain(),
        }
    }

    /// Waits up to `timeout` for the next event (for tests and headless drivers; the UI
    /// uses [`WorkerHandle::drain`]). A page cannot wait: it evolves for
    /// [`FRAME_BUDGET`] and gives what came.
    pub fn recv_timeout(&self, timeout: Duration) -> Option<Event> {
        match &self.runs {
            Runs::Here { worker, events } => {
                worker.pump(Some(FRAME_BUDGET));
                wait_for(events, timeout)
            }
            Runs::Remote(r) => r.next_event(),
        }
    }

    /// The run's files while it is held in memory (in a browser); `None` on the desktop,
    /// where they are in the run folder (and the worker's thread holds the run).
    pub fn with_files<R>(
        &self,
        f: impl FnOnce(&crate::experiment::run::RunFiles) -> R,
    ) -> Option<R> {
        match &self.runs {
            Runs::Here { worker, .. } => worker.with_work(|w| w.files().map(f))?,
            Runs::Remote(r) => r.with_files(f),
        }
    }
}

impl Drop for WorkerHandle {
    fn drop(&mut self) {
        // The worker checkpoints its run before it ends (the thread is then joined).
        if let Runs::Here { worker, .. } = &self.runs {
            worker.send(Command::Shutdown);
        }
    }
}

impl Work for Worker {
    type Command = Command;

    fn start(&mut self) -> bool {
        let Some(threads) = self.pool_threads else {
            return true;
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("hexevo-ga-{i}"))
            .build();
        match pool {
            Ok(pool) => {
                self.pool = Some(pool);
                true
            }
            Err(e) => {
                self.send(Event::Error(format!("cannot start the GA threads: {e}")));
                false
            }
        }
    }

    fn handle(&mut self, c: Command) -> bool {
        !matches!(self.apply_command(c), Handled::Shutdown)
    }

    fn work(&mut self, budget: Option<Duration>, _: &mut dyn FnMut() -> bool) {
        self.advance(budget);
    }

    fn wants_time(&self) -> Option<Duration> {
        Worker::wants_time(self)
    }
}

/// What applying a command asks of the loop.
enum Handled {
    /// Go on.
    Continue,
    /// End the worker.
    Shutdown,
}

pub(crate) struct Worker {
    spec: RunSpec,
    runner: Option<Runner>,
    state: RunState,
    want_population: bool,
    pace: Pace,
    /// When the next generation may start (set by [`Pace::PerSecond`]).
    next_due: Option<Instant>,
    /// A single step was asked for and its generation is not complete yet.
    step_pending: bool,
    /// When the generation being evaluated began (it may take several slices).
    generation_started: Option<Instant>,
    events: Sender<Event>,
    wake: Box<dyn Fn() + Send>,
    pool: Option<rayon::ThreadPool>,
    /// The pool to build where the worker starts (`None`: none, as in a page).
    pool_threads: Option<usize>,
    /// The run's generations kept for the generation view (shared with the studio).
    snapshots: Arc<Mutex<Snapshots>>,
}

/// Opens `path` if it is a run folder (extending it to `spec.extend_to` generations),
/// otherwise creates one there.
fn open_or_create(spec: &RunSpec) -> crate::error::Result<Runner> {
    // A page has no file system: its run is held in memory (the same files, downloadable).
    if spec.in_memory || !HAS_FILE_SYSTEM {
        return Runner::in_memory(&spec.config, &spec.env);
    }
    // The runner keeps the folder's lock while the run is the studio's live run, so the
    // CLI cannot write it meanwhile (nor the studio a run the CLI is writing).
    let path: &Path = &spec.out;
    let (dir, lock) = if path.join("config.toml").is_file() {
        let dir = RunDir::open(path)?;
        let lock = dir.lock()?;
        if let Some(n) = spec.extend_to {
            dir.extend_to(&lock, n, &format!("extend to {n} generations"))?;
        }
        (dir, lock)
    } else {
        RunDir::create(path, &spec.config, &spec.env)?
    };
    Runner::open(&dir, lock)
}

impl Worker {
    /// A worker for `spec` with no run yet, sending its events to `events` and calling
    /// `wake` after each.
    pub(crate) fn new(spec: RunSpec, events: Sender<Event>, wake: Box<dyn Fn() + Send>) -> Self {
        Worker {
            spec,
            runner: None,
            state: RunState::Idle,
            want_population: false,
            pace: Pace::Fastest,
            next_due: None,
            step_pending: false,
            generation_started: None,
            events,
            wake,
            pool: None,
            pool_threads: None,
            snapshots: Arc::default(),
        }
    }

    /// The run's files while it is held in memory.
    pub(crate) fn files(&self) -> Option<&crate::experiment::run::RunFiles> {
        self.runner.as_ref().and_then(|r| r.files())
    }

    /// When the worker next has work: at once (a pending step, or a running run that is
    /// due), after a wait (a slower pace), or `None` until the next command.
    pub(crate) fn wants_time(&self) -> Option<Duration> {
        if self.step_pending {
            return Some(Duration::ZERO);
        }
        if self.state != RunState::Running {
            return None;
        }
        Some(self.next_due.map_or(Duration::ZERO, |t| {
            t.saturating_duration_since(Instant::now())
        }))
    }

    fn send(&self, e: Event) {
        let _ = self.events.send(e);
        (self.wake)();
    }

    fn set_state(&mut self, s: RunState) {
        if self.state != s {
            self.state = s;
            self.send(Event::State(s));
        }
    }

    /// Applies one command from the UI.
    fn apply_command(&mut self, cmd: Command) -> Handled {
        match cmd {
            Command::Shutdown => {
                self.checkpoint();
                return Handled::Shutdown;
            }
            Command::Start | Command::Resume => {
                if self.ensure_runner() && !self.at_end() {
                    self.set_state(RunState::Running);
                }
            }
            Command::Step => {
                if self.ensure_runner() && !self.at_end() {
                    self.step_pending = true;
                }
            }
            Command::Pause => {
                if self.state == RunState::Running {
                    self.checkpoint();
                    self.set_state(RunState::Paused);
                }
            }
            Command::Stop => {
                if self.runner.is_some() && self.state != RunState::Finished {
                    self.checkpoint();
                    self.set_state(RunState::Stopped);
                }
            }
            Command::Reset(spec) => {
                self.checkpoint();
                self.runner = None;
                self.spec = *spec;
                self.next_due = None;
                self.step_pending = false;
                self.generation_started = None;
                self.state = RunState::Stopped;
                self.set_state(RunState::Idle);
            }
            Command::SetPace(p) => {
                self.pace = p;
                // A new rate counts from now; the fastest pace waits for nothing.
                self.next_due = p.interval().map(|d| Instant::now() + d);
            }
            Command::WantPopulation(on) => {
                self.want_population = on;
                if on {
                    self.send_population();
                }
            }
        }
        Handled::Continue
    }

    /// Evaluates the next generation if one is due (running, and the pace allows) or a
    /// single step is pending. With a `budget` (a page's frame) it evaluates slices of it
    /// until the budget is spent, going on where it stopped at the next call.
    fn advance(&mut self, budget: Option<Duration>) {
        let due = self.next_due.is_none_or(|t| Instant::now() >= t);
        if !((self.state == RunState::Running && due) || self.step_pending) {
            return;
        }
        let started = *self.generation_started.get_or_insert_with(Instant::now);
        if !self.step(budget) {
            return;
        }
        self.generation_started = None;
        self.next_due = self.pace.interval().map(|d| started + d);
        let pause_now = std::mem::take(&mut self.step_pending) || self.pace == Pace::Step;
        let live = matches!(
            self.state,
            RunState::Running | RunState::Idle | RunState::Paused
        );
        if pause_now && live {
            self.checkpoint();
            self.set_state(RunState::Paused);
        }
    }

    fn checkpoint(&self) {
        if let Some(r) = &self.runner {
            if let Err(e) = r.checkpoint_now() {
                self.send(Event::Error(e.to_string()));
            }
        }
    }

    /// Whether the run is finished or at its pause limit (sending the state if so).
    fn at_end(&mut self) -> bool {
        let Some(r) = &self.runner else { return true };
        if r.finished() {
            self.set_state(RunState::Finished);
            return true;
        }
        if self.state == RunState::Stopped {
            return true;
        }
        if matches!(self.spec.pause_at, Some(n) if r.generations_done() >= n) {
            self.set_state(RunState::Paused);
            return true;
        }
        false
    }

    fn ensure_runner(&mut self) -> bool {
        if self.runner.is_some() {
            return true;
        }
        match open_or_create(&self.spec) {
            Ok(r) => {
                let done = r.last().cloned().into_iter().collect();
                self.snapshots = Arc::default();
                if let Some(g) = r.current() {
                    lock(&self.snapshots).offer(g);
                }
                self.send(Event::Prepared {
                    dir: self.spec.out.clone(),
                    problem: Arc::new(r.problem().clone()),
                    done,
                    snapshots: self.snapshots.clone(),
                });
                self.runner = Some(r);
                if let Some(r) = &self.runner {
                    if let Some(s) = r.last() {
                        let best = self.best_of(r, s);
                        self.send(Event::Best(best));
                    }
                }
                true
            }
            Err(e) => {
                self.send(Event::Error(e.to_string()));
                self.set_state(RunState::Stopped);
                false
            }
        }
    }

    fn best_of(&self, r: &Runner, s: &Summary) -> Arc<BestDesign> {
        let design = s.best_chromosome.decode();
        Arc::new(BestDesign {
            generation: s.generation,
            individual: s.best_index,
            chromosome: s.best_chromosome,
            design,
            fitness: s.best,
            trials: r
                .problem()
                .record_training_trials(s.generation, s.best_index, &design),
        })
    }

    /// Evaluates the next generation (within `budget`, in slices, if given) and sends what
    /// it gave; returns false when the budget ran out before the generation completed.
    fn step(&mut self, budget: Option<Duration>) -> bool {
        let Some(r) = self.runner.as_mut() else {
            return true;
        };
        let stepped = match (budget, &self.pool) {
            (Some(budget), _) => {
                let t0 = Instant::now();
                loop {
                    match r.step_slice(SLICE) {
                        Err(e) => break Err(e),
                        Ok(SliceProgress::Finished) => break Ok(None),
                        Ok(SliceProgress::Generation(_)) => break Ok(r.last().cloned()),
                        Ok(SliceProgress::Partial { .. }) if t0.elapsed() >= budget => {
                            return false
                        }
                        Ok(SliceProgress::Partial { .. }) => {}
                    }
                }
            }
            (None, Some(pool)) => pool.install(|| r.step().map(|s| s.cloned())),
            (None, None) => r.step().map(|s| s.cloned()),
        };
        let summary = match stepped {
            Ok(Some(s)) => s,
            Ok(None) => {
                self.set_state(RunState::Finished);
                return true;
            }
            Err(e) => {
                self.send(Event::Error(e.to_string()));
                self.set_state(RunState::Stopped);
                return true;
            }
        };
        if let Some(g) = r.current() {
            lock(&self.snapshots).offer(g);
        }
        let limit_reached = matches!(self.spec.pause_at, Some(n) if r.generations_done() >= n);
        let finished = r.finished();
        if limit_reached && !finished {
            if let Err(e) = r.checkpoint_now() {
                self.send(Event::Error(e.to_string()));
            }
        }
        let best = match &self.runner {
            Some(r) => self.best_of(r, &summary),
            None => return true,
        };
        self.send(Event::Generation(summary));
        self.send(Event::Best(best));
        if self.want_population {
            self.send_population();
        }
        if finished {
            self.set_state(RunState::Finished);
        } else if limit_reached {
            self.set_state(RunState::Paused);
        }
        true
    }

    fn send_population(&self) {
        let Some(r) = &self.runner else { return };
        let Some(g) = r.current() else { return };
        let p = r.problem();
        let opts = p.trial_options();
        let record = || -> Vec<Vec<[f32; 2]>> {
            g.population
                .par_iter()
                .enumerate()
                .map(|(i, c)| {
                    let key = p.trial_key(g.index, i, 0);
                    let t = record_trial(&p.world, &p.env, &c.decode(), &key, &opts);
                    t.path().map(|v| [v.x as f32, v.y as f32]).collect()
                })
                .collect()
        };
        let paths = match &self.pool {
            Some(pool) => pool.install(record),
            None => record(),
        };
        self.send(Event::Population(Arc::new(PopulationPaths {
            generation: g.index,
            paths,
        })));
    }
}
