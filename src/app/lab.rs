//! The design lab: a design edited by hand, and its paths in fresh trials.
//!
//! The lab holds a [`Chromosome`], never a second representation of it: every edit
//! ([`LabEdit`]) goes through the one codec of [`crate::ga::chromosome`] (decode, change
//! the design, encode) and writes back only the bits of the field it changes, so the 212
//! bits are always a valid chromosome that decodes to the edited design, and a loaded
//! chromosome's other fields keep their exact bits (a raw angle gene of 360..511 stays as
//! it was until its angle is edited).
//!
//! Its fresh trials are computed on a thread of their own ([`LabWorker`]), never on the UI
//! thread: each edit sends a [`LabJob`]; a newer job supersedes a pending one, even in the
//! middle of its trials. Trial k is trial k of `hexevo evaluate` ([`TrialKey::fresh`] with
//! the configuration's `evaluation.seed`), and the success rate and mean fitness are
//! [`FreshEvaluation::of_outcomes`], the formula `evaluate` prints.

use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Arc;
use std::time::Duration;

use super::platform::{Background, Work};
use super::replay::Shown;
use crate::experiment::ExperimentConfig;
use crate::ga::chromosome::{fields, FieldKind};
use crate::ga::{Chromosome, FreshEvaluation};
use crate::sim::sensor::{Design, SensorKind, DEFAULT_RULE, SLOT_COUNT};
use crate::sim::{record_trial, Environment, Trajectory, TrialKey, TrialOptions, World};

/// Fresh trials the lab runs by default.
pub const DEFAULT_TRIALS: u32 = 30;
/// The most fresh trials the lab runs.
pub const MAX_TRIALS: u32 = 1000;
/// The largest range gene (5 bits).
pub const MAX_RANGE_CODE: u8 = 31;

/// One edit of a design.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LabEdit {
    /// Switch sensor `slot` on (true) or off.
    Enable(usize, bool),
    /// Point sensor `slot` at this angle: degrees clockwise from forward, taken modulo 360.
    Angle(usize, u16),
    /// Set light sensor `slot`'s range gene (range = `range_step` x the gene; clamped to
    /// 0..=31). Tactile slots have no range gene: the edit does nothing there.
    Range(usize, u8),
    /// Set rule `rule`'s gait (rules 0..11 belong to the sensors, 12 is the default rule;
    /// the gene has 4 bits: taken modulo 16).
    Gait(usize, u8),
}

impl LabEdit {
    /// The field of the chromosome this edit writes (None: an edit that changes nothing,
    /// such as a tactile slot's range or a slot past 11).
    pub fn field(self) -> Option<FieldKind> {
        match self {
            LabEdit::Enable(s, _) if s < SLOT_COUNT => Some(FieldKind::Enable),
            LabEdit::Angle(s, _) if s < SLOT_COUNT => Some(FieldKind::Angle(s)),
            LabEdit::Range(s, _)
                if s < SLOT_COUNT && SensorKind::of_slot(s) != SensorKind::Tactile =>
            {
                Some(FieldKind::Range(s))
            }
            LabEdit::Gait(r, _) if r <= DEFAULT_RULE as usize => Some(FieldKind::Gait(r)),
            _ => None,
        }
    }

    /// The edit applied to a decoded design.
    pub fn apply_to_design(self, d: &mut Design) {
        if self.field().is_none() {
            return;
        }
        match self {
            LabEdit::Enable(s, on) => d.sensors[s].enabled = on,
            LabEdit::Angle(s, a) => d.sensors[s].angle_deg = a % 360,
            LabEdit::Range(s, v) => d.sensors[s].range_code = v.min(MAX_RANGE_CODE),
            LabEdit::Gait(r, g) if r == DEFAULT_RULE as usize => d.default_gait = g % 16,
            LabEdit::Gait(r, g) => d.sensors[r].gait = g % 16,
        }
    }

    /// The edit applied to a chromosome through the codec: decode, edit the design,
    /// encode, and take only the edited field's bits from the encoding.
    pub fn apply(self, c: &mut Chromosome) {
        let Some(kind) = self.field() else { return };
        let mut d = c.decode();
        self.apply_to_design(&mut d);
        let encoded = Chromosome::encode(&d);
        let f = fields()
            .iter()
            .find(|f| f.kind == kind)
            .expect("every field kind is in the layout");
        for p in f.from..f.to {
            c.set_bit(p, encoded.bit(p));
        }
    }
}

/// The range gene nearest to `units` (snapped to steps of `range_step`, clamped to
/// 0..=31): what dragging a light cone's tip to `units` from its mount sets.
pub fn range_code_of(units: f64, range_step: f64) -> u8 {
    if !(units.is_finite() && range_step > 0.0) {
        return 0;
    }
    (units / range_step)
        .round()
        .clamp(0.0, MAX_RANGE_CODE as f64) as u8
}

/// The angle (0..359, clockwise from forward) of a direction in the robot frame (+x
/// forward, +y right): what dragging a sensor's handle to that direction sets.
pub fn angle_of(forward: f64, right: f64) -> u16 {
    let a = right.atan2(forward).to_degrees().round();
    (a.rem_euclid(360.0) as u16) % 360
}

/// Which handle of a sensor is dragged on the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Handle {
    /// The knob (a feeler's tip): turns the sensor.
    Angle,
    /// A light cone's tip: sets its range.
    Range,
}

/// What the lab's trials are run in: the world, the environment and the configuration's
/// fitness, training profile and fresh-trial seed.
#[derive(Clone, Debug, PartialEq)]
pub struct LabContext {
    /// The configuration (fitness weights, profile, `evaluation.seed`).
    pub config: ExperimentConfig,
    /// The environment.
    pub env: Environment,
}

/// One computation asked of the lab's worker.
#[derive(Clone, Debug)]
pub struct LabJob {
    /// Increases with every job; a result carries its job's id.
    pub id: u64,
    /// The design.
    pub chromosome: Chromosome,
    /// Fresh trials to run.
    pub trials: u32,
    /// What they are run in.
    pub context: Arc<LabContext>,
}

/// What the lab's worker computed for one job.
#[derive(Clone, Debug)]
pub struct LabResult {
    /// The job's id.
    pub id: u64,
    /// The design.
    pub chromosome: Chromosome,
    /// Its fresh trials, recorded (trial k is `evaluate`'s trial k).
    pub trials: Arc<Vec<Trajectory>>,
    /// Their success rate and mean fitness.
    pub evaluation: FreshEvaluation,
    /// The environment's name (for the label).
    pub env_name: String,
}

/// Runs a job's fresh trials; `superseded` is asked between trials and abandons the job
/// (returns None) when it says a newer one is waiting.
pub fn compute(job: &LabJob, mut superseded: impl FnMut() -> bool) -> Option<LabResult> {
    let cfg = &job.context.config;
    let world: World = cfg.world();
    let profile = cfg.noise_profile(&cfg.profile).ok()?;
    let opts = TrialOptions::training(profile);
    let design = job.chromosome.decode();
    let mut trials = Vec::with_capacity(job.trials as usize);
    for k in 0..job.trials {
        if superseded() {
            return None;
        }
        let key = TrialKey::fresh(cfg.evaluation.seed, k as u64);
        trials.push(record_trial(&world, &job.context.env, &design, &key, &opts));
    }
    let outcomes: Vec<_> = trials.iter().map(|t| t.outcome).collect();
    Some(LabResult {
        id: job.id,
        chromosome: job.chromosome,
        evaluation: FreshEvaluation::of_outcomes(&design, &cfg.fitness, &outcomes),
        trials: Arc::new(trials),
        env_name: job.context.env.name.clone(),
    })
}

/// The lab's trials as [`Work`]: the newest job wins (a job waiting when a trial ends
/// supersedes the one being computed).
struct LabWork {
    pending: Option<LabJob>,
    results: Sender<LabResult>,
    wake: Box<dyn Fn() + Send>,
}

impl Work for LabWork {
    type Command = LabJob;

    fn handle(&mut self, job: LabJob) -> bool {
        // Only the newest of the jobs queued so far is worth computing.
        self.pending = Some(job);
        true
    }

    fn work(&mut self, _budget: Option<Duration>, interrupted: &mut dyn FnMut() -> bool) {
        let Some(job) = self.pending.take() else {
            return;
        };
        if let Some(r) = compute(&job, interrupted) {
            if self.results.send(r).is_ok() {
                (self.wake)();
            }
        }
    }

    fn wants_time(&self) -> Option<Duration> {
        self.pending.as_ref().map(|_| Duration::ZERO)
    }
}

/// The lab's worker: its trials on a thread of their own on the desktop; in a page, which
/// has no threads, each job is computed when it is sent (30 trials take a few
/// milliseconds). Either way the newest job wins. Dropping it ends the thread after its
/// current trial.
pub struct LabWorker {
    work: Background<LabWork>,
    results: Receiver<LabResult>,
}

impl LabWorker {
    /// Starts the worker; `wake` is called after each result (the UI passes
    /// `ctx.request_repaint`).
    pub fn spawn(wake: impl Fn() + Send + 'static) -> std::io::Result<Self> {
        let (rtx, rrx) = channel();
        let work = LabWork {
            pending: None,
            results: rtx,
            wake: Box::new(wake),
        };
        Ok(Self {
            work: Background::start("hexevo-lab", work)?,
            results: rrx,
        })
    }

    /// Sends a job (superseding any pending one); a page computes it now.
    pub fn send(&self, job: LabJob) {
        self.work.send(job);
        self.work.pump(None);
    }

    /// The newest result received since the last call, without waiting.
    pub fn newest(&self) -> Option<LabResult> {
        self.results.try_iter().last()
    }
}

/// The design lab's state.
pub struct Lab {
    /// Whether the lab is open (the view then shows its design and fresh trials).
    pub open: bool,
    /// The design being edited.
    pub chromosome: Chromosome,
    /// Fresh trials to run (default [`DEFAULT_TRIALS`]).
    pub trials: u32,
    /// The sensor slot picked on the robot (its handles are drawn on top).
    pub picked: Option<usize>,
    /// The handle being dragged on the robot.
    pub drag: Option<(usize, Handle)>,
    /// Where the robot canvas was in the last frame (for tests and tools).
    pub canvas_rect: Option<egui::Rect>,
    /// The Save / Load path field.
    pub path_field: String,
    /// What the view showed when the lab opened (shown again when it closes, and the
    /// design "Take the shown design" copies).
    pub outside: Option<Shown>,
    /// The newest result for the current design and context, if it has arrived.
    pub result: Option<Arc<LabResult>>,
    worker: Option<LabWorker>,
    next_id: u64,
    /// The id of the newest job sent.
    requested: Option<u64>,
    /// What the newest job was: design, trials and context.
    sent: Option<(Chromosome, u32, Arc<LabContext>)>,
    /// Why the worker could not start, if it could not.
    pub error: Option<String>,
    /// The design on show the lab last took when it opened ([`Lab::take`]).
    taken: Option<Chromosome>,
}

impl Default for Lab {
    fn default() -> Self {
        Self {
            open: false,
            chromosome: Chromosome::default(),
            trials: DEFAULT_TRIALS,
            picked: None,
            drag: None,
            canvas_rect: None,
            path_field: "design.json".into(),
            outside: None,
            result: None,
            worker: None,
            next_id: 0,
            requested: None,
            sent: None,
            error: None,
            taken: None,
        }
    }
}

/// A change of the design lab asked for by another panel, the page or a test:
/// [`Lab::apply`] does it.
#[derive(Clone, Debug, PartialEq)]
pub enum LabAction {
    /// Edit this design (its fresh trials follow).
    SetDesign(Chromosome),
    /// One edit of the design.
    Edit(LabEdit),
    /// Pick a sensor slot on the robot (its handles drawn on top), or none.
    Pick(Option<usize>),
    /// Set the Save / Load path field.
    SetPath(String),
}

impl Lab {
    /// Does `a`.
    pub fn apply(&mut self, a: LabAction) {
        match a {
            LabAction::SetDesign(c) => self.chromosome = c,
            LabAction::Edit(e) => self.edit(e),
            LabAction::Pick(s) => self.picked = s,
            LabAction::SetPath(p) => self.path_field = p,
        }
    }

    /// The lab opens on `shown`, the design on show, unless that is the design it took
    /// when it last opened (then its own edits since are kept).
    pub fn take(&mut self, shown: Chromosome) {
        if self.taken != Some(shown) {
            self.chromosome = shown;
            self.taken = Some(shown);
        }
    }

    /// Applies an edit to the design (through the codec, [`LabEdit::apply`]).
    pub fn edit(&mut self, e: LabEdit) {
        e.apply(&mut self.chromosome);
    }

    /// Whether a result for the design as it is now has arrived.
    pub fn is_current(&self) -> bool {
        match (&self.result, self.requested) {
            (Some(r), Some(id)) => r.id == id,
            _ => false,
        }
    }

    /// Sends a job if the design, the trial count or the context (`config`, `env`)
    /// changed since the last one (starting the worker on first use). `wake` is what the
    /// worker calls after a result. Returns whether a job was sent.
    pub fn sync(
        &mut self,
        config: &ExperimentConfig,
        env: &Environment,
        wake: impl Fn() + Send + 'static,
    ) -> bool {
        let trials = self.trials.clamp(1, MAX_TRIALS);
        let same_context = matches!(&self.sent, Some((_, _, ctx))
            if ctx.config == *config && ctx.env == *env);
        if same_context
            && matches!(&self.sent, Some((c, n, _)) if *c == self.chromosome && *n == trials)
        {
            return false;
        }
        if self.worker.is_none() {
            match LabWorker::spawn(wake) {
                Ok(w) => self.worker = Some(w),
                Err(e) => {
                    self.error = Some(format!("cannot start the design lab's thread: {e}"));
                    return false;
                }
            }
        }
        let ctx = match (&self.sent, same_context) {
            (Some((_, _, c)), true) => c.clone(),
            _ => Arc::new(LabContext {
                config: config.clone(),
                env: env.clone(),
            }),
        };
        self.next_id += 1;
        let job = LabJob {
            id: self.next_id,
            chromosome: self.chromosome,
            trials,
            context: ctx.clone(),
        };
        if let Some(w) = &self.worker {
            w.send(job);
        }
        self.requested = Some(self.next_id);
        self.sent = Some((self.chromosome, trials, ctx));
        true
    }

    /// Takes the worker's newest result, if it belongs to the newest job (an older one
    /// is dropped: a newer edit superseded it). Returns it when it is new.
    pub fn poll(&mut self) -> Option<Arc<LabResult>> {
        let r = self.worker.as_ref()?.newest()?;
        if Some(r.id) != self.requested {
            return None;
        }
        let r = Arc::new(r);
        self.result = Some(r.clone());
        Some(r)
    }

    /// The shown design of a result: its chromosome with its fresh trials.
    pub fn shown_of(r: &LabResult) -> Shown {
        Shown::new(
            format!(
                "design lab: {} fresh trials in {}",
                r.evaluation.trials, r.env_name
            ),
            None,
            r.chromosome,
            None,
            r.trials.clone(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn edit_strategy() -> impl Strategy<Value = LabEdit> {
        prop_oneof![
            (0usize..12, any::<bool>()).prop_map(|(s, on)| LabEdit::Enable(s, on)),
            (0usize..12, 0u16..720).prop_map(|(s, a)| LabEdit::Angle(s, a)),
            (0usize..12, 0u8..40).prop_map(|(s, v)| LabEdit::Range(s, v)),
            (0usize..13, 0u8..20).prop_map(|(r, g)| LabEdit::Gait(r, g)),
        ]
    }

    proptest! {
        /// Any edit sequence from any chromosome gives a chromosome that decodes to the
        /// design edited the same way, and the bits of fields no edit touched are kept.
        #[test]
        fn any_edit_sequence_decodes_to_the_edited_design(
            words in any::<[u64; 4]>(),
            edits in proptest::collection::vec(edit_strategy(), 0..40),
        ) {
            let start = Chromosome::from_words(words);
            let mut c = start;
            let mut d = start.decode();
            let mut touched = Vec::new();
            for e in &edits {
                e.apply(&mut c);
                e.apply_to_design(&mut d);
                touched.extend(e.field());
                // Valid after every edit: 212 bits that parse back to themselves.
                prop_assert_eq!(Chromosome::parse(&c.to_string()).unwrap(), c);
                prop_assert_eq!(c.decode(), d);
            }
            for f in fields() {
                if !touched.contains(&f.kind) {
                    prop_assert_eq!(c.value(f.from, f.to), start.value(f.from, f.to));
                }
            }
        }
    }

    #[test]
    fn edits_write_their_fields_as_the_codec_does() {
        let mut c = Chromosome::default();
        LabEdit::Enable(8, true).apply(&mut c);
        assert!(c.bit(8));
        LabEdit::Angle(8, 370).apply(&mut c);
        assert_eq!(c.decode().sensors[8].angle_deg, 10);
        LabEdit::Range(8, 99).apply(&mut c);
        assert_eq!(c.decode().sensors[8].range_code, 31);
        let before = c;
        LabEdit::Range(2, 5).apply(&mut c);
        assert_eq!(c, before, "a feeler has no range gene");
        LabEdit::Gait(12, 7).apply(&mut c);
        assert_eq!(c.decode().default_gait, 7);
    }

    #[test]
    fn a_cone_tip_snaps_to_the_14_unit_steps() {
        assert_eq!(range_code_of(0.0, 14.0), 0);
        assert_eq!(range_code_of(6.9, 14.0), 0);
        assert_eq!(range_code_of(7.1, 14.0), 1);
        assert_eq!(range_code_of(140.0, 14.0), 10);
        assert_eq!(range_code_of(1e9, 14.0), 31);
        assert_eq!(range_code_of(-5.0, 14.0), 0);
        assert_eq!(angle_of(1.0, 0.0), 0);
        assert_eq!(angle_of(0.0, 1.0), 90);
        assert_eq!(angle_of(-1.0, 0.0), 180);
        assert_eq!(angle_of(0.0, -1.0), 270);
    }
}
