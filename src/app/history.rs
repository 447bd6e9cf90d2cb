//! The History window's state: a run's history (read from its folder or the page's files,
//! or evolved again for an older folder) and the lineage of one of its individuals, each
//! made by a background [`Job`]; the step of the line of descent on show, and whether the
//! line is being played.

use std::path::PathBuf;
use std::sync::Arc;

use crate::app::platform::clock::Instant;
use crate::app::workbench::Job;
use crate::error::{Error, Result};
use crate::experiment::history::{self, History, Source};
use crate::experiment::lineage::{resolve, Lineage};
use crate::experiment::run::RunFiles;
use crate::experiment::RunDir;

/// Where a run's history is read from.
#[derive(Clone, Debug)]
pub enum HistorySource {
    /// A run folder (the desktop's live run, a browsed run).
    Dir(PathBuf),
    /// A copy of a run's files (the page's live run, held in memory).
    Files(Box<RunFiles>),
}

/// A history and one lineage in it.
pub struct Loaded {
    /// The run's history.
    pub history: Arc<History>,
    /// The lineage on show.
    pub lineage: Lineage,
    /// What it was read from (shown in the window).
    pub from: String,
}

/// Seconds each step of the line of descent stays on show while it plays.
pub const PLAY_STEP_S: f64 = 0.8;

/// The History window's state.
#[derive(Default)]
pub struct HistoryState {
    /// Whether the window is open.
    pub open: bool,
    /// The running load (or lineage).
    pub job: Option<Job<Result<Loaded>>>,
    /// The last history loaded and its lineage.
    pub loaded: Option<Loaded>,
    /// The key step of the lineage on show (index into `Lineage::key_steps`).
    pub step: usize,
    /// Since when the line of descent plays (its start step), while it plays.
    pub playing: Option<(Instant, usize)>,
    /// The folder the pictures are exported to (the desktop's; empty: `history`).
    pub export_dir: String,
    /// The running export.
    pub export_job: Option<Job<Result<Vec<PathBuf>>>>,
}

/// A change of the History window asked for from outside it (a test, a tool):
/// [`HistoryState::apply`] does it.
#[derive(Clone, Debug, PartialEq)]
pub enum HistoryAction {
    /// Open (true) or close the window.
    Open(bool),
    /// Set the folder its pictures are exported into.
    SetExportDir(String),
}

impl HistoryState {
    /// Does `a`.
    pub fn apply(&mut self, a: HistoryAction) {
        match a {
            HistoryAction::Open(on) => self.open = on,
            HistoryAction::SetExportDir(d) => self.export_dir = d,
        }
    }

    /// Starts reading the history of `source` and the lineage of generation
    /// `generation`'s best (the last generation's when `None`), apart from the UI.
    pub fn load(
        &mut self,
        source: HistorySource,
        generation: Option<u32>,
        wake: impl Fn() + Send + 'static,
    ) {
        self.playing = None;
        self.job = Some(Job::spawn_reporting(
            "history",
            move |report: &dyn Fn(String)| {
                // A folder older than its history files is evolved again: say how far.
                let mut progress = |done: u32, of: u32| {
                    report(format!(
                        "History: no lineage.csv, evolving the run again: generation {done} of {of}"
                    ))
                };
                let (h, from) = match &source {
                    HistorySource::Dir(d) => {
                        let rd = RunDir::open(d)?;
                        (
                            history::read_dir(&rd, &mut progress)?,
                            d.display().to_string(),
                        )
                    }
                    HistorySource::Files(f) => (
                        history::read(&Source::Files(f), &mut progress)?,
                        "the run in this page".to_string(),
                    ),
                };
                lineage_of(Arc::new(h), generation, from)
            },
            wake,
        ));
    }

    /// Starts making the lineage of generation `generation`'s best in the history already
    /// loaded.
    pub fn lineage_of(&mut self, generation: u32, wake: impl Fn() + Send + 'static) {
        let Some(l) = &self.loaded else { return };
        let (h, from) = (l.history.clone(), l.from.clone());
        self.playing = None;
        self.job = Some(Job::spawn(
            "lineage",
            move || lineage_of(h, Some(generation), from),
            wake,
        ));
    }

    /// Starts exporting the pictures of the history loaded (`lineage.png`,
    /// `morphology.png`, `descent.gif`) into the export folder, on `gpu` apart from the UI.
    pub fn export(
        &mut self,
        gpu: impl FnOnce() -> Result<crate::render::GpuContext> + Send + 'static,
        world: crate::sim::World,
        dark: bool,
        wake: impl Fn() + Send + 'static,
    ) -> std::result::Result<PathBuf, String> {
        let Some(l) = &self.loaded else {
            return Err("History: load the history first".into());
        };
        let dir = PathBuf::from(if self.export_dir.trim().is_empty() {
            "history"
        } else {
            self.export_dir.trim()
        });
        let (h, lineage) = (l.history.clone(), l.lineage.clone());
        let to = dir.clone();
        self.export_job = Some(Job::spawn(
            "history export",
            move || {
                let title = crate::render::history::morphology_title(
                    h.pedigree.problem(),
                    h.morphology.len(),
                );
                crate::render::history::export_history(
                    &gpu()?,
                    &world,
                    &title,
                    &h.morphology,
                    &lineage,
                    dark,
                    &to,
                )
            },
            wake,
        ));
        Ok(dir)
    }

    /// Whether a load or an export is running.
    pub fn busy(&self) -> bool {
        self.job.is_some() || self.export_job.is_some()
    }

    /// Collects a finished job: its status line.
    pub fn poll(&mut self) -> Option<String> {
        if let Some((r, took)) = self
            .export_job
            .as_ref()
            .and_then(|j| Some((j.poll()?, j.took())))
        {
            self.export_job = None;
            return Some(match r {
                Some(Ok(paths)) => {
                    let names: Vec<String> =
                        paths.iter().map(|p| p.display().to_string()).collect();
                    format!("wrote {} in {took}", names.join(", "))
                }
                Some(Err(e)) => e.to_string(),
                None => "the history export stopped".into(),
            });
        }
        let (r, took) = self
            .job
            .as_ref()
            .and_then(|j| Some((j.poll()?, j.took())))?;
        self.job = None;
        Some(match r {
            Some(Ok(l)) => {
                let who = l.lineage.individual;
                let msg = format!(
                    "history of {}: {} generations{}; lineage of generation {} #{} in {took}",
                    l.from,
                    l.history.morphology.len(),
                    if l.history.recomputed {
                        " (evolved again: the folder has no lineage.csv)"
                    } else {
                        ""
                    },
                    who.generation,
                    who.index
                );
                self.step = l.lineage.key_steps.len().saturating_sub(1);
                self.loaded = Some(l);
                msg
            }
            Some(Err(e)) => e.to_string(),
            None => "the history stopped".into(),
        })
    }

    /// Advances a playing line of descent: the step to show now, when it changed (the
    /// line stops at its last step).
    pub fn advance(&mut self) -> Option<usize> {
        let (since, from) = self.playing?;
        let n = self.loaded.as_ref()?.lineage.key_steps.len();
        let at = from + (since.elapsed().as_secs_f64() / PLAY_STEP_S) as usize;
        let at = at.min(n.saturating_sub(1));
        if at + 1 >= n {
            self.playing = None;
        }
        (at != self.step).then(|| {
            self.step = at;
            at
        })
    }

    /// The chromosome of key step `k` of the lineage on show.
    pub fn chromosome_at(&self, k: usize) -> Option<crate::ga::Chromosome> {
        let l = &self.loaded.as_ref()?.lineage;
        let s = &l.line[l.key_steps.get(k)?.at];
        crate::ga::Chromosome::parse(&s.chromosome).ok()
    }
}

fn lineage_of(h: Arc<History>, generation: Option<u32>, from: String) -> Result<Loaded> {
    let who = resolve(&h.pedigree, generation, None)
        .map_err(|e| Error::input(format!("History: {e}")))?;
    let lineage = Lineage::of(&h, who);
    Ok(Loaded {
        history: h,
        lineage,
        from,
    })
}
