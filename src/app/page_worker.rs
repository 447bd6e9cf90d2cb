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
use crate::experiment::run::{problem as problem_of, RunFiles};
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
    /// The run's files as they are now (after a prepare or a generation).
    Files(RunFiles),
}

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
    // The files change with a prepared run and with each generation.
    if matches!(e, Event::Prepared { .. } | Event::Generation(_)) {
        if let Some(f) = files {
            out.push(ToPage::Files(f.clone()));
        }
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
                self.files = Some(f);
                if let (Some((dir, done)), Some(problem)) = (self.prepared.take(), &self.problem) {
                    out.push(Event::Prepared {
                        dir,
                        problem: problem.clone(),
                        done,
                    });
                }
                out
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
                    },
                    Event::Prepared {
                        problem: q,
                        done: e,
                        dir: f,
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
        assert_eq!(
            page.files(),
            w.files(),
            "the page's copy of the run's files"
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
    use std::rc::Rc;
    use std::sync::mpsc::{channel, Receiver};
    use std::time::Duration;

    use wasm_bindgen::closure::Closure;
    use wasm_bindgen::{JsCast, JsValue};

    use super::{to_page, PageSide, ToPage, ToWorker};
    use crate::app::worker::{Command, Event, RunSpec, Worker};
    use crate::experiment::run::RunFiles;

    /// How long the worker evolves between two looks at its messages.
    const WORKER_SLICE: Duration = Duration::from_millis(50);

    fn post_from_scope(m: &ToPage) {
        let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
        if let Ok(text) = serde_json::to_string(m) {
            let _ = scope.post_message(&JsValue::from_str(&text));
        }
    }

    fn set_timeout(cb: &JsValue, ms: i32) -> bool {
        let scope: web_sys::WorkerGlobalScope = js_sys::global().unchecked_into();
        scope
            .set_timeout_with_callback_and_timeout_and_arguments_0(cb.unchecked_ref(), ms)
            .is_ok()
    }

    /// The worker scope's state: the GA's worker, its events, and whether a slice is due.
    struct Scope {
        worker: RefCell<Option<(Worker, Receiver<Event>)>>,
        scheduled: Cell<bool>,
    }

    /// Runs in the Web Worker: listens for the page's messages, evolves in slices while
    /// there is work, and posts what happens.
    pub fn run_worker_scope() {
        let scope = Rc::new(Scope {
            worker: RefCell::new(None),
            scheduled: Cell::new(false),
        });
        let s = scope.clone();
        let on_message =
            Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
                let Some(text) = e.data().as_string() else {
                    return;
                };
                match serde_json::from_str::<ToWorker>(&text) {
                    Ok(ToWorker::Init(spec)) => {
                        let (etx, erx) = channel();
                        *s.worker.borrow_mut() =
                            Some((Worker::new(*spec, etx, Box::new(|| {})), erx));
                    }
                    Ok(ToWorker::Command(c)) => {
                        if let Some((w, _)) = s.worker.borrow_mut().as_mut() {
                            w.handle_command(c);
                        }
                    }
                    Err(e) => post_from_scope(&ToPage::Error(format!("page message: {e}"))),
                }
                flush(&s);
                kick(&s);
            });
        let global: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
        global.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        on_message.forget();
        post_from_scope(&ToPage::Ready);
    }

    /// Posts the worker's events (with the run's files where they changed).
    fn flush(s: &Scope) {
        let w = s.worker.borrow();
        let Some((w, events)) = w.as_ref() else {
            return;
        };
        while let Ok(e) = events.try_recv() {
            for m in to_page(&e, w.files()) {
                post_from_scope(&m);
            }
        }
    }

    fn kick(s: &Rc<Scope>) {
        if s.scheduled.get() {
            return;
        }
        let wait = match s.worker.borrow().as_ref() {
            Some((w, _)) => w.wants_time(),
            None => None,
        };
        let Some(wait) = wait else { return };
        s.scheduled.set(true);
        let again = s.clone();
        let slice = Closure::once_into_js(move || {
            again.scheduled.set(false);
            if let Some((w, _)) = again.worker.borrow_mut().as_mut() {
                w.evolve_for(WORKER_SLICE);
            }
            flush(&again);
            kick(&again);
        });
        let ms = i32::try_from(wait.as_millis()).unwrap_or(i32::MAX);
        if !set_timeout(&slice, ms) {
            s.scheduled.set(false);
        }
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
