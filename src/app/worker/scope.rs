//! The GA's side of the page's Web Worker: the worker scope's loop. The very `Worker`
//! the desktop runs on a thread, with the run in memory, evolving in slices on the Web
//! Worker's event loop and posting its events to the page as [`ToPage`] messages (which
//! [`crate::app::page_worker::RemoteRun`] turns back into events on the page's side).

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::mpsc::{channel, Receiver};
use std::time::Duration;

use super::messages::{Command, Event};
use super::Worker;
use crate::app::page_worker::{to_page, ToPage, ToWorker};
use crate::app::platform::{scope, Background, Work};

/// How long the Web Worker evolves between two looks at its messages.
const WORKER_SLICE: Duration = Duration::from_millis(50);

/// The GA's [`Worker`] in the Web Worker: after each slice, what it sent goes to the page.
struct ScopeWork {
    worker: Worker,
    events: Receiver<Event>,
}

impl ScopeWork {
    fn post(m: &ToPage) {
        if let Ok(text) = serde_json::to_string(m) {
            scope::post(&text);
        }
    }
}

impl Work for ScopeWork {
    type Command = Command;

    fn handle(&mut self, c: Command) -> bool {
        Work::handle(&mut self.worker, c);
        // The page ends its worker by terminating it.
        true
    }

    fn work(&mut self, budget: Option<Duration>, interrupted: &mut dyn FnMut() -> bool) {
        self.worker.work(budget, interrupted);
        while let Ok(e) = self.events.try_recv() {
            for m in to_page(&e, self.worker.files()) {
                Self::post(&m);
            }
        }
    }

    fn wants_time(&self) -> Option<Duration> {
        Work::wants_time(&self.worker)
    }
}

/// Runs in the Web Worker: waits for the page's run, then evolves it in slices while
/// there is work, posting what happens after each.
pub fn run_worker_scope() {
    let running: Rc<RefCell<Option<Background<ScopeWork>>>> = Rc::default();
    let r = running.clone();
    scope::listen(move |text| match serde_json::from_str::<ToWorker>(&text) {
        Ok(ToWorker::Init(spec)) => {
            let (etx, erx) = channel();
            let work = ScopeWork {
                worker: Worker::new(*spec, etx, Box::new(|| {})),
                events: erx,
            };
            match Background::start("hexevo-evolution", work) {
                Ok(b) => *r.borrow_mut() = Some(b.in_slices(WORKER_SLICE)),
                Err(e) => ScopeWork::post(&ToPage::Error(format!("cannot start the GA: {e}"))),
            }
        }
        Ok(ToWorker::Command(c)) => {
            if let Some(b) = r.borrow().as_ref() {
                b.send(c);
                b.kick();
            }
        }
        Err(e) => ScopeWork::post(&ToPage::Error(format!("page message: {e}"))),
    });
    ScopeWork::post(&ToPage::Ready);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::page_worker::PageSide;
    use crate::app::worker::messages::RunSpec;
    use crate::experiment::run::CHECKPOINT;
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
        Work::handle(&mut w, c);
        Work::handle(&mut w, Command::WantPopulation(true));
        let mut page = PageSide::default();
        let (mut sent, mut got) = (Vec::new(), Vec::new());
        for _ in 0..10_000 {
            if w.wants_time().is_none() {
                break;
            }
            w.work(Some(Duration::from_millis(5)), &mut || false);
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
