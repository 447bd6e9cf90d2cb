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
    /// Mount point of each slot in the robot frame ([`mount`], as the rig has it), x and y
    /// apart so that a group of four slots is one vector.
    mount_x: [f64; SLOT_COUNT],
    mount_y: [f64; SLOT_COUNT],
    feeler_length: f64,
    size: f64,
    r: f64,
    size_minus_r: f64,
    r_sq: f64,
    feeler_reach_sq: f64,
    near_sq: f64,
    /// The block side, and half of it as [`Block::new`] computes it.
    block_size: f64,
    half_block: f64,
    goal: [f64; 2],
    goal_radius_sq: f64,
    ir: [f64; 2],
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
        let (mut mount_x, mut mount_y) = ([0.0; SLOT_COUNT], [0.0; SLOT_COUNT]);
        for slot in 0..SLOT_COUNT {
            [mount_x[slot], mount_y[slot]] = mount(slot, world.robot.base_size).to_array();
        }
        let r = world.footprint_r;
        Self {
            world,
            env,
            opts,
            mount_x,
            mount_y,
            feeler_length: world.sensors.tactile_length,
            size: world.colony.size,
            r,
            size_minus_r: world.colony.size - r,
            r_sq: world.robot.footprint_radius_sq,
            feeler_reach_sq: world.feeler_reach_sq,
            near_sq: world.near_radius_sq(profile.gait_noise_s),
            block_size: world.colony.block_size,
            half_block: world.colony.block_size * 0.5,
            goal: world.goal.to_array(),
            goal_radius_sq: world.goal_radius_sq,
            ir: world.ir_light.to_array(),
            noise_s: profile.gait_noise_s,
            noise_deg: profile.gait_noise_deg,
            noisy: profile.has_sensor_noise(),
            light_miss: profile.light_miss,
            tactile_hit: profile.tactile_hit,
            tactile_false: profile.tactile_false,
        }
    }
}

/// Bits of the feeler slots (0..3) in a slot mask.
const FEELER_BITS: u64 = 0xF;
/// Bits of the light slots (IR 4..7, UV 8..11) in a slot mask.
const LIGHT_BITS: u64 = 0xFF0;

/// W trials in progress. What every lane does alike each step (the near-block test, the
/// feelers' wall test, the light cones, the gait draw, the trig, the move, the wall and
/// goal tests) is structure-of-arrays, one lane per vector element; the work that depends
/// on a lane's own near blocks (a feeler against a block, a footprint against a block, a
/// slide) runs lane by lane over that lane's near blocks alone, so its cost follows each
/// lane's work rather than the union of all lanes'.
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
    /// Per lane, bit `slot` set where the rig has the slot active (enabled and able to
    /// detect). Lane masks are u64 throughout, as wide as the f64 lanes they are
    /// computed beside, so that a test's result is merged with a select and no repacking.
    on: [u64; W],
    dir_x: [[f64; W]; SLOT_COUNT],
    dir_y: [[f64; W]; SLOT_COUNT],
    range_sq: [[f64; W]; SLOT_COUNT],
    cos_half_sq: [[f64; W]; SLOT_COUNT],
    /// Per lane, the displacement and turn of each rule's gait (index 12 the default rule;
    /// 13..15 unused), looked up once per step by the rule that fired.
    rule_s: [[f64; 16]; W],
    rule_dtheta: [[f64; 16]; W],
    /// Block centres, per block one value per lane (each lane's trial has its own jitter).
    cx: Vec<[f64; W]>,
    cy: Vec<[f64; W]>,
    /// This step's near blocks per lane, bit `b` for block `b` (TrialRun's near list).
    near: [u64; W],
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
        // Lane sets are bits of a u64.
        const { assert!(W <= 64) };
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
            on: [0; W],
            dir_x: [zero; SLOT_COUNT],
            dir_y: [zero; SLOT_COUNT],
            range_sq: [zero; SLOT_COUNT],
            cos_half_sq: [zero; SLOT_COUNT],
            rule_s: [[0.0; 16]; W],
            rule_dtheta: [[0.0; 16]; W],
            cx: vec![zero; blocks],
            cy: vec![zero; blocks],
            near: [0; W],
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
        self.on[l] = 0;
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
            let gait = |g: u8| c.world.gaits.step(g);
            for s in run.rig.active() {
                let k = s.slot as usize;
                self.on[l] |= 1 << k;
                self.dir_x[k][l] = s.dir.x;
                self.dir_y[k][l] = s.dir.y;
                self.range_sq[k][l] = s.range_sq;
                self.cos_half_sq[k][l] = s.cos_half_sq;
                (self.rule_s[l][k], self.rule_dtheta[l][k]) = gait(s.gait);
                debug_assert_eq!(s.mount.to_array(), [c.mount_x[k], c.mount_y[k]]);
                debug_assert_eq!(s.length, c.feeler_length);
            }
            let d = DEFAULT_RULE as usize;
            (self.rule_s[l][d], self.rule_dtheta[l][d]) = gait(run.rig.default_gait());
            // Environments place one block per nominal centre, so every trial has as many.
            for (b, blk) in run.blocks.iter().enumerate() {
                self.cx[b][l] = blk.center.x;
                self.cy[b][l] = blk.center.y;
                // The per-lane tests rebuild the corners from the centre.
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

    /// [`World::collides`] for lane `l` at `(x, y)`, over its near blocks.
    #[inline(always)]
    fn collides(&self, c: &Ctx, l: usize, x: f64, y: f64) -> bool {
        if (x < c.r) | (y < c.r) | (x > c.size_minus_r) | (y > c.size_minus_r) {
            return true;
        }
        let mut m = self.near[l];
        while m != 0 {
            let b = m.trailing_zeros() as usize;
            m &= m - 1;
            // Block::dist_sq: (min - p).max(p - max).max(0), squared length, with the
            // corners as Block::new makes them from the centre (checked in `fill`).
            let (cx, cy) = (self.cx[b][l], self.cy[b][l]);
            let (min_x, max_x) = (cx - c.half_block, cx + c.half_block);
            let (min_y, max_y) = (cy - c.half_block, cy + c.half_block);
            let dx = gmax(gmax(min_x - x, x - max_x), 0.0);
            let dy = gmax(gmax(min_y - y, y - max_y), 0.0);
            if dx * dx + dy * dy < c.r_sq {
                return true;
            }
        }
        false
    }

    /// One step of every lane ([`TrialRun::step`]); returns which live lanes finished.
    #[inline(always)]
    fn step(&mut self, c: &Ctx) -> [bool; W] {
        for l in 0..W {
            self.t[l] += 1;
        }
        let t = self.t;
        let (px, py, hx, hy) = (self.px, self.py, self.fx, self.fy);

        // The blocks within reach of this step, per lane (TrialRun's near list).
        let mut near = [0u64; W];
        for (b, (bx, by)) in self.cx.iter().zip(&self.cy).enumerate() {
            let bit = 1u64 << b;
            let mut m = [0u64; W];
            for l in 0..W {
                let (dx, dy) = (bx[l] - px[l], by[l] - py[l]);
                m[l] = if dx * dx + dy * dy <= c.near_sq {
                    bit
                } else {
                    0
                };
            }
            // A block near no lane (often) skips the merge; the test also keeps the
            // block loop scalar, so that the lane loop is the one that vectorizes.
            if m.iter().fold(0, |a, &b| a | b) == 0 {
                continue;
            }
            for l in 0..W {
                near[l] |= m[l];
            }
        }
        for l in 0..W {
            near[l] = if self.live[l] { near[l] } else { 0 };
        }
        self.near = near;
        let mut on_any = 0;
        for l in 0..W {
            on_any |= self.on[l];
        }

        // The feelers (Rig::geometric, tactile arm): each active slot's segment and its
        // wall test in every lane, then the near blocks lane by lane.
        let mut ax = [[0.0; W]; 4];
        let mut ay = [[0.0; W]; 4];
        let mut fdx = [[0.0; W]; 4];
        let mut fdy = [[0.0; W]; 4];
        let mut feel = [0u64; W];
        for s in 0..4 {
            if on_any & (1 << s) == 0 {
                continue;
            }
            let (mx, my) = (c.mount_x[s], c.mount_y[s]);
            for l in 0..W {
                let (vx, vy) = (self.dir_x[s][l], self.dir_y[s][l]);
                let (a_x, a_y) = (
                    px[l] + (hx[l] * mx - hy[l] * my),
                    py[l] + (hy[l] * mx + hx[l] * my),
                );
                let (d_x, d_y) = (
                    (hx[l] * vx - hy[l] * vy) * c.feeler_length,
                    (hy[l] * vx + hx[l] * vy) * c.feeler_length,
                );
                let (b_x, b_y) = (a_x + d_x, a_y + d_y);
                // `a.min(b) <= 0` is `a <= 0 | b <= 0` for every input, NaN included (min
                // returns the other operand of a NaN); likewise for max: no min/max needed.
                let wall = (a_x <= 0.0)
                    | (b_x <= 0.0)
                    | (a_y <= 0.0)
                    | (b_y <= 0.0)
                    | (a_x >= c.size)
                    | (b_x >= c.size)
                    | (a_y >= c.size)
                    | (b_y >= c.size);
                feel[l] |= if wall { 1 << s } else { 0 };
                (ax[s][l], ay[s][l], fdx[s][l], fdy[s][l]) = (a_x, a_y, d_x, d_y);
            }
        }
        // Lanes with a near block and a feeler, as bits (W <= 64).
        let mut todo = 0u64;
        for l in 0..W {
            let open = (near[l] != 0) & (self.on[l] & FEELER_BITS != 0);
            todo |= if open { 1 << l } else { 0 };
        }
        while todo != 0 {
            let l = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            let on = self.on[l] & FEELER_BITS;
            let wall = feel[l] & on;
            // Only the slots below the lowest wall hit can still change the decision (the
            // lowest detecting slot wins); with noisy readings every active slot counts.
            let below = if c.noisy || wall == 0 {
                FEELER_BITS
            } else {
                (wall & wall.wrapping_neg()) - 1
            };
            let mut need = on & below & !wall;
            let mut m = near[l];
            while (m != 0) & (need != 0) {
                let b = m.trailing_zeros() as usize;
                m &= m - 1;
                let blk = Block::new(DVec2::new(self.cx[b][l], self.cy[b][l]), c.block_size);
                let mut n = need;
                while n != 0 {
                    let s = n.trailing_zeros() as usize;
                    n &= n - 1;
                    let a = DVec2::new(ax[s][l], ay[s][l]);
                    // Rig::geometric: the centre-distance check, then the slab test.
                    if (blk.center - a).length_squared() <= c.feeler_reach_sq
                        && blk.touches_segment(a, DVec2::new(fdx[s][l], fdy[s][l]))
                    {
                        feel[l] |= 1 << s;
                        need &= if c.noisy { !(1 << s) } else { (1 << s) - 1 };
                    }
                }
            }
        }
        for l in 0..W {
            feel[l] &= self.on[l];
        }

        // The light cones (Rig::light_detects) in every lane, for the slots some lane whose
        // feelers read nothing still needs (all active ones with noisy readings).
        let mut light_need = 0;
        for l in 0..W {
            let open = c.noisy | (feel[l] == 0);
            light_need |= if open { self.on[l] } else { 0 };
        }
        let mut seen = [0u64; W];
        if light_need & LIGHT_BITS != 0 {
            // Rig::frame: each light in the robot frame.
            let (mut irx, mut iry, mut uvx, mut uvy) = ([0.0; W], [0.0; W], [0.0; W], [0.0; W]);
            for l in 0..W {
                let (dx, dy) = (c.ir[0] - px[l], c.ir[1] - py[l]);
                irx[l] = hx[l] * dx + hy[l] * dy;
                iry[l] = hx[l] * dy - hy[l] * dx;
                let (dx, dy) = (c.goal[0] - px[l], c.goal[1] - py[l]);
                uvx[l] = hx[l] * dx + hy[l] * dy;
                uvy[l] = hx[l] * dy - hy[l] * dx;
            }
            for slot in 4..SLOT_COUNT {
                if light_need & (1 << slot) == 0 {
                    continue;
                }
                let (mx, my) = (c.mount_x[slot], c.mount_y[slot]);
                let (sx, sy) = if slot < 8 { (&irx, &iry) } else { (&uvx, &uvy) };
                for l in 0..W {
                    let (vx, vy) = (sx[l] - mx, sy[l] - my);
                    let dsq = vx * vx + vy * vy;
                    let dot = vx * self.dir_x[slot][l] + vy * self.dir_y[slot][l];
                    // `!(a > b)`, not `a <= b`: the scalar test's early return, NaN included.
                    #[allow(clippy::neg_cmp_op_on_partial_ord)]
                    let in_range = !(dsq > self.range_sq[slot][l]);
                    let g =
                        in_range & (dot >= 0.0) & (dot * dot >= dsq * self.cos_half_sq[slot][l]);
                    seen[l] |= if g { 1 << slot } else { 0 };
                }
            }
        }

        // Decide (Rig::decide): the lowest active slot that reads true, or the default
        // rule; with noisy readings, draw `slot` of this step's stream decides each
        // (Rig::read), slot by slot as far as the scalar loop goes.
        let (mut base_s, mut base_dtheta) = ([0.0; W], [0.0; W]);
        for l in 0..W {
            let on = self.on[l];
            let geometric = feel[l] | (seen[l] & on);
            let rule = if !c.noisy {
                if geometric != 0 {
                    geometric.trailing_zeros() as usize
                } else {
                    DEFAULT_RULE as usize
                }
            } else if !self.live[l] {
                DEFAULT_RULE as usize
            } else {
                let noise = self.sensor_noise[l].child(t[l]);
                let mut rule = DEFAULT_RULE as usize;
                let mut m = on;
                while m != 0 {
                    let slot = m.trailing_zeros() as usize;
                    m &= m - 1;
                    let u = noise.unit(slot as u64);
                    let g = geometric >> slot & 1 != 0;
                    let read = if slot < 4 {
                        u < if g { c.tactile_hit } else { c.tactile_false }
                    } else {
                        g & (u >= c.light_miss)
                    };
                    if read {
                        rule = slot;
                        break;
                    }
                }
                rule
            };
            base_s[l] = self.rule_s[l][rule];
            base_dtheta[l] = self.rule_dtheta[l][rule];
        }

        // Move (World::step_from), every lane alike: the gait with its noise, the new
        // heading and the mid-step direction, the full step and its wall test.
        let (mut hraw, mut mraw, mut sv) = ([0.0; W], [0.0; W], [0.0; W]);
        for l in 0..W {
            let (u1, u2) = self.gait_noise[l].unit_pair(t[l]);
            let s = base_s[l] + c.noise_s * (2.0 * u1 - 1.0);
            let dtheta = base_dtheta[l] + c.noise_deg * (2.0 * u2 - 1.0);
            sv[l] = s;
            hraw[l] = self.heading[l] + dtheta;
            mraw[l] = self.heading[l] + dtheta * 0.5;
        }
        let heading = wrap_lanes(&hraw);
        let mid = wrap_lanes(&mraw);
        let (hs, hc) = sin_cos_lanes(&heading);
        let (ms, mc) = sin_cos_lanes(&mid);
        let (mut dx, mut dy) = ([0.0; W], [0.0; W]);
        let (mut nx, mut ny) = ([0.0; W], [0.0; W]);
        let mut todo = 0u64;
        for l in 0..W {
            dx[l] = sv[l] * mc[l];
            dy[l] = sv[l] * ms[l];
            nx[l] = px[l] + dx[l];
            ny[l] = py[l] + dy[l];
            let wall =
                (nx[l] < c.r) | (ny[l] < c.r) | (nx[l] > c.size_minus_r) | (ny[l] > c.size_minus_r);
            let open = self.live[l] & (wall | (near[l] != 0));
            todo |= if open { 1 << l } else { 0 };
        }
        // The block collisions and the slides, lane by lane where a wall or a block is near.
        while todo != 0 {
            let l = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            if !self.collides(c, l, nx[l], ny[l]) {
                continue;
            }
            let (x, y) = (px[l], py[l]);
            let (xs, ys) = (nx[l], ny[l]);
            let (first, second) = if dx[l].abs() >= dy[l].abs() {
                ((xs, y), (x, ys))
            } else {
                ((x, ys), (xs, y))
            };
            (nx[l], ny[l]) = if !self.collides(c, l, first.0, first.1) {
                first
            } else if !self.collides(c, l, second.0, second.1) {
                second
            } else {
                (x, y)
            };
        }

        let mut finished = [false; W];
        for l in 0..W {
            self.px[l] = nx[l];
            self.py[l] = ny[l];
            self.heading[l] = heading[l];
            self.fx[l] = hc[l];
            self.fy[l] = hs[l];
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
