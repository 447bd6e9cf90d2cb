//! The batch evaluator: W trials stepped at once in SIMD lanes, bit for bit the scalar step.
//!
//! One step of one trial is a dependency chain (sense, decide, move), so a lone trial leaves
//! most of the core idle; one generation is hundreds of independent trials. The batch
//! evaluator keeps W of them in lanes, structure-of-arrays: each lane its own design,
//! placed blocks, pose and random streams. Every stage of a step (the near-block test, each
//! sensor slot, the gait draw, the trig, the collision and slide tests, the goal test) is a
//! straight-line loop over the lanes in which every branch of the scalar code is a select,
//! so the compiler turns it into vector instructions. A lane whose trial ends is refilled
//! with the next pending trial, so lanes stay busy until the work runs out.
//!
//! Why the results are the scalar path's, bit for bit: each lane computes the same IEEE 754
//! operations in the same order as [`TrialRun::step`] (Rust never contracts `a * b + c`
//! into a fused multiply-add, and every vector add, multiply, divide, compare, min and max
//! is exactly rounded like its scalar form); the shared pieces are the scalar functions
//! themselves ([`Stream`] draws, the trig kernel of `sin_cos_wrapped`, [`mount`], [`TrialRun::start`] for the
//! whole setup of a trial). Where the scalar step stops early (the first detecting slot,
//! the first free slide), the lanes evaluate more and select, which reads the same bits:
//! every random draw is a pure function of its key, not of how many were drawn before.
//!
//! Dispatch: the kernel is one generic function compiled three times, for AVX-512 (16
//! trials, two 8-lane registers per value), AVX2 (16 trials, four 4-lane registers) and
//! baseline x86-64/any target (portable, 4 trials), chosen at run
//! time by CPU feature detection ([`Path::best`]); `HEXEVO_SIMD` overrides it for the GA
//! ([`evaluator`]). Tests force each path in turn ([`run_batch`] takes the path).

// Lane loops index by lane on purpose (`for l in 0..W` over several arrays is what the
// vectorizer turns into one instruction per operation), and combine comparisons with the
// non-short-circuit `&` / `|` (a `&&` or `Range::contains` is a branch per lane).
#![allow(clippy::needless_range_loop, clippy::manual_range_contains)]

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

use glam::DVec2;
use rayon::prelude::*;

use super::env::Environment;
use super::geom::{sin_cos_reduced, wrap_deg, Block};
use super::rng::{Purpose, Stream};
use super::sensor::{mount, Design, DEFAULT_RULE, SLOT_COUNT};
use super::trial::{TrialKey, TrialOptions, TrialOutcome, TrialRun};
use super::world::{Pose, World};

/// A code path of the batch evaluator: which instruction set its kernel is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Path {
    /// AVX-512 (F, DQ, VL, BW): 16 trials, two 8-lane f64 registers per value (one
    /// register of 8 left the per-step control work, which does not scale with the lanes,
    /// dominating: 1.16x scalar at 8, 1.45x at 16, 1.17x at 32 while tuning); 64-bit
    /// multiplies and conversions in one instruction each (the random draws need both).
    Avx512,
    /// AVX2: 16 trials, four 4-lane f64 registers per value (measured here: 1.03x scalar
    /// at 4 trials, 1.11x at 8, 1.16x at 16; its 64-bit multiplies and conversions for the
    /// random draws are emulated).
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
    /// (AVX2), 128 for the portable path on x86-64 (SSE2) and aarch64 (NEON), else 64 (no
    /// vector registers assumed).
    pub fn vector_bits(self) -> u32 {
        match self {
            Path::Avx512 => 512,
            Path::Avx2 => 256,
            Path::Portable if cfg!(any(target_arch = "x86_64", target_arch = "aarch64")) => 128,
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

/// Where a batch takes its jobs from and leaves its outcomes.
trait Feed {
    /// The index of the next pending job, if any.
    fn next(&mut self, len: usize) -> Option<usize>;
    /// Job `job` ended with `outcome`.
    fn done(&mut self, job: usize, outcome: TrialOutcome);
}

struct Sequential {
    next: usize,
    out: Vec<Option<TrialOutcome>>,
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

struct Shared<'a> {
    next: &'a AtomicUsize,
    len: usize,
    out: Vec<(usize, TrialOutcome)>,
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
fn drive(ctx: &Ctx, jobs: &[Job], feed: &mut dyn Feed, path: Path) {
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

/// What every lane of a batch shares: the world's constants as the hot loop reads them.
struct Ctx<'a> {
    world: &'a World,
    env: &'a Environment,
    opts: &'a TrialOptions<'a>,
    /// Mount point of each slot in the robot frame ([`mount`], as the rig has it).
    mounts: [[f64; 2]; SLOT_COUNT],
    feeler_length: f64,
    /// Half the block side, as [`Block::new`] computes it.
    half_block: f64,
    size: f64,
    r: f64,
    size_minus_r: f64,
    r_sq: f64,
    feeler_reach_sq: f64,
    near_sq: f64,
    goal: [f64; 2],
    goal_radius_sq: f64,
    ir: [f64; 2],
    gait_s: [f64; 16],
    gait_dtheta: [f64; 16],
    noise_s: f64,
    noise_deg: f64,
    noisy: bool,
    light_miss: f64,
    tactile_hit: f64,
    tactile_false: f64,
}

impl<'a> Ctx<'a> {
    fn new(world: &'a World, env: &'a Environment, opts: &'a TrialOptions<'a>) -> Self {
        let profile = opts.profile;
        let mut mounts = [[0.0; 2]; SLOT_COUNT];
        for (slot, m) in mounts.iter_mut().enumerate() {
            *m = mount(slot, world.robot.base_size).to_array();
        }
        let (mut gait_s, mut gait_dtheta) = ([0.0; 16], [0.0; 16]);
        for (i, g) in world.gaits.gaits.iter().take(16).enumerate() {
            (gait_s[i], gait_dtheta[i]) = (g.s, g.dtheta);
        }
        let r = world.footprint_r;
        Self {
            world,
            env,
            opts,
            mounts,
            feeler_length: world.sensors.tactile_length,
            half_block: world.colony.block_size * 0.5,
            size: world.colony.size,
            r,
            size_minus_r: world.colony.size - r,
            r_sq: world.robot.footprint_radius_sq,
            feeler_reach_sq: world.feeler_reach_sq,
            near_sq: world.near_radius_sq(profile.gait_noise_s),
            goal: world.goal.to_array(),
            goal_radius_sq: world.goal_radius_sq,
            ir: world.ir_light.to_array(),
            gait_s,
            gait_dtheta,
            noise_s: profile.gait_noise_s,
            noise_deg: profile.gait_noise_deg,
            noisy: profile.has_sensor_noise(),
            light_miss: profile.light_miss,
            tactile_hit: profile.tactile_hit,
            tactile_false: profile.tactile_false,
        }
    }
}

/// One block of every lane (each lane's trial has its own jitter).
#[derive(Clone, Copy)]
struct LaneBlock<const W: usize> {
    cx: [f64; W],
    cy: [f64; W],
    min_x: [f64; W],
    min_y: [f64; W],
    max_x: [f64; W],
    max_y: [f64; W],
}

/// Most near blocks per lane for which a step packs each lane's own into rows.
const PACKED_ROWS: usize = 4;

/// W trials in progress, structure-of-arrays.
struct Lanes<const W: usize> {
    /// Whether the lane holds a running trial (an idle lane computes but is never read).
    live: [bool; W],
    job: [usize; W],
    px: [f64; W],
    py: [f64; W],
    heading: [f64; W],
    fx: [f64; W],
    fy: [f64; W],
    t: [u64; W],
    limit: [u64; W],
    reached: [bool; W],
    gait_noise: [Stream; W],
    sensor_noise: [Stream; W],
    /// Per slot, whether the lane's rig has it active (enabled and able to detect).
    on: [[bool; W]; SLOT_COUNT],
    dir_x: [[f64; W]; SLOT_COUNT],
    dir_y: [[f64; W]; SLOT_COUNT],
    range_sq: [[f64; W]; SLOT_COUNT],
    cos_half_sq: [[f64; W]; SLOT_COUNT],
    /// Per lane, the gait of each rule (index 12 the default; 13..15 unused), looked up
    /// once per step by the rule that fired.
    gaits: [[u32; 16]; W],
    blocks: Vec<LaneBlock<W>>,
    /// Per block, which lanes have it within this step's near radius.
    near: Vec<[bool; W]>,
    /// Blocks near at least one live lane this step.
    cand: Vec<usize>,
    /// This step's block rows: row `k` holds in lane `l` a block that the lane tests where
    /// `row_mask[k][l]`. Either each lane's own near blocks packed into the first rows
    /// (when no lane has more than [`PACKED_ROWS`]), or one row per block near any lane.
    /// Sensing and collisions loop over the rows, so their work follows the lanes' near
    /// lists rather than the union of them.
    rows: Vec<LaneBlock<W>>,
    row_mask: Vec<[bool; W]>,
    row_count: usize,
    scratch: Vec<Block>,
}

#[inline(always)]
fn any<const W: usize>(m: &[bool; W]) -> bool {
    m.iter().fold(false, |a, &b| a | b)
}

/// [`wrap_deg`] of every lane: its fast paths as selects, and the scalar function itself
/// for all lanes in the rare step where one lane is outside `[-360, 720)`.
#[inline(always)]
fn wrap_lanes<const W: usize>(x: &[f64; W]) -> [f64; W] {
    let mut out = [0.0; W];
    let mut slow = false;
    for l in 0..W {
        let h = x[l];
        let r = if (h >= 0.0) & (h < 360.0) {
            h
        } else if (h >= 360.0) & (h < 720.0) {
            h - 360.0
        } else {
            h + 360.0
        };
        out[l] = if r >= 360.0 { 0.0 } else { r };
        slow |= !((h >= -360.0) & (h < 720.0));
    }
    if slow {
        for l in 0..W {
            out[l] = wrap_deg(x[l]);
        }
    }
    out
}

/// `sin_cos_wrapped` of every lane: the same kernel, its quadrant mapping
/// (`0: (s, c), 1: (c, -s), 2: (-s, -c), 3: (-c, s)`) as selects and sign flips (negation is
/// exact), so the loop vectorizes.
#[inline(always)]
fn sin_cos_lanes<const W: usize>(h: &[f64; W]) -> ([f64; W], [f64; W]) {
    let (mut sin, mut cos) = ([0.0; W], [0.0; W]);
    for l in 0..W {
        let (q, s, c) = sin_cos_reduced(h[l]);
        let odd = q & 1 != 0;
        let (a, b) = (if odd { c } else { s }, if odd { s } else { c });
        sin[l] = if q & 2 != 0 { -a } else { a };
        cos[l] = if (q + 1) & 2 != 0 { -b } else { b };
    }
    (sin, cos)
}

/// One axis of [`Block::touches_segment`]'s slab test, without its early return: `ok`
/// turns false where the scalar test returns false.
/// `inv` is `1 / v` (the same for every block, so computed once per feeler).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn slab(o: f64, v: f64, inv: f64, lo: f64, hi: f64, t0: &mut f64, t1: &mut f64, ok: &mut bool) {
    let zero = v == 0.0;
    let (ta, tb) = ((lo - o) * inv, (hi - o) * inv);
    let swap = ta > tb;
    let (ta, tb) = (if swap { tb } else { ta }, if swap { ta } else { tb });
    let n0 = t0.max(ta);
    let n1 = t1.min(tb);
    let fail = if zero { (o < lo) | (o > hi) } else { n0 > n1 };
    *t0 = if zero { *t0 } else { n0 };
    *t1 = if zero { *t1 } else { n1 };
    *ok &= !fail;
}

/// glam's `DVec2::max` on one component.
#[inline(always)]
fn gmax(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

impl<const W: usize> Lanes<W> {
    fn new(blocks: usize) -> Self {
        let idle = Stream::new(0, Purpose::GaitNoise);
        let zero = [0.0; W];
        Self {
            live: [false; W],
            job: [0; W],
            px: zero,
            py: zero,
            heading: zero,
            fx: [1.0; W],
            fy: zero,
            t: [0; W],
            limit: [0; W],
            reached: [false; W],
            gait_noise: [idle; W],
            sensor_noise: [idle; W],
            on: [[false; W]; SLOT_COUNT],
            dir_x: [zero; SLOT_COUNT],
            dir_y: [zero; SLOT_COUNT],
            range_sq: [zero; SLOT_COUNT],
            cos_half_sq: [zero; SLOT_COUNT],
            gaits: [[0; 16]; W],
            blocks: vec![
                LaneBlock {
                    cx: zero,
                    cy: zero,
                    min_x: zero,
                    min_y: zero,
                    max_x: zero,
                    max_y: zero,
                };
                blocks
            ],
            near: vec![[false; W]; blocks],
            cand: Vec::with_capacity(blocks),
            rows: vec![
                LaneBlock {
                    cx: zero,
                    cy: zero,
                    min_x: zero,
                    min_y: zero,
                    max_x: zero,
                    max_y: zero,
                };
                blocks
            ],
            row_mask: vec![[false; W]; blocks],
            row_count: 0,
            scratch: Vec::with_capacity(blocks),
        }
    }

    /// The outcome of lane `l`'s trial, as [`TrialRun::outcome`] gives it.
    fn outcome(&self, l: usize, world: &World) -> TrialOutcome {
        let pos = DVec2::new(self.px[l], self.py[l]);
        let t = self.t[l] as u32;
        TrialOutcome {
            reached_at: self.reached[l].then_some(t),
            steps: t,
            limit: self.limit[l] as u32,
            end: Pose {
                pos,
                heading: self.heading[l],
            },
            final_distance: (pos - world.goal).length(),
        }
    }

    /// Starts the next pending job in lane `l` (trials that end before their first step are
    /// reported at once), or leaves the lane idle when none is left.
    #[inline(never)]
    fn fill(&mut self, l: usize, c: &Ctx, jobs: &[Job], feed: &mut dyn Feed) {
        self.live[l] = false;
        while let Some(j) = feed.next(jobs.len()) {
            let job = &jobs[j];
            let blocks = std::mem::take(&mut self.scratch);
            let run = TrialRun::start(c.world, c.env, job.design, &job.key, c.opts, blocks);
            if run.finished() {
                feed.done(j, run.outcome());
                self.scratch = run.into_blocks();
                continue;
            }
            self.job[l] = j;
            self.live[l] = true;
            self.px[l] = run.pose.pos.x;
            self.py[l] = run.pose.pos.y;
            self.heading[l] = run.pose.heading;
            self.fx[l] = run.forward.x;
            self.fy[l] = run.forward.y;
            self.t[l] = 0;
            self.limit[l] = run.limit as u64;
            self.reached[l] = false;
            self.gait_noise[l] = run.gait_noise;
            self.sensor_noise[l] = run.sensor_noise;
            for slot in 0..SLOT_COUNT {
                self.on[slot][l] = false;
            }
            for s in run.rig.active() {
                let k = s.slot as usize;
                self.on[k][l] = true;
                self.dir_x[k][l] = s.dir.x;
                self.dir_y[k][l] = s.dir.y;
                self.range_sq[k][l] = s.range_sq;
                self.cos_half_sq[k][l] = s.cos_half_sq;
                self.gaits[l][k] = s.gait as u32;
                debug_assert_eq!(s.mount.to_array(), c.mounts[k]);
                debug_assert_eq!(s.length, c.feeler_length);
            }
            self.gaits[l][DEFAULT_RULE as usize] = run.rig.default_gait() as u32;
            // Environments place one block per nominal centre, so every trial has as many.
            for (b, blk) in run.blocks.iter().enumerate() {
                let lb = &mut self.blocks[b];
                lb.cx[l] = blk.center.x;
                lb.cy[l] = blk.center.y;
                lb.min_x[l] = blk.min.x;
                lb.min_y[l] = blk.min.y;
                lb.max_x[l] = blk.max.x;
                lb.max_y[l] = blk.max.y;
                // The packed rows rebuild the corners from the centre.
                let h = c.half_block;
                assert!(
                    blk.min.x == blk.center.x - h
                        && blk.min.y == blk.center.y - h
                        && blk.max.x == blk.center.x + h
                        && blk.max.y == blk.center.y + h,
                    "blocks are squares of the colony's block size (Block::new)"
                );
            }
            self.scratch = run.into_blocks();
            return;
        }
    }

    /// [`World::collides`] for every lane at `(x, y)`, over this step's near blocks.
    #[inline(always)]
    fn collides(&self, c: &Ctx, x: &[f64; W], y: &[f64; W]) -> [bool; W] {
        let mut hit = [false; W];
        for l in 0..W {
            hit[l] =
                (x[l] < c.r) | (y[l] < c.r) | (x[l] > c.size_minus_r) | (y[l] > c.size_minus_r);
        }
        for (blk, near) in self.rows[..self.row_count]
            .iter()
            .zip(&self.row_mask[..self.row_count])
        {
            for l in 0..W {
                // Block::dist_sq: (min - p).max(p - max).max(0), squared length.
                let dx = gmax(gmax(blk.min_x[l] - x[l], x[l] - blk.max_x[l]), 0.0);
                let dy = gmax(gmax(blk.min_y[l] - y[l], y[l] - blk.max_y[l]), 0.0);
                hit[l] |= near[l] & (dx * dx + dy * dy < c.r_sq);
            }
        }
        hit
    }

    /// The exact geometry of feeler `slot` in the lanes `act` (Rig::geometric, tactile arm;
    /// other lanes may read false).
    #[inline(always)]
    fn feeler(&self, c: &Ctx, slot: usize, act: &[bool; W]) -> [bool; W] {
        let [mx, my] = c.mounts[slot];
        let (mut ax, mut ay, mut dx, mut dy) = ([0.0; W], [0.0; W], [0.0; W], [0.0; W]);
        let (mut inv_x, mut inv_y) = ([0.0; W], [0.0; W]);
        let mut inverted = false;
        let mut hit = [false; W];
        for l in 0..W {
            let (hx, hy) = (self.fx[l], self.fy[l]);
            let (vx, vy) = (self.dir_x[slot][l], self.dir_y[slot][l]);
            ax[l] = self.px[l] + (hx * mx - hy * my);
            ay[l] = self.py[l] + (hy * mx + hx * my);
            dx[l] = (hx * vx - hy * vy) * c.feeler_length;
            dy[l] = (hy * vx + hx * vy) * c.feeler_length;
            let (bx, by) = (ax[l] + dx[l], ay[l] + dy[l]);
            hit[l] = (ax[l].min(bx) <= 0.0)
                | (ay[l].min(by) <= 0.0)
                | (ax[l].max(bx) >= c.size)
                | (ay[l].max(by) >= c.size);
        }
        for (blk, near) in self.rows[..self.row_count]
            .iter()
            .zip(&self.row_mask[..self.row_count])
        {
            // The scalar test's centre-distance check first, for the lanes that read this
            // slot: where it fails in all of them, the slab test is skipped.
            let mut reach = [false; W];
            for l in 0..W {
                let (ex, ey) = (blk.cx[l] - ax[l], blk.cy[l] - ay[l]);
                reach[l] = act[l] & near[l] & (ex * ex + ey * ey <= c.feeler_reach_sq);
            }
            if !any(&reach) {
                continue;
            }
            // The divisions only once a block is within reach (most steps none is): a
            // vector divide is the costliest instruction of the step.
            if !inverted {
                for l in 0..W {
                    inv_x[l] = 1.0 / dx[l];
                    inv_y[l] = 1.0 / dy[l];
                }
                inverted = true;
            }
            for l in 0..W {
                let (mut t0, mut t1, mut ok) = (0.0f64, 1.0f64, true);
                slab(
                    ax[l],
                    dx[l],
                    inv_x[l],
                    blk.min_x[l],
                    blk.max_x[l],
                    &mut t0,
                    &mut t1,
                    &mut ok,
                );
                slab(
                    ay[l],
                    dy[l],
                    inv_y[l],
                    blk.min_y[l],
                    blk.max_y[l],
                    &mut t0,
                    &mut t1,
                    &mut ok,
                );
                hit[l] |= reach[l] & ok;
            }
        }
        hit
    }

    /// Whether light sensor `slot` of every lane sees its light at `(sx, sy)` in the robot
    /// frame (Rig::light_detects).
    #[inline(always)]
    fn light(&self, c: &Ctx, slot: usize, sx: &[f64; W], sy: &[f64; W]) -> [bool; W] {
        let [mx, my] = c.mounts[slot];
        let mut g = [false; W];
        for l in 0..W {
            let (vx, vy) = (sx[l] - mx, sy[l] - my);
            let dsq = vx * vx + vy * vy;
            let dot = vx * self.dir_x[slot][l] + vy * self.dir_y[slot][l];
            // `!(a > b)`, not `a <= b`: the scalar test's early return, NaN included.
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            let in_range = !(dsq > self.range_sq[slot][l]);
            g[l] = in_range & (dot >= 0.0) & (dot * dot >= dsq * self.cos_half_sq[slot][l]);
        }
        g
    }

    /// One step of every lane ([`TrialRun::step`]); returns which live lanes finished.
    #[inline(always)]
    fn step(&mut self, c: &Ctx) -> [bool; W] {
        for l in 0..W {
            self.t[l] += 1;
        }
        let t = self.t;
        // The blocks within reach of this step, per lane (TrialRun's near list).
        self.cand.clear();
        let mut count = [0u32; W];
        let mut packed = [[0u32; W]; PACKED_ROWS];
        for (b, blk) in self.blocks.iter().enumerate() {
            let mut m = [false; W];
            for l in 0..W {
                let (dx, dy) = (blk.cx[l] - self.px[l], blk.cy[l] - self.py[l]);
                m[l] = self.live[l] & (dx * dx + dy * dy <= c.near_sq);
            }
            if any(&m) {
                self.near[b] = m;
                self.cand.push(b);
                for (k, row) in packed.iter_mut().enumerate() {
                    for l in 0..W {
                        row[l] = if m[l] & (count[l] == k as u32) {
                            b as u32
                        } else {
                            row[l]
                        };
                    }
                }
                for l in 0..W {
                    count[l] += m[l] as u32;
                }
            }
        }
        let most = count.iter().copied().max().unwrap_or(0) as usize;
        if most <= PACKED_ROWS && most < self.cand.len() {
            for k in 0..most {
                let (row, mask) = (&mut self.rows[k], &mut self.row_mask[k]);
                for l in 0..W {
                    let blk = &self.blocks[packed[k][l] as usize];
                    row.cx[l] = blk.cx[l];
                    row.cy[l] = blk.cy[l];
                    mask[l] = count[l] > k as u32;
                }
                // The corners as Block::new makes them from the centre (checked in `fill`):
                // two gathers instead of six.
                for l in 0..W {
                    row.min_x[l] = row.cx[l] - c.half_block;
                    row.min_y[l] = row.cy[l] - c.half_block;
                    row.max_x[l] = row.cx[l] + c.half_block;
                    row.max_y[l] = row.cy[l] + c.half_block;
                }
            }
            self.row_count = most;
        } else {
            for (k, &b) in self.cand.iter().enumerate() {
                self.rows[k] = self.blocks[b];
                self.row_mask[k] = self.near[b];
            }
            self.row_count = self.cand.len();
        }

        // Sense and decide: the lights in the robot frame (Rig::frame), then slot by slot
        // until every lane has its lowest detecting slot.
        let (mut irx, mut iry, mut uvx, mut uvy) = ([0.0; W], [0.0; W], [0.0; W], [0.0; W]);
        for l in 0..W {
            let (hx, hy) = (self.fx[l], self.fy[l]);
            let (dx, dy) = (c.ir[0] - self.px[l], c.ir[1] - self.py[l]);
            irx[l] = hx * dx + hy * dy;
            iry[l] = hx * dy - hy * dx;
            let (dx, dy) = (c.goal[0] - self.px[l], c.goal[1] - self.py[l]);
            uvx[l] = hx * dx + hy * dy;
            uvy[l] = hx * dy - hy * dx;
        }
        let mut noise = self.sensor_noise;
        if c.noisy {
            for l in 0..W {
                noise[l] = self.sensor_noise[l].child(t[l]);
            }
        }
        let mut pending = self.live;
        let mut rule = [DEFAULT_RULE as u32; W];
        for slot in 0..SLOT_COUNT {
            let mut act = [false; W];
            for l in 0..W {
                act[l] = pending[l] & self.on[slot][l];
            }
            if !any(&act) {
                continue;
            }
            let mut g = if slot < 4 {
                self.feeler(c, slot, &act)
            } else if slot < 8 {
                self.light(c, slot, &irx, &iry)
            } else {
                self.light(c, slot, &uvx, &uvy)
            };
            if c.noisy {
                let light = slot >= 4;
                for l in 0..W {
                    let u = noise[l].unit(slot as u64);
                    g[l] = if light {
                        g[l] & (u >= c.light_miss)
                    } else {
                        u < if g[l] { c.tactile_hit } else { c.tactile_false }
                    };
                }
            }
            for l in 0..W {
                let fire = act[l] & g[l];
                rule[l] = if fire { slot as u32 } else { rule[l] };
                pending[l] &= !fire;
            }
            if !any(&pending) {
                break;
            }
        }

        // Move (World::step_from): the gait with its noise, the new heading and the
        // mid-step direction, then the full step or a slide.
        let (mut hraw, mut mraw, mut sv) = ([0.0; W], [0.0; W], [0.0; W]);
        for l in 0..W {
            let gi = (self.gaits[l][(rule[l] & 15) as usize] & 15) as usize;
            let (u1, u2) = self.gait_noise[l].unit_pair(t[l]);
            let s = c.gait_s[gi] + c.noise_s * (2.0 * u1 - 1.0);
            let dtheta = c.gait_dtheta[gi] + c.noise_deg * (2.0 * u2 - 1.0);
            sv[l] = s;
            hraw[l] = self.heading[l] + dtheta;
            mraw[l] = self.heading[l] + dtheta * 0.5;
        }
        let heading = wrap_lanes(&hraw);
        let mid = wrap_lanes(&mraw);
        let (mut fx, mut fy, mut dx, mut dy) = ([0.0; W], [0.0; W], [0.0; W], [0.0; W]);
        let (mut full_x, mut full_y) = ([0.0; W], [0.0; W]);
        let (hs, hc) = sin_cos_lanes(&heading);
        let (ms, mc) = sin_cos_lanes(&mid);
        for l in 0..W {
            (fx[l], fy[l]) = (hc[l], hs[l]);
            let (sm, cm) = (ms[l], mc[l]);
            dx[l] = sv[l] * cm;
            dy[l] = sv[l] * sm;
            full_x[l] = self.px[l] + dx[l];
            full_y[l] = self.py[l] + dy[l];
        }
        let blocked = self.collides(c, &full_x, &full_y);
        let mut slide = [false; W];
        for l in 0..W {
            slide[l] = blocked[l] & self.live[l];
        }
        let (mut nx, mut ny) = (full_x, full_y);
        if any(&slide) {
            let (mut ax, mut ay, mut bx, mut by) = ([0.0; W], [0.0; W], [0.0; W], [0.0; W]);
            for l in 0..W {
                let x_first = dx[l].abs() >= dy[l].abs();
                let (px, py) = (self.px[l], self.py[l]);
                let (xs, ys) = (px + dx[l], py + dy[l]);
                (ax[l], ay[l]) = if x_first { (xs, py) } else { (px, ys) };
                (bx[l], by[l]) = if x_first { (px, ys) } else { (xs, py) };
            }
            let first = self.collides(c, &ax, &ay);
            let second = self.collides(c, &bx, &by);
            for l in 0..W {
                let (px, py) = (self.px[l], self.py[l]);
                (nx[l], ny[l]) = if !blocked[l] {
                    (full_x[l], full_y[l])
                } else if !first[l] {
                    (ax[l], ay[l])
                } else if !second[l] {
                    (bx[l], by[l])
                } else {
                    (px, py)
                };
            }
        }

        let mut finished = [false; W];
        for l in 0..W {
            self.px[l] = nx[l];
            self.py[l] = ny[l];
            self.heading[l] = heading[l];
            self.fx[l] = fx[l];
            self.fy[l] = fy[l];
            let (gx, gy) = (nx[l] - c.goal[0], ny[l] - c.goal[1]);
            let reached = gx * gx + gy * gy <= c.goal_radius_sq;
            self.reached[l] = reached;
            finished[l] = self.live[l] & (reached | (t[l] >= self.limit[l]));
        }
        finished
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::geom::sin_cos_wrapped;

    #[test]
    fn lane_trig_and_wrap_equal_the_scalar_bits() {
        let s = Stream::new(17, Purpose::Evaluation);
        let mut hs: Vec<f64> = (0..80_000).map(|i| s.uniform(i, 0.0, 360.0)).collect();
        // Quadrant edges and the ends of the range.
        for k in 0..=8 {
            let e = 45.0 * k as f64;
            hs.extend([e, e.next_up(), e.next_down().max(0.0)]);
        }
        hs.retain(|h| (0.0..360.0).contains(h));
        for chunk in hs.chunks_exact(8) {
            let h: [f64; 8] = chunk.try_into().unwrap();
            let (sin, cos) = sin_cos_lanes(&h);
            for l in 0..8 {
                let (es, ec) = sin_cos_wrapped(h[l]);
                assert_eq!(
                    (sin[l].to_bits(), cos[l].to_bits()),
                    (es.to_bits(), ec.to_bits()),
                    "{}",
                    h[l]
                );
            }
        }
        let raw: Vec<f64> = (0..80_000)
            .map(|i| s.uniform(i, -800.0, 800.0) * if i % 5 == 0 { 1e-14 } else { 1.0 })
            .chain([-360.0, -0.0, 0.0, 360.0, 720.0, -1e-300, 359.99999999999994])
            .collect();
        for chunk in raw.chunks_exact(4) {
            let h: [f64; 4] = chunk.try_into().unwrap();
            let w = wrap_lanes(&h);
            for l in 0..4 {
                assert_eq!(w[l].to_bits(), wrap_deg(h[l]).to_bits(), "{}", h[l]);
            }
        }
    }
}
