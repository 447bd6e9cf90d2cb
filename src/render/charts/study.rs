//! The replication study's charts: claim
//! probabilities of several worlds, the sensitivity of one claim to each choice, and
//! specialisation heatmaps. Each takes plain numbers; `hexevo study` gathers them.

use std::path::Path;

use plotters::prelude::*;

use super::curves::{plot_curves_with_bands, CurveBand, CurvePanel};
use super::{draw_legend, draw_png, rgb};
use crate::experiment::claims::CLAIMS;
use crate::experiment::study::{StudyFigures, StudyResults, WorldResult};
use crate::render::theme;
use crate::render::RenderError;

/// Colours of the worlds in the claim chart, in order (the theme's colour-blind-safe set).
fn world_colours() -> [RGBColor; 4] {
    theme::STUDY_WORLDS_RGB.map(rgb)
}

/// The label of the row whose centre is at `y` (rows of height 1 from the top, so
/// `names[0]` is at `y = n - 0.5`); empty between centres.
fn row_label(names: &[String], y: f64) -> String {
    let n = names.len();
    let i = (y - 0.5).round();
    if (y - 0.5 - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < n {
        names[n - 1 - i as usize].clone()
    } else {
        String::new()
    }
}

/// Grouped bars: for each claim (rows, labelled by `claims`), one bar per world with its
/// probability (absent: not judgeable, no bar), and the 50% line at which a claim
/// reproduces.
pub fn claims_chart(
    claims: &[&str],
    worlds: &[(String, Vec<Option<f64>>)],
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    claims_chart_with_intervals(claims, worlds, &[], width, height, path)
}

/// [`claims_chart`] with each bar's 95% interval as a whisker: `intervals[w][c]` for world
/// `w` and claim `c` (worlds past the end of `intervals`, or `None`: no whisker).
pub fn claims_chart_with_intervals(
    claims: &[&str],
    worlds: &[(String, Vec<Option<f64>>)],
    intervals: &[Vec<Option<(f64, f64)>>],
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    draw_png(width, height, path, |root, fs| {
        let e = |x: DrawingAreaErrorKind<_>| x.to_string();
        let n = claims.len().max(1);
        let k = worlds.len().max(1);
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Probability of each claim (fraction of bootstrap experiments)",
                ("sans-serif", fs * 1.1),
            )
            .margin(fs)
            .x_label_area_size(fs * 2.6)
            .y_label_area_size(fs * 2.5)
            .build_cartesian_2d(0.0f64..1.0, 0.0f64..n as f64)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc("probability")
            .x_labels(11)
            .x_label_formatter(&|v| format!("{:.0}%", 100.0 * v))
            .y_labels(0)
            .label_style(("sans-serif", fs * 0.8))
            .axis_desc_style(("sans-serif", fs * 0.9))
            .light_line_style(WHITE)
            .draw()
            .map_err(e)?;
        let band = 0.8 / k as f64;
        for (w, (name, ps)) in worlds.iter().enumerate() {
            let colour = world_colours()[w % world_colours().len()];
            let bars = ps.iter().enumerate().filter_map(|(c, p)| {
                p.map(|p| {
                    // Claim 1 at the top.
                    let y0 = (n - 1 - c) as f64 + 0.1 + band * (k - 1 - w) as f64;
                    Rectangle::new(
                        [(0.0, y0), (p.max(0.004), y0 + band * 0.9)],
                        colour.filled(),
                    )
                })
            });
            let values = ps.iter().enumerate().filter_map(|(c, p)| {
                p.map(|p| {
                    let y0 = (n - 1 - c) as f64 + 0.1 + band * (k - 1 - w) as f64;
                    Text::new(
                        format!("{:.0}%", 100.0 * p),
                        (p.max(0.004) + 0.006, y0 + band * 0.8),
                        ("sans-serif", fs * 0.62).into_font().color(&BLACK.mix(0.7)),
                    )
                })
            });
            let whiskers = intervals
                .get(w)
                .into_iter()
                .flatten()
                .enumerate()
                .filter_map(|(c, iv)| {
                    iv.map(|(lo, hi)| {
                        let y0 = (n - 1 - c) as f64 + 0.1 + band * (k - 1 - w) as f64;
                        let (y, cap) = (y0 + band * 0.45, band * 0.25);
                        // A line from end to end with a cap at each, over the bar.
                        PathElement::new(
                            vec![
                                (lo, y - cap),
                                (lo, y + cap),
                                (lo, y),
                                (hi, y),
                                (hi, y + cap),
                                (hi, y - cap),
                            ],
                            BLACK.mix(0.75).stroke_width(2),
                        )
                    })
                });
            chart
                .draw_series(bars)
                .map_err(e)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 14, y + 5)], colour.filled())
                });
            chart.draw_series(whiskers).map_err(e)?;
            chart.draw_series(values).map_err(e)?;
        }
        for (c, label) in claims.iter().enumerate() {
            let y = (n - 1 - c) as f64 + 0.95;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{}. {label}", c + 1),
                    (0.01, y),
                    ("sans-serif", fs * 0.75).into_font().color(&BLACK.mix(0.8)),
                )))
                .map_err(e)?;
        }
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.5, 0.0), (0.5, n as f64)],
                BLACK.mix(0.6).stroke_width(2),
            )))
            .map_err(e)?;
        draw_legend(&mut chart, fs, 0.9)?;
        Ok(())
    })
}

/// One row of a sensitivity chart: a choice, its tag, and its screened values with the
/// claim's probability at each.
pub type SensitivityRow = (String, Vec<(String, f64)>);

/// The sensitivity of one claim: one row per choice (in the order given: the caller ranks
/// them), a dot per screened value labelled with the value, a line from the defaults'
/// probability to it, and the defaults' probability as a vertical line.
pub fn sensitivity_chart(
    title: &str,
    rows: &[SensitivityRow],
    default: f64,
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    draw_png(width, height, path, |root, fs| {
        let e = |x: DrawingAreaErrorKind<_>| x.to_string();
        let n = rows.len().max(1);
        let names: Vec<String> = rows.iter().map(|r| r.0.clone()).collect();
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", fs * 1.0))
            .margin(fs)
            .x_label_area_size(fs * 2.6)
            .y_label_area_size(fs * 17.0)
            .build_cartesian_2d(-0.02f64..1.02, 0.0f64..n as f64)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc("probability of the claim")
            .x_labels(11)
            .x_label_formatter(&|v| format!("{:.0}%", 100.0 * v))
            .y_labels(n * 2 + 1)
            .y_label_formatter(&move |y| row_label(&names, *y))
            .label_style(("sans-serif", fs * 0.8))
            .axis_desc_style(("sans-serif", fs * 0.9))
            .light_line_style(WHITE)
            .draw()
            .map_err(e)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(default, 0.0), (default, n as f64)],
                rgb(theme::STUDY_WORLDS_RGB[0]).stroke_width(2),
            )))
            .map_err(e)?
            .label(format!("defaults: {:.0}%", 100.0 * default))
            .legend(|(x, y)| {
                PathElement::new(
                    vec![(x, y), (x + 16, y)],
                    rgb(theme::STUDY_WORLDS_RGB[0]).stroke_width(2),
                )
            });
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(0.5, 0.0), (0.5, n as f64)],
                BLACK.mix(0.35).stroke_width(1),
            )))
            .map_err(e)?;
        let dot = rgb(theme::STUDY_WORLDS_RGB[2]);
        // Chart units per pixel across, to place each value's label by its measured width.
        let unit_per_px = 1.04 / f64::from(chart.plotting_area().dim_in_pixel().0.max(1));
        let font = ("sans-serif", fs * 0.7).into_font();
        let measure: TextStyle = font.clone().into();
        for (i, (label, values)) in rows.iter().enumerate() {
            let _ = label;
            let y = (n - 1 - i) as f64 + 0.5;
            for (j, (value, p)) in values.iter().enumerate() {
                let yy = y + 0.15 * (values.len() as f64 - 1.0) / 2.0 - 0.15 * j as f64;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(default, yy), (*p, yy)],
                        dot.mix(0.5).stroke_width(2),
                    )))
                    .map_err(e)?;
                chart
                    .draw_series(std::iter::once(Circle::new(
                        (*p, yy),
                        fs * 0.35,
                        dot.filled(),
                    )))
                    .map_err(e)?;
                let w = root
                    .estimate_text_size(value, &measure)
                    .map_or(0.08, |(w, _)| f64::from(w) * unit_per_px);
                chart
                    .draw_series(std::iter::once(Text::new(
                        value.clone(),
                        (label_x(*p, default, w), yy + 0.1),
                        font.clone().color(&dot),
                    )))
                    .map_err(e)?;
            }
        }
        draw_legend(&mut chart, fs, 0.9)?;
        Ok(())
    })
}

/// Where a sensitivity chart's value label of width `w` (chart units) starts, for a dot at
/// `p` with the defaults at `default`, on the chart's x range -0.02..1.02: beside the dot
/// on the side away from the defaults' line, so it stays readable, unless that side has
/// no room for it (a dot at 0% or 100%: the label went under the dot or off the chart);
/// then on the other side.
fn label_x(p: f64, default: f64, w: f64) -> f64 {
    let gap = 0.016;
    let left = p - gap - w;
    let right = p + gap;
    let left_fits = left >= -0.02;
    let right_fits = right + w <= 1.02;
    if (p < default && left_fits) || !right_fits {
        left.max(-0.02)
    } else {
        right
    }
}

/// A heatmap panel: its title, the row and column names and the values in 0..1 (NaN:
/// not measured).
pub type Heatmap = (String, Vec<String>, Vec<String>, Vec<Vec<f64>>);

/// Heatmaps side by side, each cell a success rate (white 0% to dark blue 100%) with its
/// value written in it.
pub fn heatmaps(
    panels: &[Heatmap],
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    draw_png(width, height, path, |root, fs| {
        let e = |x: DrawingAreaErrorKind<_>| x.to_string();
        let areas = root.split_evenly((1, panels.len().max(1)));
        for ((title, rows, cols, v), area) in panels.iter().zip(areas) {
            let (nr, nc) = (rows.len().max(1), cols.len().max(1));
            let mut chart = ChartBuilder::on(&area)
                .caption(title, ("sans-serif", fs * 1.0))
                .margin(fs * 0.8)
                .x_label_area_size(fs * 3.2)
                .y_label_area_size(fs * 8.5)
                .build_cartesian_2d(0.0f64..nc as f64, 0.0f64..nr as f64)
                .map_err(e)?;

            // Columns run left to right: the row rule with the order reversed.
            let cols_reversed: Vec<String> = cols.iter().rev().cloned().collect();
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(nc * 2 + 1)
                .y_labels(nr * 2 + 1)
                .x_label_formatter(&|x| row_label(&cols_reversed, *x))
                .y_label_formatter(&|y| row_label(rows, *y))
                .x_desc("tested in")
                .y_desc("evolved in")
                .label_style(("sans-serif", fs * 0.72))
                .axis_desc_style(("sans-serif", fs * 0.8))
                .draw()
                .map_err(e)?;
            for (r, row) in v.iter().enumerate() {
                for (c, &x) in row.iter().enumerate() {
                    let y0 = (nr - 1 - r) as f64;
                    let t = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
                    let colour = rgb(theme::study_heat_rgb(t));
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(c as f64, y0), (c as f64 + 1.0, y0 + 1.0)],
                            colour.filled(),
                        )))
                        .map_err(e)?;
                    let label = if x.is_nan() {
                        "-".to_string()
                    } else {
                        format!("{:.0}%", 100.0 * x)
                    };
                    let ink = if t > 0.55 { WHITE } else { BLACK };
                    chart
                        .draw_series(std::iter::once(Text::new(
                            label,
                            (c as f64 + 0.3, y0 + 0.62),
                            ("sans-serif", fs * 0.75).into_font().color(&ink),
                        )))
                        .map_err(e)?;
                }
            }
        }
        Ok(())
    })
}

/// Draws every figure of a study's report into `out/figures/` and says what it drew
/// (paths relative to `out`).
pub fn draw_study(r: &StudyResults, out: &Path) -> Result<StudyFigures, RenderError> {
    let dir = out.join("figures");
    std::fs::create_dir_all(&dir).map_err(|e| RenderError::Png {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    let mut f = StudyFigures::default();
    let worlds: Vec<(String, Vec<Option<f64>>)> = [
        (&r.default, "defaults"),
        (&r.default_fresh, "defaults"),
        (&r.calibrated, "calibrated"),
        (&r.calibrated_fresh, "calibrated"),
    ]
    .iter()
    .map(|(w, name)| {
        (
            format!("{name}, seeds {}", w.seeds),
            w.probs.probability.to_vec(),
        )
    })
    .collect();
    claims_chart(&CLAIMS, &worlds, 1100, 720, &dir.join("claims.png"))?;
    f.claims = Some("figures/claims.png".into());
    for (k, claim) in CLAIMS.iter().enumerate() {
        let at = |w: &WorldResult| w.probs.probability[k].unwrap_or(0.0);
        let d = at(&r.default_screen);
        let mut rows: Vec<(f64, SensitivityRow)> = r
            .plan
            .choices
            .iter()
            .map(|c| {
                let values: Vec<(String, f64)> = r
                    .screen
                    .iter()
                    .filter(|w| w.setting.values[0].0 == c.key)
                    .map(|w| (w.setting.values[0].1.to_string(), at(w)))
                    .collect();
                let moved = values.iter().map(|v| (v.1 - d).abs()).fold(0.0, f64::max);
                (
                    moved,
                    (
                        format!("{} {} (default {})", c.key, c.tag, c.default),
                        values,
                    ),
                )
            })
            .collect();
        rows.sort_by(|a, b| b.0.total_cmp(&a.0));
        let rows: Vec<SensitivityRow> = rows.into_iter().map(|r| r.1).collect();
        let name = format!("sensitivity-claim-{}.png", k + 1);
        sensitivity_chart(
            &format!(
                "Claim {}: {claim} (seeds {})",
                k + 1,
                r.default_screen.seeds
            ),
            &rows,
            d,
            1000,
            90 + 46 * rows.len() as u32,
            &dir.join(&name),
        )?;
        f.sensitivity.push(format!("figures/{name}"));
    }
    draw_world_curves(r, &dir, &mut f)?;
    draw_specialisation(r, &dir)?;
    f.specialisation = Some("figures/specialisation.png".into());
    Ok(f)
}

/// The default world's (and the calibrated one's, if any) learning curves with their bands,
/// noted in `f`.
fn draw_world_curves(
    r: &StudyResults,
    dir: &Path,
    f: &mut StudyFigures,
) -> Result<(), RenderError> {
    for (w, name) in [
        (&r.default, "curves-default.png"),
        (&r.calibrated, "curves-calibrated.png"),
    ] {
        if name == "curves-calibrated.png" && w.setting.values.is_empty() {
            continue;
        }
        let panels: Vec<CurvePanel> = w
            .curves
            .iter()
            .map(|(e, rows)| {
                (
                    format!("{e} ({}, seeds {})", w.setting.id(), w.seeds),
                    rows.iter().map(|(g, m, b)| (*g, m[0], b[0])).collect(),
                )
            })
            .collect();
        let bands: Vec<CurveBand> = w
            .curves
            .iter()
            .map(|(_, rows)| {
                rows.iter()
                    .map(|(g, m, b)| (*g, [m[1], m[2]], [b[1], b[2]]))
                    .collect()
            })
            .collect();
        plot_curves_with_bands(&panels, &bands, 1500, 1100, &dir.join(name))?;
        let slot = if name == "curves-default.png" {
            &mut f.curves_default
        } else {
            &mut f.curves_calibrated
        };
        *slot = Some(format!("figures/{name}"));
    }
    Ok(())
}

/// The specialisation heatmaps of the default world (and the calibrated one, if any).
fn draw_specialisation(r: &StudyResults, dir: &Path) -> Result<(), RenderError> {
    let heat = |w: &WorldResult, title: String| -> Heatmap {
        let names: Vec<String> = w.specialisation.iter().map(|s| s.0.clone()).collect();
        (
            title,
            names.clone(),
            names,
            w.specialisation.iter().map(|s| s.1.clone()).collect(),
        )
    };
    let mut panels = vec![heat(
        &r.default,
        format!("defaults, seeds {}", r.default.seeds),
    )];
    if !r.calibrated.setting.values.is_empty() {
        panels.push(heat(
            &r.calibrated,
            format!("calibrated, seeds {}", r.calibrated.seeds),
        ));
    }
    heatmaps(
        &panels,
        700 * panels.len() as u32,
        620,
        &dir.join("specialisation.png"),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests;

/// The search study's figures, in `out/figures/`: the confirmation's claim probabilities
/// with their intervals, and per confirmation world the true learning curve (re-scored on
/// fresh trials) beside `B` (the best of each generation on its training trials), both
/// averaged over the seeds with 95% bands. Returns `(caption, path)` pairs for the report.
pub fn draw_search_study(
    r: &crate::experiment::study::search::SearchResults,
    out: &Path,
) -> Result<Vec<(String, String)>, RenderError> {
    use crate::experiment::study::search_report::world_name;
    let dir = out.join("figures");
    std::fs::create_dir_all(&dir).map_err(|e| RenderError::Png {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    let conf: Vec<&WorldResult> = r.confirmation.iter().map(|j| &j.world).collect();
    let worlds: Vec<(String, Vec<Option<f64>>)> = conf
        .iter()
        .map(|w| {
            (
                format!(
                    "{} ({}), seeds {}",
                    world_name(r, &w.setting),
                    w.setting.id(),
                    w.seeds
                ),
                w.probs.probability.to_vec(),
            )
        })
        .collect();
    let intervals: Vec<Vec<Option<(f64, f64)>>> = conf
        .iter()
        .map(|w| w.intervals.map_or(vec![None; 6], |i| i.to_vec()))
        .collect();
    claims_chart_with_intervals(
        &CLAIMS,
        &worlds,
        &intervals,
        1100,
        720,
        &dir.join("claims.png"),
    )?;
    let mut figs = vec![(
        "Claim probabilities on the confirmation seeds, with 95% intervals".to_string(),
        "figures/claims.png".to_string(),
    )];
    for w in &conf {
        let name = format!("true-curves-{}.png", world_name(r, &w.setting));
        let mut panels: Vec<CurvePanel> = Vec::new();
        let mut bands: Vec<CurveBand> = Vec::new();
        for t in &w.true_curves {
            let b = w
                .curves
                .iter()
                .find(|(e, _)| *e == t.env)
                .map(|(_, rows)| rows);
            let at = |g: u32| {
                b.and_then(|rows| rows.iter().find(|r| r.0 == g))
                    .map(|r| r.2)
            };
            let rows: Vec<(u32, [f64; 3], [f64; 3])> = t
                .points
                .iter()
                .filter_map(|(g, v)| at(*g).map(|bv| (*g, *v, bv)))
                .collect();
            panels.push((
                format!(
                    "{}: true slope {:.1} [{:.1}, {:.1}]",
                    t.env, t.slope[0], t.slope[1], t.slope[2]
                ),
                rows.iter().map(|(g, v, bv)| (*g, v[0], bv[0])).collect(),
            ));
            bands.push(
                rows.iter()
                    .map(|(g, v, bv)| (*g, [v[1], v[2]], [bv[1], bv[2]]))
                    .collect(),
            );
        }
        super::curves::plot_two_curves(
            &panels,
            &bands,
            [
                "true: the best re-scored on fresh trials",
                "B: the best on its training trials",
            ],
            1500,
            1100,
            &dir.join(&name),
        )?;
        figs.push((
            format!(
                "The true learning curve against B, {} world ({}), seeds {}",
                world_name(r, &w.setting),
                w.setting.id(),
                w.seeds
            ),
            format!("figures/{name}"),
        ));
    }
    Ok(figs)
}
