//! The pipelines: what `hexevo paper` and `hexevo study` do from start to end, as library
//! functions, so that a program can run the paper with its figures, or a study, without the
//! command line. Each pipeline executes its sweeps through an [`Executor`] (every local core
//! or a Slurm array, submitted and waited for) and draws its figures through a
//! [`FigureDrawer`], a trait defined here and implemented by the renderer's user (the CLI's
//! PNG drawer): `experiment` says *which* figure with which data, never *how* it is drawn,
//! so it does not depend on `render`.
//!
//! - [`figures`]: the [`FigureDrawer`] trait and the figures it draws ([`PaperFigure`]);
//! - [`executor`]: [`Executor`], [`ExecHooks`] (progress and messages), the local
//!   execution's outcome ([`finish_local`]);
//! - [`paper`]: [`run_paper`], the paper's figures ([`paper_figures`]) and the readers of a
//!   paper folder they are drawn from ([`paper_curves`], [`paper_designs`]);
//! - [`study`]: [`run_study_plan`], a study's stages, report, figures and docs copy.

pub mod executor;
pub mod figures;
pub mod paper;
pub mod study;

pub use crate::experiment::run::Quiet;
pub use executor::{finish_local, ExecHooks, Executor, ExecutorKind};
pub use figures::{CurvePanel, FigureDrawer, PaperDesign, PaperFigure};
pub use paper::{
    paper_best_runs, paper_curves, paper_designs, paper_figures, run_paper, PaperJob, PaperOutcome,
    PaperReport,
};
pub use study::{run_study_plan, StudyJob, StudyOutcome};
