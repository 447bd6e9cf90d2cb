//! The batch evaluator: W trials stepped at once in SIMD lanes, bit for bit the scalar step.
//!
//! One step of one trial is a dependency chain (sense, decide, move), so a lone trial leaves
//! most of the core idle; one generation is hundreds of independent trials. The batch
//! evaluator keeps W of them in lanes, structure-of-arrays: each lane its own design,
//! placed blocks, pose and random streams. The work every lane does alike (the near-block
//! test against every block, each feeler's segment and wall test, each light cone some lane
//! still needs, the gait draw, the trig, the full step's wall test, the goal test) is a
//! straight-line loop over the lanes in which every branch of the scalar code is a select,
//! so the compiler turns it into vector instructions; the results are bit masks per lane
//! (bit `slot`, bit `block`), and the rule is the lowest set bit. The work that depends on
//! a lane's own near blocks (a feeler against a block, the footprint against a block, the
//! slides) runs lane by lane over that lane's near blocks alone, with the scalar path's own
//! functions: a lane pays for its own blocks, not for the union of all lanes' (most lanes
//! have no block near in most steps). A lane whose trial ends is refilled with the next
//! pending trial, so lanes stay busy until the work runs out.
//!
//! Why the results are the scalar path's, bit for bit: each lane computes the same IEEE 754
//! operations in the same order as [`TrialRun::step`] (Rust never contracts `a * b + c`
//! into a fused multiply-add, and every vector add, multiply, divide, compare, min and max
//! is exactly rounded like its scalar form); the shared pieces are the scalar functions
//! themselves ([`Stream`] draws, the trig kernel of `sin_cos_wrapped`, [`mount`],
//! [`Block::touches_segment`] for a feeler against a block, [`TrialRun::start`] for the whole
//! setup of a trial). Where the scalar step stops early (the first detecting slot, the
//! first free slide), the lanes may evaluate more and take the lowest bit or select, which
//! reads the same bits: every random draw is a pure function of its key, not of how many
//! were drawn before. Which blocks a lane tests is a conservative filter in both paths
//! (a block outside the near radius can touch neither a feeler nor the footprint).
//!
//! Dispatch: the kernel is one generic function compiled three times, for AVX-512 (16
//! trials, two 8-lane registers per value), AVX2 (16 trials, four 4-lane registers) and
//! baseline x86-64/any target (portable, 4 trials), chosen at run
//! time by CPU feature detection ([`Path::best`]); `HEXEVO_SIMD` overrides it for the GA
//! ([`evaluator`]). Tests force each path in turn ([`run_batch`] takes the path).

use std::sync::atomic::AtomicUsize;
use std::sync::OnceLock;

use rayon::prelude::*;

use super::env::Environment;
#[cfg(doc)]
use super::geom::Block;
#[cfg(doc)]
use super::rng::Stream;
#[cfg(doc)]
use super::sensor::mount;
#[cfg(doc)]
use super::trial::TrialRun;
use super::trial::{TrialOptions, TrialOutcome};
use super::world::World;
use dispatch::drive;
pub use dispatch::Path;
pub use feed::Job;
use feed::{Sequential, Shared};
use lanes::Ctx;

/// A path was asked for that this CPU cannot run (never replaced by another in silence).
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the {} batch path needs CPU features {:?}, which this CPU lacks", .0.name(), .0.features())]
pub struct Unsupported(pub Path);

/// How the GA evaluates its trials.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Evaluator {
    /// The scalar reference path, one individual's trials in lockstep ([`super::trial::run_trials`]).
    Scalar,
    /// The batch evaluator on this path.
    Batch(Path),
}

/// The GA's evaluator: the batch evaluator on [`Path::best`], unless `HEXEVO_SIMD` names
/// another (`avx512`, `avx2`, `portable`, `scalar`, or `auto`). A path this CPU lacks, or a
/// name it does not know, is reported once on stderr and the best path is used. Read once
/// per process.
pub fn evaluator() -> Evaluator {
    static CHOICE: OnceLock<Evaluator> = OnceLock::new();
    *CHOICE.get_or_init(|| {
        let best = Evaluator::Batch(Path::best());
        let Ok(v) = std::env::var("HEXEVO_SIMD") else {
            return best;
        };
        match v.as_str() {
            "" | "auto" => best,
            "scalar" => Evaluator::Scalar,
            name => match Path::parse(name) {
                Some(p) if p.available() => Evaluator::Batch(p),
                Some(p) => {
                    eprintln!(
                        "hexevo: HEXEVO_SIMD={name}: {}; using {}",
                        Unsupported(p),
                        Path::best()
                    );
                    best
                }
                None => {
                    eprintln!(
                        "hexevo: HEXEVO_SIMD={name}: expected avx512, avx2, portable, scalar or auto; using {}",
                        Path::best()
                    );
                    best
                }
            },
        }
    })
}

/// Runs `jobs` on the calling thread with the batch evaluator on `path`; outcome `i` is
/// `run_trial`'s for job `i`, bit for bit.
pub fn run_batch(
    world: &World,
    env: &Environment,
    opts: &TrialOptions,
    jobs: &[Job],
    path: Path,
) -> Result<Vec<TrialOutcome>, Unsupported> {
    if !path.available() {
        return Err(Unsupported(path));
    }
    let ctx = Ctx::new(world, env, opts);
    let mut feed = Sequential {
        next: 0,
        out: vec![None; jobs.len()],
    };
    drive(&ctx, jobs, &mut feed, path);
    Ok(feed
        .out
        .into_iter()
        .map(|o| o.expect("every job ran"))
        .collect())
}

/// [`run_batch`] on every thread of the current rayon pool: one batch per thread, each
/// taking the next pending job whenever a lane frees up. The outcomes do not depend on the
/// number of threads or on which lane ran which trial.
pub fn run_batch_par(
    world: &World,
    env: &Environment,
    opts: &TrialOptions,
    jobs: &[Job],
    path: Path,
) -> Result<Vec<TrialOutcome>, Unsupported> {
    if !path.available() {
        return Err(Unsupported(path));
    }
    let ctx = Ctx::new(world, env, opts);
    let next = AtomicUsize::new(0);
    let workers = rayon::current_num_threads()
        .min(jobs.len().div_ceil(path.lanes()))
        .max(1);
    let parts: Vec<Vec<(usize, TrialOutcome)>> = (0..workers)
        .into_par_iter()
        .map(|_| {
            let mut feed = Shared {
                next: &next,
                len: jobs.len(),
                out: Vec::new(),
            };
            drive(&ctx, jobs, &mut feed, path);
            feed.out
        })
        .collect();
    let mut out = vec![None; jobs.len()];
    for (i, o) in parts.into_iter().flatten() {
        out[i] = Some(o);
    }
    Ok(out.into_iter().map(|o| o.expect("every job ran")).collect())
}

mod dispatch;
mod feed;
mod kernel;
mod lanes;
#[cfg(test)]
mod tests;
