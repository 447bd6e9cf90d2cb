//! A batch's lanes: what every lane shares ([`Ctx`]), each lane's trial in
//! structure-of-arrays form ([`Lanes`]), the lane-wide trig and wrap, and starting a trial in
//! a lane.

// Lane loops index by lane on purpose (`for l in 0..W` over several arrays is what the
// vectorizer turns into one instruction per operation), and combine comparisons with the
// non-short-circuit `&` / `|` (a `&&` or `Range::contains` is a branch per lane).
#![allow(clippy::needless_range_loop, clippy::manual_range_contains)]

use glam::DVec2;

use super::feed::{Feed, Job};
use crate::sim::env::Environment;
use crate::sim::geom::{sin_cos_reduced, wrap_deg, Block};
use crate::sim::rng::{Purpose, Stream};
use crate::sim::sensor::{mount, DEFAULT_RULE, SLOT_COUNT};
use crate::sim::trial::{TrialOptions, TrialOutcome, TrialRun};
use crate::sim::world::{Pose, World};

/// What every lane of a batch shares: the world's constants as the hot loop reads them.
pub(super) struct Ctx<'a> {
    pub(super) world: &'a World,
    pub(super) env: &'a Environment,
    pub(super) opts: &'a TrialOptions<'a>,
    /// Mount point of each slot in the robot frame ([`mount`], as the rig has it), x and y
    /// apart so that a group of four slots is one vector.
    pub(super) mount_x: [f64; SLOT_COUNT],
    pub(super) mount_y: [f64; SLOT_COUNT],
    pub(super) feeler_length: f64,
    pub(super) size: f64,
    pub(super) r: f64,
    pub(super) size_minus_r: f64,
    pub(super) r_sq: f64,
    pub(super) feeler_reach_sq: f64,
    pub(super) near_sq: f64,
    /// The block side, and half of it as [`Block::new`] computes it.
    pub(super) block_size: f64,
    pub(super) half_block: f64,
    pub(super) goal: [f64; 2],
    pub(super) goal_radius_sq: f64,
    pub(super) ir: [f64; 2],
    pub(super) noise_s: f64,
    pub(super) noise_deg: f64,
    pub(super) noisy: bool,
    pub(super) light_miss: f64,
    pub(super) tactile_hit: f64,
    pub(super) tactile_false: f64,
}

impl<'a> Ctx<'a> {
    pub(super) fn new(world: &'a World, env: &'a Environment, opts: &'a TrialOptions<'a>) -> Self {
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
pub(super) const FEELER_BITS: u64 = 0xF;
/// Bits of the light slots (IR 4..7, UV 8..11) in a slot mask.
pub(super) const LIGHT_BITS: u64 = 0xFF0;

/// W trials in progress. What every lane does alike each step (the near-block test, the
/// feelers' wall test, the light cones, the gait draw, the trig, the move, the wall and
/// goal tests) is structure-of-arrays, one lane per vector element; the work that depends
/// on a lane's own near blocks (a feeler against a block, a footprint against a block, a
/// slide) runs lane by lane over that lane's near blocks alone, so its cost follows each
/// lane's work rather than the union of all lanes'.
pub(super) struct Lanes<const W: usize> {
    /// Whether the lane holds a running trial (an idle lane computes but is never read).
    pub(super) live: [bool; W],
    pub(super) job: [usize; W],
    pub(super) px: [f64; W],
    pub(super) py: [f64; W],
    pub(super) heading: [f64; W],
    pub(super) fx: [f64; W],
    pub(super) fy: [f64; W],
    pub(super) t: [u64; W],
    pub(super) limit: [u64; W],
    pub(super) reached: [bool; W],
    pub(super) gait_noise: [Stream; W],
    pub(super) sensor_noise: [Stream; W],
    /// Per lane, bit `slot` set where the rig has the slot active (enabled and able to
    /// detect). Lane masks are u64 throughout, as wide as the f64 lanes they are
    /// computed beside, so that a test's result is merged with a select and no repacking.
    pub(super) on: [u64; W],
    pub(super) dir_x: [[f64; W]; SLOT_COUNT],
    pub(super) dir_y: [[f64; W]; SLOT_COUNT],
    pub(super) range_sq: [[f64; W]; SLOT_COUNT],
    pub(super) cos_half_sq: [[f64; W]; SLOT_COUNT],
    /// Per lane, the displacement and turn of each rule's gait (index 12 the default rule;
    /// 13..15 unused), looked up once per step by the rule that fired.
    pub(super) rule_s: [[f64; 16]; W],
    pub(super) rule_dtheta: [[f64; 16]; W],
    /// Block centres, per block one value per lane (each lane's trial has its own jitter).
    pub(super) cx: Vec<[f64; W]>,
    pub(super) cy: Vec<[f64; W]>,
    /// This step's near blocks per lane, bit `b` for block `b` (TrialRun's near list).
    pub(super) near: [u64; W],
    pub(super) scratch: Vec<Block>,
}

#[inline(always)]
pub(super) fn any<const W: usize>(m: &[bool; W]) -> bool {
    m.iter().fold(false, |a, &b| a | b)
}

/// [`wrap_deg`] of every lane: its fast paths as selects, and the scalar function itself
/// for all lanes in the rare step where one lane is outside `[-360, 720)`.
#[inline(always)]
pub(super) fn wrap_lanes<const W: usize>(x: &[f64; W]) -> [f64; W] {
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
pub(super) fn sin_cos_lanes<const W: usize>(h: &[f64; W]) -> ([f64; W], [f64; W]) {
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
    pub(super) fn new(blocks: usize) -> Self {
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
    pub(super) fn outcome(&self, l: usize, world: &World) -> TrialOutcome {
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
    pub(super) fn fill(&mut self, l: usize, c: &Ctx, jobs: &[Job], feed: &mut dyn Feed) {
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
    pub(super) fn collides(&self, c: &Ctx, l: usize, x: f64, y: f64) -> bool {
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
}
