//! The page's GA in a Web Worker of its own: the page's thread only draws, and the GA runs
//! flat out on another core whatever the frame rate (issue 24: with the GA in slices on the
//! page's thread, a CPU-drawn page evolved 6 generations a second; the drawing took most
//! of the thread).
//!
//! The worker is the same module (`hexevo.js` loaded by `worker.js`): its start function
//! sees no `window` and runs [`run_worker_scope`] instead of the studio. It holds the very
//! [`Worker`](super::worker) the desktop runs on a thread, with the run in memory, and
//! talks to the page in JSON strings ([`ToWorker`], [`ToPage`]). What crosses is small and
//! exact: commands, generation summaries, the run's files after each generation, and a
//! generation's best as (generation, index, bits, fitness). The page rebuilds the best's
//! training trials from the run's own problem with the same keyed draws the worker uses
//! ([`PageSide`]), so what it replays is exactly what the GA evaluated (tested natively
//! against the worker's own events).

use std::path::PathBuf;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::worker::{BestDesign, Command, Event, PopulationPaths, RunSpec, RunState};
use crate::experiment::history::{LINEAGE_FILE, MORPHOLOGY_FILE};
use crate::experiment::run::{problem as problem_of, RunFiles, CHECKPOINT};
use crate::ga::{Chromosome, Problem, Summary};

/// A message from the page to its worker.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum ToWorker {
    /// The run to prepare (sent first).
    Init(Box<RunSpec>),
    /// A command, as the desktop's worker takes it.
    Command(Command),
}

/// A message from the worker to the page.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum ToPage {
    /// The worker is listening (messages sent before are lost, so the page waits for it).
    Ready,
    /// A run was prepared: its (virtual) folder and the generations it already holds.
    Prepared {
        /// The run's folder name (the page's label).
        dir: PathBuf,
        /// Summaries already in the run.
        done: Vec<Summary>,
    },
    /// One generation was evaluated.
    Generation(Summary),
    /// A generation's best: the page records its training trials itself.
    Best {
        /// Generation index.
        generation: u32,
        /// Index in its population.
        individual: usize,
        /// Its bits.
        chromosome: Chromosome,
        /// Its fitness.
        fitness: f64,
    },
    /// The population's paths (while the page asks for them).
    Population(PopulationPaths),
    /// The worker's state changed.
    State(RunState),
    /// Something failed (one line).
    Error(String),
    /// The run's files as they are now (after a prepare whole; after a generation but the
    /// history files, which [`ToPage::HistoryRows`] extends).
    Files(RunFiles),
    /// The rows generation `.0` appended to the history files (file name, row with its
    /// newline): those files grow to ~1 MB, too much to send whole every generation.
    HistoryRows(u32, Vec<(String, String)>),
}

/// The files a page's copy gets a row at a time after a generation.
const HISTORY_FILES: [&str; 2] = [LINEAGE_FILE, MORPHOLOGY_FILE];

/// The worker side's translation of one of its events (`files`: the run's files now).
pub fn to_page(e: &Event, files: Option<&RunFiles>) -> Vec<ToPage> {
    let mut out = Vec::new();
    match e {
        Event::Prepared { dir, done, .. } => out.push(ToPage::Prepared {
            dir: dir.clone(),
            done: done.clone(),
        }),
        Event::Generation(s) => out.push(ToPage::Generation(s.clone())),
        Event::Best(b) => out.push(ToPage::Best {
            generation: b.generation,
            individual: b.individual,
            chromosome: b.chromosome,
            fitness: b.fitness,
        }),
        Event::Population(p) => out.push(ToPage::Population((**p).clone())),
        Event::State(s) => out.push(ToPage::State(*s)),
        Event::Error(m) => out.push(ToPage::Error(m.clone())),
    }
    // The files change with a prepared run and with each generation; the checkpoint
    // (the largest, rewritten every generation) is the runner's alone, and after a
    // generation the history files go as the rows it appended.
    match (e, files) {
        (Event::Prepared { .. }, Some(f)) => out.push(ToPage::Files(f.without(CHECKPOINT))),
        (Event::Generation(s), Some(f)) => {
            let mut leave = vec![CHECKPOINT];
            leave.extend(HISTORY_FILES);
            out.push(ToPage::Files(f.without_all(&leave)));
            // The files are as they are now, which may be past this event's generation:
            // its own rows go, and the page appends each only where it is the next.
            let rows = HISTORY_FILES
                .iter()
                .filter_map(|&n| Some((n.to_string(), f.row_of(n, s.generation)?)))
                .collect();
            out.push(ToPage::HistoryRows(s.generation, rows));
        }
        _ => {}
    }
    out
}

/// What the page keeps of its worker's run: the run's files and its problem (from the
/// files, as the worker's runner read them), to turn messages back into [`Event`]s.
#[derive(Debug, Default)]
pub struct PageSide {
    files: Option<RunFiles>,
    problem: Option<Arc<Problem>>,
    /// A prepare waiting for the files that follow it.
    prepared: Option<(PathBuf, Vec<Summary>)>,
}

impl PageSide {
    /// The run's files as last sent.
    pub fn files(&self) -> Option<&RunFiles> {
        self.files.as_ref()
    }

    /// The events a message stands for (none, one, or a prepare once its files are in).
    pub fn receive(&mut self, m: ToPage) -> Vec<Event> {
        match m {
            ToPage::Ready => Vec::new(),
            ToPage::Prepared { dir, done } => {
                self.prepared = Some((dir, done));
                self.problem = None;
                Vec::new()
            }
            ToPage::Files(f) => {
                let mut out = Vec::new();
                if self.problem.is_none() {
                    match f.inputs().and_then(|i| problem_of(&i)) {
                        Ok(p) => self.problem = Some(Arc::new(p)),
                        Err(e) => out.push(Event::Error(e.to_string())),
                    }
                }
                let mut f = f;
                if let Some(old) = self.files.take() {
                    f.keep_from(old, &HISTORY_FILES);
                }
                self.files = Some(f);
                if let (Some((dir, done)), Some(problem)) = (self.prepared.take(), &self.problem) {
                    // The worker keeps its generations to itself: the page's traces start
                    // from what they evolve again.
                    out.push(Event::Prepared {
                        dir,
                        problem: problem.clone(),
                        done,
                        snapshots: Arc::default(),
                    });
                }
                out
            }
            ToPage::HistoryRows(g, rows) => {
                if let Some(f) = &mut self.files {
                    for (name, row) in rows {
                        f.append_row_of(&name, g, &row);
                    }
                }
                Vec::new()
            }
            ToPage::Generation(s) => vec![Event::Generation(s)],
            ToPage::Best {
                generation,
                individual,
                chromosome,
                fitness,
            } => {
                let Some(p) = &self.problem else {
                    return vec![Event::Error("a best design before its run".into())];
                };
                let design = chromosome.decode();
                vec![Event::Best(Arc::new(BestDesign {
                    generation,
                    individual,
                    chromosome,
                    design,
                    fitness,
                    trials: p.record_training_trials(generation, individual, &design),
                }))]
            }
            ToPage::Population(p) => vec![Event::Population(Arc::new(p))],
            ToPage::State(s) => vec![Event::State(s)],
            ToPage::Error(m) => vec![Event::Error(m)],
        }
    }
}

#[cfg(target_arch = "wasm32")]
pub(crate) use glue::SliceLoop;
#[cfg(target_arch = "wasm32")]
pub use glue::{run_worker_scope, Remote};

#[cfg(test)]
mod tests {
    use std::sync::mpsc::channel;

    use super::*;
    use crate::app::worker::Worker;
    use crate::experiment::{load_environment, ExperimentConfig};

    /// A run in the worker, its events sent as the page receives them (JSON, both ways),
    /// turned back into events by the page's side: the same summaries, the same prepared
    /// problem, and the best designs' trials recorded by the page equal the worker's own,
    /// step for step; the page's files equal the worker's.
    #[test]
    fn the_page_side_rebuilds_the_workers_events_exactly() {
        let mut config = ExperimentConfig::shipped();
        config.ga.generations = 3;
        config.ga.population = 24;
        let env = load_environment("double-ridge", &config).unwrap();
        let spec = RunSpec {
            config,
            env,
            out: "page-run".into(),
            pause_at: None,
            extend_to: None,
            in_memory: true,
        };
        let (etx, erx) = channel();
        let mut w = Worker::new(spec.clone(), etx, Box::new(|| {}));
        let init: ToWorker =
            serde_json::from_str(&serde_json::to_string(&ToWorker::Init(Box::new(spec))).unwrap())
                .unwrap();
        assert!(matches!(init, ToWorker::Init(_)));
        let start = serde_json::to_string(&ToWorker::Command(Command::Start)).unwrap();
        let ToWorker::Command(c) = serde_json::from_str(&start).unwrap() else {
            panic!("a command")
        };
        w.handle_command(c);
        w.handle_command(Command::WantPopulation(true));
        let mut page = PageSide::default();
        let (mut sent, mut got) = (Vec::new(), Vec::new());
        for _ in 0..10_000 {
            if w.wants_time().is_none() {
                break;
            }
            w.evolve_for(std::time::Duration::from_millis(5));
            while let Ok(e) = erx.try_recv() {
                for m in to_page(&e, w.files()) {
                    let text = serde_json::to_string(&m).unwrap();
                    got.extend(page.receive(serde_json::from_str(&text).unwrap()));
                }
                sent.push(e);
            }
        }
        assert!(w.wants_time().is_none(), "the run finished");
        assert_eq!(sent.len(), got.len(), "one event for each");
        let mut bests = 0;
        for (a, b) in sent.iter().zip(&got) {
            match (a, b) {
                (
                    Event::Prepared {
                        problem: p,
                        done: d,
                        dir,
                        ..
                    },
                    Event::Prepared {
                        problem: q,
                        done: e,
                        dir: f,
                        ..
                    },
                ) => {
                    assert_eq!((d, dir), (e, f));
                    assert_eq!(format!("{p:?}"), format!("{q:?}"), "the same problem");
                }
                (Event::Generation(s), Event::Generation(t)) => assert_eq!(s, t),
                (Event::Best(x), Event::Best(y)) => {
                    assert_eq!(x.chromosome, y.chromosome);
                    assert_eq!(x.fitness.to_bits(), y.fitness.to_bits());
                    assert_eq!(x.trials, y.trials, "the same trials, step for step");
                    bests += 1;
                }
                (Event::Population(x), Event::Population(y)) => assert_eq!(x.paths, y.paths),
                (Event::State(x), Event::State(y)) => assert_eq!(x, y),
                (x, y) => panic!("{x:?} became {y:?}"),
            }
        }
        assert_eq!(bests, 3, "a best per generation");
        let all = w.files().expect("the run is in memory");
        assert!(
            all.get(CHECKPOINT).is_some(),
            "the worker's run has its checkpoint"
        );
        assert_eq!(
            page.files(),
            Some(&all.without(CHECKPOINT)),
            "the page's copy of the run's files, all but the checkpoint"
        );
        assert_eq!(
            page.files()
                .and_then(|f| f.get("generations.csv"))
                .map(|c| c.lines().count()),
            Some(4)
        );
    }
}

/// The browser's side of it: the worker scope's loop and the page's handle.
#[cfg(target_arch = "wasm32")]
mod glue {
    use std::cell::{Cell, RefCell};
    use std::collections::VecDeque;
    use std::rc::{Rc, Weak};
    use std::sync::mpsc::{channel, Receiver, Sender};
    use std::time::Duration;

    use wasm_bindgen::closure::Closure;
    use wasm_bindgen::{JsCast, JsValue};

    use super::{to_page, PageSide, ToPage, ToWorker};
    use crate::app::worker::{Command, Event, RunSpec, Worker};
    use crate::experiment::run::RunFiles;

    /// How long the Web Worker evolves between two looks at its messages.
    const WORKER_SLICE: Duration = Duration::from_millis(50);

    fn post_from_scope(m: &ToPage) {
        let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
        if let Ok(text) = serde_json::to_string(m) {
            let _ = scope.post_message(&JsValue::from_str(&text));
        }
    }

    /// `setTimeout(cb, ms)` on whichever global this runs under (the page's window or a
    /// worker's scope: both have it); false where it could not be called.
    fn set_timeout(cb: &JsValue, ms: i32) -> bool {
        let global = js_sys::global();
        js_sys::Reflect::get(&global, &JsValue::from_str("setTimeout"))
            .ok()
            .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
            .is_some_and(|f| f.call2(&global, cb, &JsValue::from(ms)).is_ok())
    }

    /// The GA's [`Worker`] evolving in slices of `budget`, each a `setTimeout` turn of the
    /// event loop it lives on, for as long as it has work ([`Worker::wants_time`]); it
    /// stops when idle and [`SliceLoop::kick`] starts it again after a command. Serves the
    /// Web Worker (where `after` posts the slice's events to the page) and, where a browser
    /// has no module workers, the page's own thread between frames. A slice that finds the
    /// worker borrowed (a frame reading the run's files) tries again next turn; the loop
    /// holds only a weak reference, so dropping its owner ends it.
    pub(crate) struct SliceLoop {
        state: RefCell<(Worker, Receiver<Command>)>,
        budget: Duration,
        after: Box<dyn Fn(&Worker)>,
        scheduled: Cell<bool>,
    }

    impl SliceLoop {
        /// A loop over `worker` taking its commands from `commands`; `after` runs after
        /// every slice.
        pub(crate) fn new(
            worker: Worker,
            commands: Receiver<Command>,
            budget: Duration,
            after: impl Fn(&Worker) + 'static,
        ) -> Rc<Self> {
            Rc::new(Self {
                state: RefCell::new((worker, commands)),
                budget,
                after: Box::new(after),
                scheduled: Cell::new(false),
            })
        }

        /// Applies the commands sent so far and evolves for up to `budget`; returns the
        /// wait before the next slice, or `None` when there is nothing to do until the
        /// next command (`Some(0)` also when the worker was busy).
        pub(crate) fn pump(&self, budget: Duration) -> Option<Duration> {
            let Ok(mut state) = self.state.try_borrow_mut() else {
                return Some(Duration::ZERO);
            };
            let (w, commands) = &mut *state;
            while let Ok(c) = commands.try_recv() {
                w.handle_command(c);
            }
            w.evolve_for(budget);
            (self.after)(w);
            w.wants_time()
        }

        /// `f` of the worker, unless a slice holds it.
        pub(crate) fn with_worker<R>(&self, f: impl FnOnce(&Worker) -> R) -> Option<R> {
            self.state.try_borrow().ok().map(|s| f(&s.0))
        }

        /// Schedules a slice now if none is scheduled (after a command).
        pub(crate) fn kick(self: &Rc<Self>) {
            if !self.scheduled.get() {
                schedule(Rc::downgrade(self), Duration::ZERO);
            }
        }
    }

    fn schedule(this: Weak<SliceLoop>, after: Duration) {
        let Some(strong) = this.upgrade() else { return };
        strong.scheduled.set(true);
        let slice = Closure::once_into_js(move || {
            let Some(l) = this.upgrade() else { return };
            l.scheduled.set(false);
            if let Some(wait) = l.pump(l.budget) {
                schedule(this, wait);
            }
        });
        let ms = i32::try_from(after.as_millis()).unwrap_or(i32::MAX);
        if !set_timeout(&slice, ms) {
            strong.scheduled.set(false);
        }
    }

    /// Runs in the Web Worker: waits for the page's run, then evolves it in slices while
    /// there is work, posting what happens after each.
    pub fn run_worker_scope() {
        let running: Rc<RefCell<Option<(Rc<SliceLoop>, Sender<Command>)>>> = Rc::default();
        let r = running.clone();
        let on_message =
            Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
                let Some(text) = e.data().as_string() else {
                    return;
                };
                match serde_json::from_str::<ToWorker>(&text) {
                    Ok(ToWorker::Init(spec)) => {
                        let (ctx, crx) = channel();
                        let (etx, erx) = channel();
                        let worker = Worker::new(*spec, etx, Box::new(|| {}));
                        let post = move |w: &Worker| {
                            while let Ok(e) = erx.try_recv() {
                                for m in to_page(&e, w.files()) {
                                    post_from_scope(&m);
                                }
                            }
                        };
                        *r.borrow_mut() =
                            Some((SliceLoop::new(worker, crx, WORKER_SLICE, post), ctx));
                    }
                    Ok(ToWorker::Command(c)) => {
                        if let Some((l, commands)) = r.borrow().as_ref() {
                            let _ = commands.send(c);
                            l.kick();
                        }
                    }
                    Err(e) => post_from_scope(&ToPage::Error(format!("page message: {e}"))),
                }
            });
        let global: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
        global.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        on_message.forget();
        post_from_scope(&ToPage::Ready);
    }

    /// The page's handle on its worker: commands go out as JSON (held until the worker is
    /// ready), messages come in and become [`Event`]s.
    pub struct Remote {
        worker: web_sys::Worker,
        inbox: Rc<RefCell<VecDeque<String>>>,
        ready: Rc<Cell<bool>>,
        held: RefCell<Vec<String>>,
        side: RefCell<PageSide>,
        /// Events received but not yet taken one at a time ([`Remote::next_event`]).
        queue: RefCell<VecDeque<Event>>,
        _on_message: Closure<dyn FnMut(web_sys::MessageEvent)>,
    }

    impl Remote {
        /// Starts `worker.js` (beside the page). Fails where the browser has no module
        /// workers (the page then evolves on its own thread).
        pub fn start() -> Result<web_sys::Worker, String> {
            let opts = web_sys::WorkerOptions::new();
            opts.set_type(web_sys::WorkerType::Module);
            web_sys::Worker::new_with_options("./worker.js", &opts)
                .map_err(|e| format!("cannot start the page's GA worker: {e:?}"))
        }

        /// The handle on a started worker, preparing `spec`; `wake` is called on every
        /// message (the page's repaint).
        pub fn new(worker: web_sys::Worker, spec: RunSpec, wake: impl Fn() + 'static) -> Self {
            let inbox: Rc<RefCell<VecDeque<String>>> = Rc::default();
            let ready = Rc::new(Cell::new(false));
            let (i, r) = (inbox.clone(), ready.clone());
            let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(
                move |e: web_sys::MessageEvent| {
                    if let Some(text) = e.data().as_string() {
                        i.borrow_mut().push_back(text);
                        r.set(true);
                    }
                    wake();
                },
            );
            worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
            let remote = Self {
                worker,
                inbox,
                ready,
                held: RefCell::new(Vec::new()),
                side: RefCell::default(),
                queue: RefCell::default(),
                _on_message: on_message,
            };
            remote.post(&ToWorker::Init(Box::new(spec)));
            remote
        }

        fn post(&self, m: &ToWorker) {
            let Ok(text) = serde_json::to_string(m) else {
                return;
            };
            self.held.borrow_mut().push(text);
            self.release();
        }

        /// Sends what was held once the worker listens.
        fn release(&self) {
            if !self.ready.get() {
                return;
            }
            for text in self.held.borrow_mut().drain(..) {
                let _ = self.worker.post_message(&JsValue::from_str(&text));
            }
        }

        /// Sends a command.
        pub fn send(&self, c: Command) {
            self.post(&ToWorker::Command(c));
        }

        /// The next event, if one came (tests and headless drivers).
        pub fn next_event(&self) -> Option<Event> {
            let more = self.drain();
            let mut q = self.queue.borrow_mut();
            q.extend(more);
            q.pop_front()
        }

        /// The events received since the last call.
        pub fn drain(&self) -> Vec<Event> {
            self.release();
            let mut out: Vec<Event> = self.queue.borrow_mut().drain(..).collect();
            let mut side = self.side.borrow_mut();
            while let Some(text) = self.inbox.borrow_mut().pop_front() {
                match serde_json::from_str::<ToPage>(&text) {
                    Ok(m) => out.extend(side.receive(m)),
                    Err(e) => out.push(Event::Error(format!("worker message: {e}"))),
                }
            }
            out
        }

        /// The run's files as the worker last sent them.
        pub fn with_files<R>(&self, f: impl FnOnce(&RunFiles) -> R) -> Option<R> {
            self.side.borrow().files().map(f)
        }
    }

    impl Drop for Remote {
        fn drop(&mut self) {
            self.worker.terminate();
        }
    }
}
