//! `hexevo compare`: one design in every environment (the specialisation matrix's row, with
//! its paths), or two designs side by side in one environment on the same trials.

use std::path::PathBuf;

use clap::Args;

use super::args::{print_json, resolve_design_or_bits};
use super::render::check_png;
use crate::error::{Error, Result};
use crate::experiment::compare::{
    design_from, design_name, everywhere, matrix_environments, side_by_side, Outcome,
};
use crate::ga::Chromosome;
use crate::render::build::PathColoring;
use crate::render::compare::{everywhere_figure, side_by_side_figure};
use crate::render::{save_png_atomic, GpuContext, Offscreen};

/// `hexevo compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// A run folder: its final best design, config and environment.
    #[arg(
        long,
        value_name = "DIR",
        conflicts_with = "chromosome",
        required_unless_present = "chromosome"
    )]
    pub run: Option<PathBuf>,
    /// The design as 212 characters of 0/1.
    #[arg(long, value_name = "BITS")]
    pub chromosome: Option<String>,
    /// A second design (a run folder's final best, or 212 bits): both are drawn side by side
    /// in one environment on the same trials. Without it, the first design is drawn in
    /// every environment of the paper's specialisation matrix.
    #[arg(long, value_name = "DIR|BITS")]
    pub with: Option<String>,
    /// The environment of a side-by-side comparison (default with --run: the run's).
    #[arg(long, value_name = "NAME|FILE", requires = "with")]
    pub env: Option<String>,
    /// Experiment config file merged over the shipped one (default with --run: the run's).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Fresh trials behind each success rate (default: the config's evaluation.trials).
    #[arg(long, value_name = "N")]
    pub trials: Option<u32>,
    /// Seed of the fresh trials (default: the config's evaluation seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Trials drawn in each panel: the first of the fresh trials.
    #[arg(long, value_name = "K", default_value_t = 3)]
    pub shown: u32,
    /// Colour the paths by time (start blue, end red) or by the gait in use.
    #[arg(long, value_name = "time|gait", default_value = "time", value_parser = ["time", "gait"])]
    pub color_by: String,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1500)]
    pub width: u32,
    /// Image height in pixels (default: 1100 for every environment, 700 side by side).
    #[arg(long)]
    pub height: Option<u32>,
    /// Draw the comparison into this PNG (atomically); the table is printed either way.
    #[arg(long, value_name = "FILE.png")]
    pub out: Option<PathBuf>,
    /// Print the table as JSON lines.
    #[arg(long)]
    pub json: bool,
}

/// The second design and its name in titles.
fn second_design(text: &str) -> Result<(Chromosome, String)> {
    let c = design_from(text).map_err(|e| Error::input(format!("--with {e}")))?;
    Ok((c, design_name(text)))
}

#[derive(serde::Serialize)]
struct Row<'a> {
    design: &'a str,
    env: &'a str,
    trials: u32,
    successes: u32,
    success_rate: f64,
    mean_fitness: f64,
    mean_steps_to_goal: Option<f64>,
}

fn print_rows(rows: &[(&str, &Outcome)], json: bool) {
    if !json {
        outln!("design\tenvironment\tsuccess\tmean fitness");
    }
    for (name, o) in rows {
        let f = &o.fresh;
        if json {
            print_json(&Row {
                design: name,
                env: &o.env.name,
                trials: f.trials,
                successes: f.successes,
                success_rate: f.success_rate,
                mean_fitness: f.mean_fitness,
                mean_steps_to_goal: f.mean_steps_to_goal,
            });
        } else {
            outln!(
                "{name}\t{}\t{}/{} ({:.0}%)\t{:.1}",
                o.env.name,
                f.successes,
                f.trials,
                f.success_rate * 100.0,
                f.mean_fitness
            );
        }
    }
}

/// Runs `hexevo compare`.
pub fn run(a: CompareArgs) -> Result<()> {
    if let Some(out) = &a.out {
        check_png(out, a.width, a.height.unwrap_or(16))?;
    }
    if a.shown > 100 {
        return Err(Error::input(format!(
            "--shown {}: expected 0..=100 trials",
            a.shown
        )));
    }
    // The first design, with the config (and environment) it is compared in.
    let (chromosome, mut cfg, env) = resolve_design_or_bits(
        a.chromosome.as_deref(),
        a.run.as_deref(),
        a.env.as_deref(),
        a.config.as_deref(),
    )?;
    let name = a
        .run
        .as_ref()
        .map_or("chromosome".to_string(), |r| r.display().to_string());
    if let Some(n) = a.trials {
        if n == 0 || n > 100_000 {
            return Err(Error::input(format!("--trials {n}: expected 1..=100000")));
        }
        cfg.evaluation.trials = n;
    }
    if let Some(s) = a.seed {
        cfg.evaluation.seed = s;
    }
    let coloring = match a.color_by.as_str() {
        "gait" => PathColoring::Gait,
        _ => PathColoring::Time,
    };
    let (figure, default_height) = match &a.with {
        None => {
            let outcomes = everywhere(&cfg, &matrix_environments(&cfg)?, &chromosome, a.shown)?;
            let rows: Vec<(&str, &Outcome)> = outcomes.iter().map(|o| (name.as_str(), o)).collect();
            print_rows(&rows, a.json);
            (everywhere_figure(&cfg, &outcomes, coloring), 1100)
        }
        Some(other) => {
            let (second, other_name) = second_design(other)?;
            let env = env.ok_or_else(|| {
                Error::input("--env NAME|FILE is required with --chromosome and --with")
            })?;
            let pair = side_by_side(&cfg, &env, [&chromosome, &second], a.shown)?;
            print_rows(
                &[(name.as_str(), &pair[0]), (other_name.as_str(), &pair[1])],
                a.json,
            );
            let f = side_by_side_figure(&cfg, &pair, [&name, &other_name], coloring);
            (f, 700)
        }
    };
    let Some(out) = &a.out else {
        return Ok(());
    };
    let height = a.height.unwrap_or(default_height);
    check_png(out, a.width, height)?;
    let ctx = GpuContext::headless()?;
    let img = Offscreen::new(&ctx).render_figure(&figure, a.width, height)?;
    save_png_atomic(&img, out)?;
    errln!(
        "wrote {} ({}x{height}, {})",
        out.display(),
        a.width,
        ctx.info
    );
    Ok(())
}
