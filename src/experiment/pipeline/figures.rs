//! What a pipeline asks of whoever draws its figures: [`FigureDrawer`], and the paper's
//! figures it is asked for ([`PaperFigure`]). Defined here, in
//! `experiment`, and implemented outside it (the CLI's PNG drawer on `render`), so the
//! pipelines say which figure with which data and never depend on the renderer.

use std::path::Path;

use crate::error::Result;
use crate::experiment::config::ExperimentConfig;
use crate::experiment::study::search::SearchResults;
use crate::experiment::study::{StudyFigures, StudyResults};
use crate::ga::Chromosome;
use crate::sim::Environment;

/// One titled panel of learning curves: `(generation, mean, best)` fitness rows.
pub type CurvePanel = (String, Vec<(u32, f64, f64)>);

/// A paper environment's best design, read from its run folder.
#[derive(Clone, Debug)]
pub struct PaperDesign {
    /// The environment's name (`table.csv`'s first column).
    pub env_name: String,
    /// The run's configuration.
    pub config: ExperimentConfig,
    /// The run's environment.
    pub env: Environment,
    /// The run's final best design.
    pub chromosome: Chromosome,
}

/// A figure of the paper, with what it is drawn from and its size in pixels.
#[derive(Clone, Copy, Debug)]
pub enum PaperFigure<'a> {
    /// Learning curves, one panel each (a chart: no GPU).
    Curves {
        /// The panels, in order.
        panels: &'a [CurvePanel],
        /// Width.
        width: u32,
        /// Height.
        height: u32,
    },
    /// Fig. 6: each design in its environment, paths of `trials` fresh trials from `seed`
    /// in `config`'s training profile, in a grid, coloured by time.
    BestDesigns {
        /// The designs, one panel each.
        designs: &'a [PaperDesign],
        /// The configuration whose training noise profile the trials use.
        config: &'a ExperimentConfig,
        /// Seed of the fresh trials.
        seed: u64,
        /// Fresh trials drawn per panel.
        trials: u32,
        /// Width.
        width: u32,
        /// Height.
        height: u32,
    },
    /// Fig. 7: one design in its training profile beside its transfer profile, `trials`
    /// fresh trials from `seed` each, `width` wide and as tall as its panels need.
    TwoWorlds {
        /// The design (its own configuration gives both profiles).
        design: &'a PaperDesign,
        /// Seed of the fresh trials.
        seed: u64,
        /// Fresh trials per panel.
        trials: u32,
        /// Width.
        width: u32,
    },
}

/// Draws the figures a pipeline asks for. The paper's are one PNG each ([`PaperFigure`]);
/// a study's are drawn all at once into its `figures/` folder. Only
/// [`paper`](FigureDrawer::paper) must be written: the study methods default to drawing
/// nothing (the report then embeds no figure).
pub trait FigureDrawer {
    /// Whether figures of a scene (Fig. 6, Fig. 7: robots, paths, arenas; a GPU) can be
    /// drawn here; `Err(why)` when not: the pipeline then warns once and leaves them out.
    /// Default: they can.
    fn scenes_ready(&mut self) -> std::result::Result<(), String> {
        Ok(())
    }
    /// Draws `figure` into the PNG `out` (atomically).
    fn paper(&mut self, figure: &PaperFigure<'_>, out: &Path) -> Result<()>;
    /// Draws a study's figures under `out/figures/` and returns what its report embeds.
    /// Default: none.
    fn study(&mut self, _results: &StudyResults, _out: &Path) -> Result<StudyFigures> {
        Ok(StudyFigures::default())
    }
    /// Draws a search study's figures under `out/figures/` and returns `(file, caption)` of
    /// each, as its report embeds them. Default: none.
    fn search_study(
        &mut self,
        _results: &SearchResults,
        _out: &Path,
    ) -> Result<Vec<(String, String)>> {
        Ok(Vec::new())
    }
}
