//! The CLI's [`FigureDrawer`]: the paper's figures as PNG files (the learning curves with
//! plotters on the CPU; Fig. 6 and Fig. 7 on the headless GPU) and a study's charts, and the
//! Fig. 6 / Fig. 7 builders that `hexevo render --figure 6|7` shares with it.

use std::path::Path;

use crate::error::Result;
use crate::experiment::pipeline::{FigureDrawer, PaperDesign, PaperFigure};
use crate::experiment::study::search::SearchResults;
use crate::experiment::study::{StudyFigures, StudyResults};
use crate::experiment::ExperimentConfig;
use crate::render::build::PathColoring;
use crate::render::charts::curves::plot_curves;
use crate::render::charts::study::{draw_search_study, draw_study};
use crate::render::figures::{design_panel, figure6, figure7, record_trials, DesignView};
use crate::render::{save_png_atomic, Figure, GpuContext, Offscreen};

/// Draws every figure a pipeline asks for into PNG files. The GPU is opened on the first
/// scene figure (or [`FigureDrawer::scenes_ready`]) and kept for the next.
#[derive(Default)]
pub struct PngFigures {
    gpu: Option<(GpuContext, Offscreen)>,
}

impl PngFigures {
    /// The offscreen renderer, opened on first use.
    fn offscreen(&mut self) -> std::result::Result<&mut Offscreen, crate::render::RenderError> {
        if self.gpu.is_none() {
            let ctx = GpuContext::headless()?;
            let off = Offscreen::new(&ctx);
            self.gpu = Some((ctx, off));
        }
        Ok(&mut self.gpu.as_mut().expect("opened above").1)
    }

    /// Renders `figure` at `width` x `height` into the PNG `out`.
    fn save(&mut self, figure: &Figure, width: u32, height: u32, out: &Path) -> Result<()> {
        let img = self.offscreen()?.render_figure(figure, width, height)?;
        save_png_atomic(&img, out)?;
        Ok(())
    }
}

impl FigureDrawer for PngFigures {
    fn scenes_ready(&mut self) -> std::result::Result<(), String> {
        self.offscreen().map(|_| ()).map_err(|e| e.to_string())
    }

    fn paper(&mut self, figure: &PaperFigure<'_>, out: &Path) -> Result<()> {
        match *figure {
            PaperFigure::Curves {
                panels,
                width,
                height,
            } => Ok(plot_curves(panels, width, height, out)?),
            PaperFigure::BestDesigns {
                designs,
                config,
                seed,
                trials,
                width,
                height,
            } => {
                let f = best_designs_figure(designs, config, seed, trials, PathColoring::Time)?;
                self.save(&f, width, height, out)
            }
            PaperFigure::TwoWorlds {
                design,
                seed,
                trials,
                width,
            } => {
                let f = two_worlds_figure(&design_view(design, PathColoring::Time), seed, trials)?;
                self.save(&f, width, f.fitted_height_for(width), out)
            }
        }
    }

    fn study(&mut self, results: &StudyResults, out: &Path) -> Result<StudyFigures> {
        Ok(draw_study(results, out)?)
    }

    fn search_study(
        &mut self,
        results: &SearchResults,
        out: &Path,
    ) -> Result<Vec<(String, String)>> {
        Ok(draw_search_study(results, out)?)
    }
}

/// A paper design as the figures draw it (no caption).
fn design_view(d: &PaperDesign, coloring: PathColoring) -> DesignView<'_> {
    DesignView {
        config: &d.config,
        env: &d.env,
        chromosome: d.chromosome,
        caption: String::new(),
        coloring,
    }
}

/// Fig. 6: each design in its environment with `trials` fresh trials from `seed` in `cfg`'s
/// training profile, in a grid.
pub fn best_designs_figure(
    designs: &[PaperDesign],
    cfg: &ExperimentConfig,
    seed: u64,
    trials: u32,
    coloring: PathColoring,
) -> Result<Figure> {
    let mut panels = Vec::new();
    for d in designs {
        let v = design_view(d, coloring);
        let t = record_trials(&v, cfg.noise_profile(&cfg.profile)?, seed, trials, true);
        panels.push(design_panel(&v, &t, None));
    }
    Ok(figure6(panels, coloring))
}

/// Fig. 7: the design `v` in its configuration's training profile beside its transfer
/// profile, `trials` fresh trials from `seed` each, outlines every 10 steps.
pub fn two_worlds_figure(v: &DesignView<'_>, seed: u64, trials: u32) -> Result<Figure> {
    let train = record_trials(
        v,
        v.config.noise_profile(&v.config.profile)?,
        seed,
        trials,
        true,
    );
    let gap = record_trials(
        v,
        v.config
            .noise_profile(&v.config.paper_experiment.transfer_profile)?,
        seed,
        trials,
        true,
    );
    Ok(figure7(v, &train, &gap, 10))
}
