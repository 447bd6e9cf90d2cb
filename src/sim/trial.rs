//! One trial: sense, pick a gait, move, until the goal or the step limit (docs/model.md, "Trials and noise").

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

impl<'a> TrialOptions<'a> {
    /// The options of training and of fresh evaluations: jittered blocks, a random start,
    /// the profile's own step limit.
    pub fn training(profile: &'a NoiseProfile) -> Self {
        Self {
            profile,
            jitter: true,
            start: None,
            steps: None,
        }
    }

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

/// A trial in progress: its placed blocks, calibrated sensors, pose and random streams.
/// [`run_trial`] steps one to the end; [`run_trials`] steps several in lockstep.
///
/// The batch evaluator (`crate::sim::batch`) starts its trials here too and reads the
/// crate-visible fields into its lanes, so both paths share one setup.
pub struct TrialRun<'w> {
    world: &'w World,
    pub(crate) rig: Rig,
    pub(crate) blocks: Vec<Block>,
    /// Blocks within reach of this step's feelers and footprint: usually none or a couple of
    /// the eight, so sensing and collision tests skip most of them (results are the same).
    near: Vec<Block>,
    pub(crate) pose: Pose,
    pub(crate) forward: DVec2,
    pub(crate) gait_noise: Stream,
    pub(crate) sensor_noise: Stream,
    noise_s: f64,
    noise_deg: f64,
    near_sq: f64,
    pub(crate) limit: u32,
    t: u32,
    reached_at: Option<u32>,
}

impl<'w> TrialRun<'w> {
    /// Places the blocks, calibrates the sensors and draws the start pose. `blocks` is
    /// scratch space (its allocation is reused).
    pub fn start(
        world: &'w World,
        env: &Environment,
        design: &Design,
        key: &TrialKey,
        opts: &TrialOptions,
        mut blocks: Vec<Block>,
    ) -> Self {
        place_blocks(world, env, key, opts.jitter, &mut blocks);
        let profile = opts.profile;
        let rig = Rig::new(
            design,
            world,
            profile,
            key.stream(Purpose::SensorCalibration),
        );
        let pose = opts
            .start
            .unwrap_or_else(|| random_start(world, key.stream(Purpose::StartPose)));
        Self {
            world,
            rig,
            near: Vec::with_capacity(blocks.len()),
            blocks,
            forward: pose.forward(),
            pose,
            gait_noise: key.stream(Purpose::GaitNoise),
            sensor_noise: key.stream(Purpose::SensorNoise),
            noise_s: profile.gait_noise_s,
            noise_deg: profile.gait_noise_deg,
            near_sq: world.near_radius_sq(profile.gait_noise_s),
            limit: opts.step_limit(),
            t: 0,
            reached_at: None,
        }
    }

    /// Whether the trial has reached the goal or its step limit.
    #[inline]
    pub fn finished(&self) -> bool {
        self.reached_at.is_some() || self.t >= self.limit
    }

    /// One step: sense, pick the gait, move, test the goal. Call only while not finished.
    #[inline(always)]
    pub fn step<O: Observer>(&mut self, observer: &mut O) {
        let world = self.world;
        self.t += 1;
        let t = self.t;
        let pos = self.pose.pos;
        let near_sq = self.near_sq;
        self.near.clear();
        self.near.extend(
            self.blocks
                .iter()
                .filter(|b| (b.center - pos).length_squared() <= near_sq),
        );
        let blocks = self.near.as_slice();
        // Only noisy profiles draw sensor noise; the ideal world skips the key derivation.
        let noise = if self.rig.noisy() {
            self.sensor_noise.child(t as u64)
        } else {
            self.sensor_noise
        };
        let (rule, gait, detections) = if O::DETECTIONS {
            let (d, rule, gait) = self.rig.sense_all(pos, self.forward, world, blocks, noise);
            (rule, gait, d)
        } else {
            let (rule, gait) = self.rig.decide(pos, self.forward, world, blocks, noise);
            (rule, gait, [false; SLOT_COUNT])
        };
        let (s, dtheta) = world.gaits.step(gait);
        // Draw t gives both noises: its high and low 32 bits (resolution 2^-32 of the range).
        let (u1, u2) = self.gait_noise.unit_pair(t as u64);
        let s = s + self.noise_s * (2.0 * u1 - 1.0);
        let dtheta = dtheta + self.noise_deg * (2.0 * u2 - 1.0);
        (self.pose, self.forward) = world.step_from(self.pose, s, dtheta, blocks);
        observer.step(t, self.pose, gait, rule, &detections);
        if world.at_goal(self.pose.pos) {
            self.reached_at = Some(t);
        }
    }

    /// How it ended (or stands).
    pub fn outcome(&self) -> TrialOutcome {
        TrialOutcome {
            reached_at: self.reached_at,
            steps: self.t,
            limit: self.limit,
            end: self.pose,
            final_distance: (self.pose.pos - self.world.goal).length(),
        }
    }

    /// Gives the block buffer back for reuse.
    pub fn into_blocks(self) -> Vec<Block> {
        self.blocks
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
    let mut run = TrialRun::start(world, env, design, key, opts, std::mem::take(blocks));
    observer.start(run.pose, &run.blocks, &run.rig);
    while !run.finished() {
        run.step(observer);
    }
    let out = run.outcome();
    *blocks = run.into_blocks();
    out
}

/// Runs several trials of one design in lockstep and returns their outcomes, equal to
/// running each with [`run_trial`]. Each step of a trial depends on the one before (sense,
/// decide, move), so a lone trial leaves the CPU waiting on that chain; interleaving
/// independent trials lets it overlap them.
pub fn run_trials(
    world: &World,
    env: &Environment,
    design: &Design,
    keys: &[TrialKey],
    opts: &TrialOptions,
) -> Vec<TrialOutcome> {
    let mut runs: Vec<TrialRun> = keys
        .iter()
        .map(|k| {
            TrialRun::start(
                world,
                env,
                design,
                k,
                opts,
                Vec::with_capacity(env.blocks.len()),
            )
        })
        .collect();
    loop {
        let mut active = false;
        for r in runs.iter_mut() {
            if !r.finished() {
                r.step(&mut NoObserver);
                active = true;
            }
        }
        if !active {
            break;
        }
    }
    runs.iter().map(TrialRun::outcome).collect()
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

/// Records `trials` fresh trials of `design` keyed by `seed`: trial k is trial k of
/// `evaluate --seed SEED` ([`TrialKey::fresh`]).
pub fn record_fresh(
    world: &World,
    env: &Environment,
    design: &Design,
    opts: &TrialOptions,
    seed: u64,
    trials: u32,
) -> Vec<Trajectory> {
    (0..trials)
        .map(|k| record_trial(world, env, design, &TrialKey::fresh(seed, k as u64), opts))
        .collect()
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
