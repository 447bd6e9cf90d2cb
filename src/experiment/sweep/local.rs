//! The local executor: every task of a sweep on this machine's cores.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::{SweepDir, TaskEntry, TaskOutcome};
use crate::error::{Error, Result};
use crate::experiment::run::Progress;

/// What the local executor reports as tasks start and end.
#[derive(Clone, Debug)]
pub enum SweepEvent<'a> {
    /// A task started.
    Started(&'a TaskEntry),
    /// A task ended (or was already done).
    Finished(&'a TaskEntry, &'a TaskOutcome),
    /// Another process writes the task's run (the error's line names its pid): skipped.
    Held(&'a TaskEntry, &'a Error),
    /// A task failed.
    Failed(&'a TaskEntry, &'a Error),
}

struct StopFlag<'a>(&'a AtomicBool);
impl Progress for StopFlag<'_> {
    fn should_stop(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Counts of a local execution.
#[derive(Clone, Debug, Default)]
pub struct LocalSummary {
    /// Tasks finished by this execution.
    pub ran: usize,
    /// Tasks that were already done.
    pub skipped: usize,
    /// Tasks that failed.
    pub failed: usize,
    /// Tasks skipped because another process writes their run ("running elsewhere"), in
    /// index order.
    pub held: Vec<TaskEntry>,
    /// Whether it was stopped before every task ran.
    pub interrupted: bool,
}

/// Runs every task of the sweep on this machine: `jobs` whole runs at once, taken in index
/// order as workers free up, all on one shared rayon pool of `jobs x threads` threads. Each
/// run's evaluation is parallel over that pool, so when fewer runs than workers are left
/// (the tail of a sweep) the idle threads help the last runs instead of waiting: measured
/// on 5 runs with 2 jobs, 185-191% CPU against 169-170% with a pool of 1 per run. Neither
/// the pool nor the order changes any result. `stop` ends it after each running run's
/// current generation (checkpointed).
pub fn run_local(
    sweep: &SweepDir,
    jobs: usize,
    threads: usize,
    stop: &AtomicBool,
    on_event: &(dyn Fn(SweepEvent<'_>) + Sync),
) -> Result<LocalSummary> {
    let next = AtomicUsize::new(0);
    let ran = AtomicUsize::new(0);
    let skipped = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let held = std::sync::Mutex::new(Vec::new());
    let jobs = jobs.clamp(1, sweep.len().max(1));
    let n = jobs.saturating_mul(threads.max(1));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| Error::input(format!("cannot start {n} threads: {e}")))?;
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                if stop.load(Ordering::Relaxed) {
                    return;
                }
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(t) = sweep.list.tasks.get(i) else {
                    return;
                };
                on_event(SweepEvent::Started(t));
                match pool.install(|| sweep.run_task(i, &mut StopFlag(stop))) {
                    Ok(o) => {
                        if o.skipped {
                            skipped.fetch_add(1, Ordering::Relaxed);
                        } else {
                            ran.fetch_add(1, Ordering::Relaxed);
                        }
                        on_event(SweepEvent::Finished(t, &o));
                    }
                    Err(Error::Interrupted(_)) => return,
                    Err(e @ Error::Busy(_)) => {
                        held.lock().expect("held list").push(t.clone());
                        on_event(SweepEvent::Held(t, &e));
                    }
                    Err(e) => {
                        failed.fetch_add(1, Ordering::Relaxed);
                        on_event(SweepEvent::Failed(t, &e));
                    }
                }
            });
        }
    });
    let mut held = held.into_inner().expect("held list");
    held.sort_by_key(|t| t.index);
    Ok(LocalSummary {
        ran: ran.into_inner(),
        skipped: skipped.into_inner(),
        failed: failed.into_inner(),
        held,
        interrupted: stop.load(Ordering::Relaxed),
    })
}
