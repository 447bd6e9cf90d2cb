//! Comparison figures (issue 10, "Compare"): one design in every environment as small
//! multiples, each panel titled with its success rate; two designs side by side in one
//! environment on the same trials. Panels are [`design_panel`]s in the Fig. 6 grid, the
//! layout every multi-panel figure shares.

use super::build::PathColoring;
use super::figure::{Figure, Panel};
use super::figures::{design_panel, figure6, sensors_text, DesignView};
use crate::experiment::compare::Outcome;
use crate::experiment::ExperimentConfig;

/// `12/30 reached (40%)`.
pub fn success_text(o: &Outcome) -> String {
    format!(
        "{}/{} reached ({:.0}%)",
        o.fresh.successes,
        o.fresh.trials,
        o.fresh.success_rate * 100.0
    )
}

fn panel(cfg: &ExperimentConfig, o: &Outcome, coloring: PathColoring, title: String) -> Panel {
    let v = DesignView {
        config: cfg,
        env: &o.env,
        chromosome: o.chromosome,
        caption: String::new(),
        coloring,
    };
    let mut p = design_panel(&v, &o.shown, None);
    p.title = title;
    p
}

/// One design in every environment of `outcomes`: a panel each, titled with the
/// environment and the design's fresh success rate there.
pub fn everywhere_figure(
    cfg: &ExperimentConfig,
    outcomes: &[Outcome],
    coloring: PathColoring,
) -> Figure {
    let panels = outcomes
        .iter()
        .map(|o| {
            panel(
                cfg,
                o,
                coloring,
                format!("{}: {}", o.env.name, success_text(o)),
            )
        })
        .collect();
    let mut f = figure6(panels, coloring);
    let sensors = outcomes
        .first()
        .map_or_else(String::new, |o| sensors_text(&o.chromosome));
    f.title = Some(format!(
        "One design in every environment (sensors on: {sensors}); paths of the first fresh trials"
    ));
    f
}

/// Two designs in one environment on the same fresh trials, side by side; `names` say
/// which is which (a run folder, "chromosome").
pub fn side_by_side_figure(
    cfg: &ExperimentConfig,
    pair: &[Outcome; 2],
    names: [&str; 2],
    coloring: PathColoring,
) -> Figure {
    let panels = pair
        .iter()
        .zip(names)
        .map(|(o, name)| {
            let on = o.chromosome.decode().sensors_on();
            let title = format!(
                "{name}: {on} sensor{}, {}",
                if on == 1 { "" } else { "s" },
                success_text(o)
            );
            panel(cfg, o, coloring, title)
        })
        .collect();
    let mut f = figure6(panels, coloring);
    f.title = Some(format!(
        "Two designs in {} on the same trials (same blocks, starts and noise)",
        pair[0].env.name
    ));
    f
}
