//! `hexevo sweep collect`'s figures: each cell's learning curves, every cell's best curve
//! together, and each cell's morphology pooled over its seeds.

use std::path::Path;

use crate::error::{Error, Result};
use crate::experiment::sweep::{figure_name, SweepDir};
use crate::render::charts::curves::{
    plot_curves_figure, plot_named_curves, CurveBand, CurvePanel, CurvesOptions, NamedCurve,
};

/// Draws one learning-curve figure per cell (a panel per environment: best and mean
/// averaged over the seeds, each with its 95% bootstrap band, every panel on the same y
/// range, the cell named in the title) under `DIR/figures/<cell>.png`, and, with two cells
/// or more, `figures/cells.png`: every cell's best curve and band in one panel per
/// environment. Returns how many figures it drew.
pub(super) fn cell_figures(dir: &Path, c: &crate::experiment::sweep::Collected) -> Result<usize> {
    let figs = dir.join("figures");
    let mut cells: Vec<&str> = Vec::new();
    for g in &c.curves {
        if !cells.contains(&g.cell.as_str()) {
            cells.push(&g.cell);
        }
    }
    if !cells.is_empty() {
        std::fs::create_dir_all(&figs).map_err(|e| Error::io(&figs, e))?;
    }
    for cell in &cells {
        let groups: Vec<_> = c.curves.iter().filter(|g| g.cell == *cell).collect();
        let panels: Vec<CurvePanel> = groups
            .iter()
            .map(|g| {
                (
                    format!("{} ({} runs, 95% bands)", g.env, g.runs),
                    g.rows.iter().map(|(gen, v)| (*gen, v[3], v[0])).collect(),
                )
            })
            .collect();
        let bands: Vec<CurveBand> = groups
            .iter()
            .map(|g| {
                g.rows
                    .iter()
                    .map(|(gen, v)| (*gen, [v[4], v[5]], [v[1], v[2]]))
                    .collect()
            })
            .collect();
        let (w, h) = if panels.len() > 1 {
            (1500, 1000)
        } else {
            (1000, 700)
        };
        let path = figs.join(format!("{}.png", figure_name(cell)));
        let seeds = groups.iter().map(|g| g.runs).max().unwrap_or(0);
        let title = format!("cell {cell}: fitness per generation over {seeds} seeds");
        let options = CurvesOptions {
            title: Some(&title),
            shared_y: true,
            ..CurvesOptions::default()
        };
        plot_curves_figure(&panels, &bands, &options, w, h, &path)?;
    }
    if cells.len() < 2 {
        return Ok(cells.len());
    }
    // Every cell in one figure, a panel per environment (in the order they first appear).
    let mut envs: Vec<&str> = Vec::new();
    for g in &c.curves {
        if !envs.contains(&g.env.as_str()) {
            envs.push(&g.env);
        }
    }
    let panels: Vec<(String, Vec<NamedCurve>)> = envs
        .iter()
        .map(|env| {
            let curves = c
                .curves
                .iter()
                .filter(|g| g.env == *env)
                .map(|g| {
                    let rows = g.rows.iter().map(|(gen, v)| (*gen, v[0], [v[1], v[2]]));
                    (g.cell.clone(), rows.collect())
                })
                .collect();
            (env.to_string(), curves)
        })
        .collect();
    let (w, h) = if panels.len() > 1 {
        (1500, 1000)
    } else {
        (1000, 700)
    };
    plot_named_curves(
        "every cell: best fitness per generation, mean over seeds with 95% bands",
        "best fitness",
        &panels,
        w,
        h,
        &figs.join("cells.png"),
    )?;
    Ok(cells.len() + 1)
}

/// Draws, per cell and environment, the morphology of its runs pooled over the seeds
/// (`history::pooled`: each sensor's mean share, the carriers' angles, the mean diversity)
/// under `DIR/figures/<cell>-morphology-<env>.png`, as `hexevo plot --morphology` draws one
/// run's. Runs without `morphology.csv` (made before it existed) are left out, said on
/// stderr. Returns how many figures it drew.
pub(super) fn cell_morphology_figures(
    dir: &Path,
    sweep: &SweepDir,
    c: &crate::experiment::sweep::Collected,
) -> Result<usize> {
    use crate::experiment::history::{parse_morphology, pooled, MORPHOLOGY_FILE};
    let mut groups: Vec<(&str, &str)> = Vec::new();
    for r in &c.runs {
        let key = (r.task.cell.as_str(), r.task.env.as_str());
        if !groups.contains(&key) {
            groups.push(key);
        }
    }
    let mut drawn = 0;
    for (cell, env) in groups {
        let mut runs = Vec::new();
        let mut population = 0;
        for r in c
            .runs
            .iter()
            .filter(|r| r.task.cell == cell && r.task.env == env)
        {
            let run = sweep.run_path(&r.task);
            let path = run.join(MORPHOLOGY_FILE);
            let text = match std::fs::read_to_string(&path) {
                Ok(t) => t,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    errln!(
                        "no morphology drawn for {}: no {MORPHOLOGY_FILE}",
                        run.display()
                    );
                    continue;
                }
                Err(e) => return Err(Error::io(&path, e)),
            };
            population = crate::experiment::RunDir::open(&run)?
                .inputs()?
                .config
                .ga
                .population;
            runs.push(parse_morphology(
                &text,
                &path.display().to_string(),
                population,
            )?);
        }
        if runs.is_empty() {
            continue;
        }
        let rows = pooled(&runs);
        let title = format!(
            "cell {cell}, {env}: morphology over {} generations, {} seeds of {population} individuals pooled",
            rows.len(),
            runs.len()
        );
        let figs = dir.join("figures");
        std::fs::create_dir_all(&figs).map_err(|e| Error::io(&figs, e))?;
        let path = figs.join(format!("{}-morphology-{env}.png", figure_name(cell)));
        crate::render::charts::morphology::plot_morphology(&title, &rows, false, 1200, 800, &path)?;
        drawn += 1;
    }
    Ok(drawn)
}
