//! A batch's jobs ([`Job`]: a design and its trial's key) and where the lanes take them
//! from and leave their outcomes ([`Feed`]): in order on the calling thread
//! ([`Sequential`]), or from a counter shared by the pool's threads ([`Shared`]). Apart
//! from the lanes and the dispatch so that both read them without reading each other.

use std::sync::atomic::{AtomicUsize, Ordering};

use crate::sim::sensor::Design;
use crate::sim::trial::{TrialKey, TrialOutcome};

/// One trial to run: a design and the key of its random draws.
#[derive(Clone, Copy, Debug)]
pub struct Job<'a> {
    /// The robot.
    pub design: &'a Design,
    /// Its trial's key.
    pub key: TrialKey,
}

/// Where a batch takes its jobs from and leaves its outcomes.
pub(super) trait Feed {
    /// The index of the next pending job, if any.
    fn next(&mut self, len: usize) -> Option<usize>;
    /// Job `job` ended with `outcome`.
    fn done(&mut self, job: usize, outcome: TrialOutcome);
}

pub(super) struct Sequential {
    pub(super) next: usize,
    pub(super) out: Vec<Option<TrialOutcome>>,
}

impl Feed for Sequential {
    fn next(&mut self, len: usize) -> Option<usize> {
        (self.next < len).then(|| {
            self.next += 1;
            self.next - 1
        })
    }
    fn done(&mut self, job: usize, outcome: TrialOutcome) {
        self.out[job] = Some(outcome);
    }
}

pub(super) struct Shared<'a> {
    pub(super) next: &'a AtomicUsize,
    pub(super) len: usize,
    pub(super) out: Vec<(usize, TrialOutcome)>,
}

impl Feed for Shared<'_> {
    fn next(&mut self, _len: usize) -> Option<usize> {
        let i = self.next.fetch_add(1, Ordering::Relaxed);
        (i < self.len).then_some(i)
    }
    fn done(&mut self, job: usize, outcome: TrialOutcome) {
        self.out.push((job, outcome));
    }
}
