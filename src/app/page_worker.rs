//! The page's GA in a Web Worker of its own: the page's thread only draws, and the GA runs
//! flat out on another core whatever the frame rate (issue 24: with the GA in slices on the
//! page's thread, a CPU-drawn page evolved 6 generations a second; the drawing took most
//! of the thread).
//!
//! The worker is the same module (`hexevo.js` loaded by `worker.js`): its start function
//! sees no `window` and runs [`crate::app::worker::scope::run_worker_scope`] instead of
//! the studio. It holds the very
//! [`Worker`](super::worker) the desktop runs on a thread, with the run in memory, and
//! talks to the page in JSON strings ([`ToWorker`], [`ToPage`]). What crosses is small and
//! exact: commands, generation summaries, the run's files after each generation, and a
//! generation's best as (generation, index, bits, fitness). The page rebuilds the best's
//! training trials from the run's own problem with the same keyed draws the worker uses
//! ([`PageSide`]), so what it replays is exactly what the GA evaluated (tested natively
//! against the worker's own events).

use std::cell::RefCell;
use std::collections::VecDeque;
use std::path::PathBuf;
use std::rc::Rc;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::platform::WebWorker;
use super::worker::messages::{BestDesign, Command, Event, PopulationPaths, RunSpec, RunState};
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

/// The script a page starts its GA worker from (beside the page).
pub const WORKER_SCRIPT: &str = "./worker.js";

/// The page's handle on its GA's Web Worker: commands go out as JSON (held until the
/// worker is ready), messages come in and become [`Event`]s.
pub struct RemoteRun {
    worker: WebWorker,
    held: RefCell<Vec<String>>,
    side: RefCell<PageSide>,
    /// Events received but not yet taken one at a time ([`RemoteRun::next_event`]).
    queue: RefCell<VecDeque<Event>>,
}

impl RemoteRun {
    /// Starts the GA's Web Worker ([`WORKER_SCRIPT`]) preparing `spec`; `wake` is called
    /// on every message (the page's repaint). Where there is none to start (the desktop,
    /// a browser without module workers) `wake` comes back: the worker runs here.
    pub fn start(spec: &RunSpec, wake: Box<dyn Fn() + Send>) -> Result<Self, Box<dyn Fn() + Send>> {
        let wake = std::rc::Rc::new(wake);
        let w = wake.clone();
        let Ok(worker) = WebWorker::start(WORKER_SCRIPT, move || w()) else {
            return Err(Rc::try_unwrap(wake).unwrap_or_else(|_| Box::new(|| {})));
        };
        let remote = Self {
            worker,
            held: RefCell::new(Vec::new()),
            side: RefCell::default(),
            queue: RefCell::default(),
        };
        remote.post(&ToWorker::Init(Box::new(spec.clone())));
        Ok(remote)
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
        if !self.worker.heard() {
            return;
        }
        for text in self.held.borrow_mut().drain(..) {
            self.worker.post(&text);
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
        for text in self.worker.take_messages() {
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
