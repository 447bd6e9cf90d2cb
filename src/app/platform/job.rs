//! A result computed apart from the UI ([`Job`]): a [`Background`] whose work is a
//! function run step by step until it gives its result. On the desktop the steps run on a
//! thread of their own; in a page, a few milliseconds of them in each frame's
//! [`Job::poll`], so the page keeps drawing (and the status bar shows the progress line).

use std::sync::mpsc::{channel, Receiver, Sender, TryRecvError};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use super::clock::Instant;

#[cfg(not(target_arch = "wasm32"))]
use super::desktop::Background;
#[cfg(target_arch = "wasm32")]
use super::page::Background;
use super::work::Work;

/// One step of a job's work: more to do (with what it is doing, for the status bar), or
/// its result.
pub enum Step<T> {
    /// Not done; the progress line.
    More(String),
    /// Done.
    Done(T),
}

/// How long a page spends on a job's steps in one frame (the GA's slices take as long).
const PAGE_STEP_BUDGET: Duration = Duration::from_millis(10);

/// The steps of a job as a [`Work`] (no commands).
struct Steps<T> {
    step: Option<Box<dyn FnMut() -> Step<T> + Send>>,
    /// Where the result goes (dropped once sent: a later poll says the job is over).
    result: Option<Sender<T>>,
    progress: Arc<Mutex<String>>,
    wake: Box<dyn Fn() + Send>,
}

impl<T: Send + 'static> Steps<T> {
    /// Runs one step; false once the job is done.
    fn one(&mut self) -> bool {
        let Some(step) = self.step.as_mut() else {
            return false;
        };
        match step() {
            Step::More(line) => {
                *lock(&self.progress) = line;
                true
            }
            Step::Done(v) => {
                self.step = None;
                if let Some(tx) = self.result.take() {
                    let _ = tx.send(v);
                }
                (self.wake)();
                false
            }
        }
    }
}

impl<T: Send + 'static> Work for Steps<T> {
    type Command = ();

    fn handle(&mut self, _: ()) -> bool {
        true
    }

    fn work(&mut self, budget: Option<Duration>, _: &mut dyn FnMut() -> bool) {
        let Some(budget) = budget else {
            self.one();
            return;
        };
        let t0 = Instant::now();
        while self.one() && t0.elapsed() < budget {}
    }

    fn wants_time(&self) -> Option<Duration> {
        self.step.as_ref().map(|_| Duration::ZERO)
    }

    fn done(&self) -> bool {
        self.step.is_none()
    }
}

/// A result computed apart from the UI: on a background thread on the desktop; in a page,
/// which has no threads for it, step by step in each frame's [`Job::poll`] within a few
/// milliseconds, so the page keeps drawing (and the status bar shows the progress line).
///
/// Dropping a `Job` ends its work at the next step boundary, without waiting for it: on
/// the desktop its thread finishes the step it is in (if it has begun one) and takes no
/// further step; in a page nothing pumps its steps any more. A [`Job::stepped`] job
/// dropped half-way is thus left unfinished (its remaining steps never run, and whatever
/// they would have written is not written), while a one-step job ([`Job::spawn`],
/// [`Job::spawn_reporting`]) already running on the desktop runs to its end. Keep the
/// `Job` for as long as its work must go on.
pub struct Job<T: Send + 'static> {
    rx: Receiver<T>,
    /// What it computes, for the status bar.
    pub what: String,
    /// When it started (the status bar says how long it took).
    started: Instant,
    /// The latest progress line.
    progress: Arc<Mutex<String>>,
    /// Its steps, running (`None` where they could not start: the job never finishes).
    steps: Option<Background<Steps<T>>>,
}

impl<T: Send + 'static> Job<T> {
    /// Runs `f` apart from the UI (in one step); `wake` is called once its result is sent
    /// (a repaint).
    pub fn spawn(
        what: impl Into<String>,
        f: impl FnOnce() -> T + Send + 'static,
        wake: impl Fn() + Send + 'static,
    ) -> Job<T> {
        let mut f = Some(f);
        Self::stepped(
            what,
            move || Step::Done((f.take().expect("a job's one step runs once"))()),
            wake,
        )
    }

    /// [`Job::spawn`] for work that says how far it is: `f` is handed a function that sets
    /// the job's progress line (shown while it runs on the desktop; a page runs it in one
    /// step, so its line is not seen there).
    pub fn spawn_reporting(
        what: impl Into<String>,
        f: impl FnOnce(&dyn Fn(String)) -> T + Send + 'static,
        wake: impl Fn() + Send + 'static,
    ) -> Job<T> {
        let progress = Arc::new(Mutex::new(String::new()));
        let p = progress.clone();
        let mut f = Some(f);
        Self::with_progress(
            what,
            move || {
                let f = f.take().expect("a job's one step runs once");
                Step::Done(f(&|line| *lock(&p) = line))
            },
            wake,
            progress,
        )
    }

    /// Runs `step` until it is done: on a thread of its own on the desktop, a few
    /// milliseconds of steps a frame in a page. `wake` is called once the result is sent.
    pub fn stepped(
        what: impl Into<String>,
        step: impl FnMut() -> Step<T> + Send + 'static,
        wake: impl Fn() + Send + 'static,
    ) -> Job<T> {
        Self::with_progress(what, step, wake, Arc::default())
    }

    fn with_progress(
        what: impl Into<String>,
        step: impl FnMut() -> Step<T> + Send + 'static,
        wake: impl Fn() + Send + 'static,
        progress: Arc<Mutex<String>>,
    ) -> Job<T> {
        let (tx, rx) = channel();
        let steps = Steps {
            step: Some(Box::new(step)),
            result: Some(tx),
            progress: progress.clone(),
            wake: Box::new(wake),
        };
        Job {
            rx,
            what: what.into(),
            started: Instant::now(),
            progress,
            // Dropped, a job is not waited for: its thread finishes the step it is in and
            // stops there (see [`Job`]).
            steps: Background::start("hexevo-job", steps)
                .ok()
                .map(Background::detached),
        }
    }

    /// How long it has run, as the status bar says it (`0.7 s`).
    pub fn took(&self) -> String {
        format!("{:.1} s", self.started.elapsed().as_secs_f64())
    }

    /// What it is doing now (empty before its first step is done).
    pub fn progress(&self) -> String {
        lock(&self.progress).clone()
    }

    /// The result, once it is there (never waits). A job whose thread died gives
    /// `Some(None)`: it will never finish. In a page this runs the job's steps first, for
    /// at most a few milliseconds.
    pub fn poll(&self) -> Option<Option<T>> {
        if let Some(s) = &self.steps {
            s.pump(Some(PAGE_STEP_BUDGET));
        }
        match self.rx.try_recv() {
            Ok(v) => Some(Some(v)),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(None),
        }
    }
}

/// The lock, whether or not a holder panicked (a progress line is always whole).
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}
