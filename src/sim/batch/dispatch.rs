//! Where a batch's jobs come from and go ([`Feed`]), and the kernel compiled once per
//! path: `drive` picks the `#[target_feature]` copy the caller checked is available.

use std::sync::atomic::{AtomicUsize, Ordering};

use super::lanes::{any, Ctx, Lanes};
use super::{Job, Path};
use crate::sim::trial::TrialOutcome;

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

/// Runs the kernel compiled for `path` (which the caller checked is available).
pub(super) fn drive(ctx: &Ctx, jobs: &[Job], feed: &mut dyn Feed, path: Path) {
    match path {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: callers run only paths whose CPU features `Path::available` detected.
        Path::Avx512 => unsafe { drive_avx512(ctx, jobs, feed) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Path::Avx2 => unsafe { drive_avx2(ctx, jobs, feed) },
        _ => drive_lanes::<4>(ctx, jobs, feed),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx512bw")]
fn drive_avx512(ctx: &Ctx, jobs: &[Job], feed: &mut dyn Feed) {
    drive_lanes::<16>(ctx, jobs, feed)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn drive_avx2(ctx: &Ctx, jobs: &[Job], feed: &mut dyn Feed) {
    drive_lanes::<16>(ctx, jobs, feed)
}

/// The batch loop: fill every lane, step them all, hand in finished trials and refill.
#[inline(always)]
fn drive_lanes<const W: usize>(c: &Ctx, jobs: &[Job], feed: &mut dyn Feed) {
    let mut lanes = Lanes::<W>::new(c.env.blocks.len());
    for l in 0..W {
        lanes.fill(l, c, jobs, feed);
    }
    while any(&lanes.live) {
        let finished = lanes.step(c);
        if any(&finished) {
            for (l, &f) in finished.iter().enumerate() {
                if f {
                    feed.done(lanes.job[l], lanes.outcome(l, c.world));
                    lanes.fill(l, c, jobs, feed);
                }
            }
        }
    }
}
