//! Evaluated generations kept for going back in a run: what makes a trace of a late
//! generation (the studio's generation view, [`Problem::trace_generation_from`]) cost a few
//! generations instead of the whole run.
//!
//! **Why this works.** Generation `g + 1` is a pure function of generation `g` (its
//! population and evaluations) and the problem: every draw is keyed by seed, generation and
//! index ([`Problem::next_generation`]). So any kept generation is as good a start as
//! generation 0, and evolving on from it gives the run's own generations, bit for bit.
//!
//! **What is kept.** Every [`Snapshots::every`]-th generation (16 by default: 33 of a
//! 512-generation run, about 14 kB each at population 256) and the two latest offered, so
//! the generation a run just made and the one before it are traced at once and any other in
//! at most `every - 1` generations evolved again.

use std::collections::BTreeMap;
use std::sync::Mutex;

use super::breeding::GenerationTrace;
use super::evolution::{Generation, Problem};

/// The spacing of kept generations unless told otherwise.
pub const DEFAULT_EVERY: u32 = 16;

/// Evaluated generations of one run, kept every [`Snapshots::every`] generations and the
/// two latest.
#[derive(Clone, Debug)]
pub struct Snapshots {
    every: u32,
    kept: BTreeMap<u32, Generation>,
    latest: [Option<u32>; 2],
}

impl Default for Snapshots {
    fn default() -> Self {
        Self::new(DEFAULT_EVERY)
    }
}

impl Snapshots {
    /// None kept yet; every `every`-th generation will be (at least 1).
    pub fn new(every: u32) -> Self {
        Self {
            every: every.max(1),
            kept: BTreeMap::new(),
            latest: [None, None],
        }
    }

    /// The spacing of kept generations.
    pub fn every(&self) -> u32 {
        self.every
    }

    /// Offers an evaluated generation: kept if its index is a multiple of the spacing or
    /// it is one of the two latest offered (the older latest is dropped unless it is on the
    /// spacing). The caller offers generations of one run only.
    pub fn offer(&mut self, g: &Generation) {
        if self.kept.contains_key(&g.index) {
            return;
        }
        let newest = self.latest.iter().flatten().copied().max();
        if newest.is_some_and(|n| g.index < n) && g.index % self.every != 0 {
            return; // an older generation off the spacing: not worth keeping
        }
        self.kept.insert(g.index, g.clone());
        if newest.is_none_or(|n| g.index > n) {
            let dropped = self.latest[0];
            self.latest = [self.latest[1], Some(g.index)];
            if let Some(d) = dropped {
                if d % self.every != 0 && !self.latest.contains(&Some(d)) {
                    self.kept.remove(&d);
                }
            }
        }
    }

    /// The kept generation closest to `g` from below (`g` itself if kept).
    pub fn nearest(&self, g: u32) -> Option<&Generation> {
        self.kept.range(..=g).next_back().map(|(_, gen)| gen)
    }

    /// The indices kept, in order.
    pub fn indices(&self) -> Vec<u32> {
        self.kept.keys().copied().collect()
    }
}

impl Problem {
    /// Generation `g` of this problem's run, evolved on from the nearest generation kept in
    /// `snapshots` (from generation 0 if none is), offering every generation it makes: the
    /// same generation, bit for bit, as [`Problem::regenerate`]. The lock is held only to
    /// read or offer, never while evolving, so a run can offer its generations meanwhile.
    pub fn regenerate_from(&self, snapshots: &Mutex<Snapshots>, g: u32) -> Generation {
        let mut gen = self.regenerate_start(snapshots, g);
        while gen.index < g {
            gen = self.regenerate_step(snapshots, Some(&gen), g);
        }
        gen
    }

    /// One step of [`Problem::regenerate_from`] towards generation `g`: with `at` `None`,
    /// the start (the kept generation nearest `g` from below, or generation 0 evaluated);
    /// else the generation after `at`, offered to `snapshots`. For work done a step at a
    /// time (a page's trace, a few milliseconds a frame).
    pub fn regenerate_step(
        &self,
        snapshots: &Mutex<Snapshots>,
        at: Option<&Generation>,
        g: u32,
    ) -> Generation {
        match at {
            None => self.regenerate_start(snapshots, g),
            Some(at) => {
                let next = self.next_generation(at);
                lock(snapshots).offer(&next);
                next
            }
        }
    }

    fn regenerate_start(&self, snapshots: &Mutex<Snapshots>, g: u32) -> Generation {
        let start = lock(snapshots).nearest(g).cloned();
        start.unwrap_or_else(|| {
            let first = self.first_generation();
            lock(snapshots).offer(&first);
            first
        })
    }

    /// [`Problem::trace_generation`] starting from the generations kept in `snapshots`
    /// instead of generation 0: the same trace, in at most `every - 1` generations evolved
    /// again once the run's generations were offered; `None` for generation 0.
    pub fn trace_generation_from(
        &self,
        snapshots: &Mutex<Snapshots>,
        g: u32,
    ) -> Option<GenerationTrace> {
        let before = g.checked_sub(1)?;
        let prev = self.regenerate_from(snapshots, before);
        Some(self.trace_of(prev, g))
    }
}

/// The lock, whether or not a holder panicked (the kept generations are complete values:
/// a panic cannot leave one half-written).
pub fn lock(s: &Mutex<Snapshots>) -> std::sync::MutexGuard<'_, Snapshots> {
    s.lock().unwrap_or_else(|e| e.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ga::{Chromosome, Evaluation};

    fn gen(index: u32) -> Generation {
        Generation {
            index,
            population: vec![Chromosome::default()],
            evaluations: vec![Evaluation {
                fitness: index as f64,
                successes: 0,
                robot_steps: 0,
            }],
        }
    }

    #[test]
    fn keeps_the_spacing_and_the_two_latest() {
        let mut s = Snapshots::new(4);
        for g in 0..11 {
            s.offer(&gen(g));
        }
        assert_eq!(s.indices(), vec![0, 4, 8, 9, 10]);
        assert_eq!(s.nearest(7).map(|g| g.index), Some(4));
        assert_eq!(s.nearest(10).map(|g| g.index), Some(10));
        // An older generation off the spacing is not kept; one on it is.
        s.offer(&gen(5));
        assert_eq!(s.indices(), vec![0, 4, 8, 9, 10]);
        s.offer(&gen(12));
        assert_eq!(s.indices(), vec![0, 4, 8, 10, 12]);
        // Offering a kept one again changes nothing.
        s.offer(&gen(12));
        assert_eq!(s.indices(), vec![0, 4, 8, 10, 12]);
        assert_eq!(Snapshots::new(0).every(), 1);
    }
}
