//! `hexevo render` and `hexevo plot`: figures as PNG, headless.

use std::path::{Path, PathBuf};

use clap::Args;

use super::args::*;
use super::figures::{best_designs_figure, two_worlds_figure};
use super::render_args::RenderArgs;
use crate::error::{Error, Result};
use crate::experiment::config::load_environment;
use crate::experiment::pipeline::{paper_curves, paper_designs};
use crate::experiment::RunDir;
use crate::render::build::PathColoring;
use crate::render::charts::curves::{curve_points, plot_curves};
use crate::render::figures::{arena_figure, design_figure, record_trials, DesignView};
use crate::render::{save_png_atomic, GpuContext, Offscreen};

/// What `render --figure 6` needs, when it is missing.
pub const FIGURE6_NEEDS: &str = "--figure 6 draws the best design of every environment from a `hexevo paper` output folder: give --paper DIR (make one with `hexevo paper --quick --out DIR`, under a minute); for one design in the same style, leave out --figure and give --run DIR or --chromosome BITS --env NAME";
/// What `render --figure 7` needs, when it is missing.
pub const FIGURE7_NEEDS: &str = "--figure 7 draws one design in the training world and in the `reality-gap` world: give --run DIR (a run folder of `hexevo evolve`) or --chromosome BITS --env NAME";
/// What a plain `render` needs, when nothing is given.
pub const DESIGN_NEEDS: &str = "give --run DIR or --chromosome BITS --env NAME to draw a design, --env NAME alone to draw the empty arena, or --figure 6 --paper DIR";

/// `hexevo plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A run folder: its generations.csv.
    #[arg(
        long,
        value_name = "DIR",
        required_unless_present = "paper",
        conflicts_with = "paper"
    )]
    pub run: Option<PathBuf>,
    /// A `hexevo paper` folder: curves averaged over its runs, one panel per environment.
    #[arg(long, value_name = "DIR")]
    pub paper: Option<PathBuf>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1200)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 800)]
    pub height: u32,
    /// The PNG to write (atomically).
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// With --run: the population's morphology over generations instead of the curves
    /// (each sensor's share, the carried sensors' angles, the diversity; from the run's
    /// morphology.csv, or evolved again for a run older than it).
    #[arg(long, requires = "run")]
    pub morphology: bool,
    /// With --morphology: the dark theme.
    #[arg(long, requires = "morphology")]
    pub dark: bool,
}

/// Checks a PNG `--out` name and its size before anything is drawn.
pub(super) fn check_png(out: &Path, width: u32, height: u32) -> Result<()> {
    let ok = out
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !ok {
        return Err(Error::input(format!(
            "--out {}: expected a .png file name",
            out.display()
        )));
    }
    for (flag, v) in [("--width", width), ("--height", height)] {
        if !(16..=8192).contains(&v) {
            return Err(Error::input(format!(
                "{flag} {v}: expected 16..=8192 pixels"
            )));
        }
    }
    Ok(())
}

/// A headless GPU context, or the one-line error that says what to install.
fn gpu() -> Result<GpuContext> {
    Ok(GpuContext::headless()?)
}

fn resolve(a: &RenderArgs) -> Result<ResolvedDesign> {
    resolve_design(
        a.chromosome.as_deref(),
        a.run.as_deref(),
        a.generation,
        a.env.as_deref(),
        a.config.as_deref(),
    )
}

pub fn render(a: RenderArgs) -> Result<()> {
    if let Some(kind) = a.anim.kind() {
        return super::animate::run(&a, kind);
    }
    check_png(&a.out, a.width, a.height.unwrap_or(DEFAULT_HEIGHT))?;
    if let Some(k) = a.trials {
        if k == 0 || k > 1000 {
            return Err(Error::input(format!("--trials {k}: expected 1..=1000")));
        }
    }
    let coloring = match a.color_by.as_str() {
        "gait" => PathColoring::Gait,
        _ => PathColoring::Time,
    };
    let no_design = a.chromosome.is_none() && a.run.is_none();
    let figure = match (a.figure.as_deref(), &a.paper) {
        (Some("6"), Some(dir)) => {
            let cfg = load_config(a.config.as_deref())?;
            best_designs_figure(
                &paper_designs(dir)?,
                &cfg,
                a.seed.unwrap_or(cfg.evaluation.seed),
                a.trials.unwrap_or(3),
                coloring,
            )?
        }
        (Some("6"), None) => return Err(Error::input(FIGURE6_NEEDS)),
        (Some("7"), None) if no_design => return Err(Error::input(FIGURE7_NEEDS)),
        (None, None) if no_design => match &a.env {
            Some(env) => {
                let cfg = load_config(a.config.as_deref())?;
                let env = load_environment(env, &cfg)?;
                arena_figure(&cfg.in_environment(&env), &env)
            }
            None => return Err(Error::input(DESIGN_NEEDS)),
        },
        (f @ (Some("7") | None), None) => {
            let d = resolve(&a)?;
            let v = DesignView {
                config: &d.config,
                env: &d.env,
                chromosome: d.chromosome,
                caption: d.caption.clone(),
                coloring,
            };
            let seed = a.seed.unwrap_or(d.config.evaluation.seed);
            if f == Some("7") {
                two_worlds_figure(&v, seed, a.trials.unwrap_or(1))?
            } else {
                let profile = d.config.noise_profile(&d.config.profile)?;
                design_figure(
                    &v,
                    &record_trials(&v, profile, seed, a.trials.unwrap_or(3), true),
                )
            }
        }
        (_, Some(_)) => return Err(Error::input("--paper DIR goes with --figure 6")),
        (Some(f), None) => return Err(Error::input(format!("--figure {f}: expected 6 or 7"))),
    };
    let height = match (a.height, a.figure.as_deref()) {
        (Some(h), _) => h,
        (None, Some("7")) => figure.fitted_height_for(a.width),
        (None, _) => DEFAULT_HEIGHT,
    };
    check_png(&a.out, a.width, height)?;
    let ctx = gpu()?;
    let img = Offscreen::new(&ctx).render_figure(&figure, a.width, height)?;
    save_png_atomic(&img, &a.out)?;
    errln!(
        "wrote {} ({}x{}, {})",
        a.out.display(),
        a.width,
        height,
        ctx.info
    );
    Ok(())
}

/// `render`'s default image height.
pub const DEFAULT_HEIGHT: u32 = 1024;

pub fn plot(a: PlotArgs) -> Result<()> {
    check_png(&a.out, a.width, a.height)?;
    if a.morphology {
        let dir = a.run.as_ref().expect("clap: --morphology requires --run");
        let rd = RunDir::open(dir)?;
        let h = crate::experiment::history::read_dir(&rd, &mut recompute_progress(dir))?;
        let title =
            crate::render::history::morphology_title(h.pedigree.problem(), h.morphology.len());
        crate::render::charts::morphology::plot_morphology(
            &title,
            &h.morphology,
            a.dark,
            a.width,
            a.height,
            &a.out,
        )?;
        errln!("wrote {}", a.out.display());
        return Ok(());
    }
    let panels = match (&a.run, &a.paper) {
        (Some(dir), _) => {
            let rd = RunDir::open(dir)?;
            let env = rd.inputs()?.env.name;
            vec![(
                format!("{env}: mean and best fitness"),
                curve_points(&rd.curves()?),
            )]
        }
        (None, Some(dir)) => paper_curves(dir)?,
        (None, None) => return Err(Error::input("give --run DIR or --paper DIR")),
    };
    plot_curves(&panels, a.width, a.height, &a.out)?;
    errln!("wrote {}", a.out.display());
    Ok(())
}

/// What a command that reads a run's history says while it evolves a run older than its
/// history files again: one line, then a count every 64 generations.
pub fn recompute_progress(dir: &Path) -> impl FnMut(u32, u32) + '_ {
    let mut said = false;
    move |done, of| {
        if !said {
            errln!(
                "{}: no lineage.csv (a run older than its history): evolving it again from generation 0",
                dir.display()
            );
            said = true;
        }
        if done % 64 == 0 || done == of {
            errln!("  {done} of {of} generations");
        }
    }
}

/// Draws the line of descent `l` of a run with `inputs` to the PNG `out` (`width` wide,
/// as tall as its panels need), headless.
pub fn draw_lineage(
    inputs: &crate::experiment::run::RunInputs,
    l: &crate::experiment::lineage::Lineage,
    width: u32,
    dark: bool,
    out: &Path,
) -> Result<()> {
    let world = inputs.config.world();
    let f = crate::render::history::lineage_figure(&world, l, dark);
    let ctx = GpuContext::headless()?;
    let mut off = Offscreen::new(&ctx);
    let img = off.render_figure(&f, width, f.fitted_height_for(width))?;
    save_png_atomic(&img, out)?;
    Ok(())
}
