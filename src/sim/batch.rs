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
use super::sensor::Design;
#[cfg(doc)]
use super::trial::TrialRun;
use super::trial::{TrialKey, TrialOptions, TrialOutcome};
use super::world::World;
use dispatch::{drive, Sequential, Shared};
use lanes::Ctx;

/// A code path of the batch evaluator: which instruction set its kernel is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Path {
    /// AVX-512 (F, DQ, VL, BW): 16 trials, two 8-lane f64 registers per value (with the
    /// previous kernel, on an Intel Xeon: 1.16x scalar at 8, 1.45x at 16, 1.17x at 32; this
    /// kernel is not measured on AVX-512); 64-bit multiplies in one instruction.
    Avx512,
    /// AVX2: 16 trials, four 4-lane f64 registers per value (measured on an AMD EPYC,
    /// Zen 3: 1.51x scalar at 8 trials, 1.71x at 16, 1.47x at 32; its 64-bit multiplies for
    /// the random draws are emulated).
    Avx2,
    /// No instruction set beyond the target's baseline (SSE2 on x86-64): 4 trials (8 ran
    /// slower).
    Portable,
}

impl Path {
    /// Every path, fastest first.
    pub const ALL: [Path; 3] = [Path::Avx512, Path::Avx2, Path::Portable];

    /// Lower-case name, as `HEXEVO_SIMD` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Path::Avx512 => "avx512",
            Path::Avx2 => "avx2",
            Path::Portable => "portable",
        }
    }

    /// The path named `name` (`avx512`, `avx2`, `portable`).
    pub fn parse(name: &str) -> Option<Path> {
        Path::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Trials stepped at once.
    pub fn lanes(self) -> usize {
        match self {
            Path::Avx512 | Path::Avx2 => 16,
            Path::Portable => 4,
        }
    }

    /// The width of the vector registers its kernel is compiled for: 512 (AVX-512), 256
    /// (AVX2), 128 for the portable path on x86-64 (SSE2), aarch64 (NEON) and WebAssembly
    /// with SIMD128 (the page's build), else 64 (no vector registers assumed).
    pub fn vector_bits(self) -> u32 {
        match self {
            Path::Avx512 => 512,
            Path::Avx2 => 256,
            Path::Portable
                if cfg!(any(
                    target_arch = "x86_64",
                    target_arch = "aarch64",
                    all(target_arch = "wasm32", target_feature = "simd128")
                )) =>
            {
                128
            }
            Path::Portable => 64,
        }
    }

    /// The CPU features the path needs, as `is_x86_feature_detected!` names them.
    pub fn features(self) -> &'static [&'static str] {
        match self {
            Path::Avx512 => &["avx512f", "avx512dq", "avx512vl", "avx512bw"],
            Path::Avx2 => &["avx2"],
            Path::Portable => &[],
        }
    }

    /// Whether this CPU can run the path.
    pub fn available(self) -> bool {
        match self {
            Path::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Path::Avx512 => {
                is_x86_feature_detected!("avx512f")
                    && is_x86_feature_detected!("avx512dq")
                    && is_x86_feature_detected!("avx512vl")
                    && is_x86_feature_detected!("avx512bw")
            }
            #[cfg(target_arch = "x86_64")]
            Path::Avx2 => is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The fastest path this CPU runs.
    pub fn best() -> Path {
        Path::ALL
            .into_iter()
            .find(|p| p.available())
            .unwrap_or(Path::Portable)
    }
}

impl std::fmt::Display for Path {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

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

/// One trial to run: a design and the key of its random draws.
#[derive(Clone, Copy, Debug)]
pub struct Job<'a> {
    /// The robot.
    pub design: &'a Design,
    /// Its trial's key.
    pub key: TrialKey,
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
mod kernel;
mod lanes;
#[cfg(test)]
mod tests;
