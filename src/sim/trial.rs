//! One trial: sense, pick a gait, move, until the goal or the step limit (SPEC section 8).

use glam::DVec2;

use super::env::Environment;
use super::geom::Block;
use super::params::NoiseProfile;
use super::rng::{Purpose, Stream};
use super::sensor::{Design, Rig, SLOT_COUNT};
use super::world::{Pose, World};

/// Identifies a trial's random draws: `(seed, generation, individual, trial)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrialKey {
    /// Run (or evaluation) seed.
    pub seed: u64,
    /// GA generation; [`TrialKey::FRESH`] for trials outside a GA run.
    pub generation: u64,
    /// Individual index in the population (0 outside a run).
    pub individual: u64,
    /// Trial index.
    pub trial: u64,
}

impl TrialKey {
    /// The generation index used by fresh trials (`simulate`, `evaluate`, reports), so they
    /// never coincide with a training trial of the same seed.
    pub const FRESH: u64 = u64::MAX;

    /// Trial `trial` of a fresh evaluation with `seed`.
    pub fn fresh(seed: u64, trial: u64) -> Self {
        Self {
            seed,
            generation: Self::FRESH,
            individual: 0,
            trial,
        }
    }

    /// The stream of `purpose` for this trial.
    pub fn stream(&self, purpose: Purpose) -> Stream {
        Stream::new(self.seed, purpose)
            .child(self.generation)
            .child(self.individual)
            .child(self.trial)
    }
}

/// How a trial is set up beyond its key.
#[derive(Clone, Debug)]
pub struct TrialOptions<'a> {
    /// The world's noise profile (with `--no-noise` already applied).
    pub profile: &'a NoiseProfile,
    /// Whether blocks are jittered (false: nominal centres).
    pub jitter: bool,
    /// A start pose given by hand instead of the random one.
    pub start: Option<Pose>,
    /// Step limit; the profile's own when `None`.
    pub steps: Option<u32>,
}

impl TrialOptions<'_> {
    /// The trial's step limit T.
    pub fn step_limit(&self) -> u32 {
        self.steps.unwrap_or(self.profile.steps)
    }
}

/// The result of one trial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialOutcome {
    /// Step at which the goal was reached, if it was.
    pub reached_at: Option<u32>,
    /// Steps taken (= `reached_at`, or the limit).
    pub steps: u32,
    /// The step limit T the trial ran under.
    pub limit: u32,
    /// Final pose.
    pub end: Pose,
    /// Distance from the final centre to the goal.
    pub final_distance: f64,
}

/// Watches a trial as it runs. The GA uses [`NoObserver`]; `simulate` records everything.
pub trait Observer {
    /// Whether [`Observer::step`] wants every slot's reading (slower than stopping at the
    /// first detection, same decisions).
    const DETECTIONS: bool;
    /// Called once with the start pose and the blocks as placed.
    fn start(&mut self, _pose: Pose, _blocks: &[Block], _rig: &Rig) {}
    /// Called after step `t` with the new pose, the gait and rule chosen at its start, and
    /// (if [`Observer::DETECTIONS`]) the readings they were chosen from.
    fn step(
        &mut self,
        _t: u32,
        _pose: Pose,
        _gait: u8,
        _rule: u8,
        _detections: &[bool; SLOT_COUNT],
    ) {
    }
}

/// Observes nothing.
pub struct NoObserver;

impl Observer for NoObserver {
    const DETECTIONS: bool = false;
}

/// The random start pose of a trial: `start +/- spread` in x and y, heading `U[0, 360)`.
pub fn random_start(world: &World, stream: Stream) -> Pose {
    let [x, y] = world.robot.start;
    let s = world.robot.start_spread;
    Pose::new(
        x + stream.uniform(0, -s, s),
        y + stream.uniform(1, -s, s),
        stream.uniform(2, 0.0, 360.0),
    )
}

/// Places the blocks of a trial (jittered or nominal) into `blocks`.
pub fn place_blocks(
    world: &World,
    env: &Environment,
    key: &TrialKey,
    jitter: bool,
    blocks: &mut Vec<Block>,
) {
    if jitter {
        env.place_blocks(&world.colony, key.stream(Purpose::Jitter), blocks);
    } else {
        blocks.clear();
        blocks.extend(env.nominal_blocks(&world.colony));
    }
}

/// Runs one trial of `design`. `blocks` is scratch space (reused across trials).
pub fn run_trial<O: Observer>(
    world: &World,
    env: &Environment,
    design: &Design,
    key: &TrialKey,
    opts: &TrialOptions,
    blocks: &mut Vec<Block>,
    observer: &mut O,
) -> TrialOutcome {
    place_blocks(world, env, key, opts.jitter, blocks);
    let profile = opts.profile;
    let rig = Rig::new(
        design,
        world,
        profile,
        key.stream(Purpose::SensorCalibration),
    );
    let mut pose = opts
        .start
        .unwrap_or_else(|| random_start(world, key.stream(Purpose::StartPose)));
    observer.start(pose, blocks, &rig);
    let gait_noise = key.stream(Purpose::GaitNoise);
    let sensor_noise = key.stream(Purpose::SensorNoise);
    let (ns, nd) = (profile.gait_noise_s, profile.gait_noise_deg);
    let limit = opts.step_limit();
    let near_sq = world.near_radius_sq(ns);
    // Blocks within reach of this step's feelers and footprint: usually none or a couple of
    // the eight, so sensing and collision tests skip most of them (the results are the same).
    let mut near = Vec::with_capacity(blocks.len());
    let mut h = pose.forward();
    let mut reached_at = None;
    let mut t = 0;
    while t < limit {
        t += 1;
        near.clear();
        near.extend(
            blocks
                .iter()
                .filter(|b| (b.center - pose.pos).length_squared() <= near_sq),
        );
        let blocks = near.as_slice();
        // Only noisy profiles draw sensor noise; the ideal world skips the key derivation.
        let noise = if rig.noisy() {
            sensor_noise.child(t as u64)
        } else {
            sensor_noise
        };
        let (rule, gait, detections) = if O::DETECTIONS {
            let (d, rule, gait) = rig.sense_all(pose.pos, h, world, blocks, noise);
            (rule, gait, d)
        } else {
            let (rule, gait) = rig.decide(pose.pos, h, world, blocks, noise);
            (rule, gait, [false; SLOT_COUNT])
        };
        let (s, dtheta) = world.gaits.step(gait);
        let n = 2 * t as u64;
        let s = s + gait_noise.uniform(n, -ns, ns);
        let dtheta = dtheta + gait_noise.uniform(n + 1, -nd, nd);
        (pose, h) = world.step_from(pose, s, dtheta, blocks);
        observer.step(t, pose, gait, rule, &detections);
        if world.at_goal(pose.pos) {
            reached_at = Some(t);
            break;
        }
    }
    TrialOutcome {
        reached_at,
        steps: t,
        limit,
        end: pose,
        final_distance: (pose.pos - world.goal).length(),
    }
}

/// One recorded step of a trial (entry 0 is the start, with no gait or rule).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Step number t (0 = start).
    pub t: u32,
    /// Pose after step t.
    pub pose: Pose,
    /// Gait chosen at the start of step t.
    pub gait: Option<u8>,
    /// Rule (0..12) that fired at the start of step t.
    pub rule: Option<u8>,
    /// Readings the rule was chosen from.
    pub detections: [bool; SLOT_COUNT],
}

/// A whole trial, recorded: for `simulate`, figures and the studio's replay.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Blocks as placed in this trial.
    pub blocks: Vec<Block>,
    /// Effective (range, full spread) per slot in this trial.
    pub sensor_geometry: [(f64, f64); SLOT_COUNT],
    /// Frames 0..=steps.
    pub frames: Vec<Frame>,
    /// How it ended.
    pub outcome: TrialOutcome,
}

impl Trajectory {
    /// The path of the robot's centre.
    pub fn path(&self) -> impl Iterator<Item = DVec2> + '_ {
        self.frames.iter().map(|f| f.pose.pos)
    }
}

struct Recorder {
    blocks: Vec<Block>,
    geometry: [(f64, f64); SLOT_COUNT],
    frames: Vec<Frame>,
}

impl Observer for Recorder {
    const DETECTIONS: bool = true;
    fn start(&mut self, pose: Pose, blocks: &[Block], rig: &Rig) {
        self.blocks = blocks.to_vec();
        self.geometry = rig.effective;
        self.frames.push(Frame {
            t: 0,
            pose,
            gait: None,
            rule: None,
            detections: [false; SLOT_COUNT],
        });
    }
    fn step(&mut self, t: u32, pose: Pose, gait: u8, rule: u8, detections: &[bool; SLOT_COUNT]) {
        self.frames.push(Frame {
            t,
            pose,
            gait: Some(gait),
            rule: Some(rule),
            detections: *detections,
        });
    }
}

/// Runs and records one trial; the outcome is the same as [`run_trial`]'s.
pub fn record_trial(
    world: &World,
    env: &Environment,
    design: &Design,
    key: &TrialKey,
    opts: &TrialOptions,
) -> Trajectory {
    let mut rec = Recorder {
        blocks: Vec::new(),
        geometry: [(0.0, 0.0); SLOT_COUNT],
        frames: Vec::new(),
    };
    let mut scratch = Vec::new();
    let outcome = run_trial(world, env, design, key, opts, &mut scratch, &mut rec);
    Trajectory {
        blocks: rec.blocks,
        sensor_geometry: rec.geometry,
        frames: rec.frames,
        outcome,
    }
}
