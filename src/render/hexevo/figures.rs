//! The paper-style figures: Fig. 6 (a design's sensors and paths; one panel per environment
//! from a `hexevo paper` folder), Fig. 7 (training world beside the `reality-gap` world,
//! with time-lapse outlines), drawn by the wgpu renderer. The learning curves are charts
//! ([`crate::render::charts::curves`]).

use crate::experiment::ExperimentConfig;
use crate::ga::Chromosome;
use crate::render::build::{build_scene, gait_legend, PathColoring, SceneInput};
use crate::render::colony::{ColonyScene, Robot};
use crate::render::figure::{Figure, LegendEntry, Panel, Swatch};
use crate::render::theme;
use crate::sim::trial::record_fresh;
use crate::sim::{Environment, NoiseProfile, Trajectory, TrialOptions};

/// A design shown in an environment: what every figure panel is made of.
#[derive(Clone, Debug)]
pub struct DesignView<'a> {
    /// Configuration (world, profiles, gait names).
    pub config: &'a ExperimentConfig,
    /// Environment.
    pub env: &'a Environment,
    /// The design.
    pub chromosome: Chromosome,
    /// A line under the panel title (generation, fitness, ...).
    pub caption: String,
    /// How paths are coloured.
    pub coloring: PathColoring,
}

/// Fresh trials of a design, recorded (keyed like `evaluate`'s, so trial k here is trial k
/// of `hexevo evaluate --seed SEED`).
pub fn record_trials(
    v: &DesignView<'_>,
    profile: &NoiseProfile,
    seed: u64,
    trials: u32,
    jitter: bool,
) -> Vec<Trajectory> {
    let opts = TrialOptions {
        jitter,
        ..TrialOptions::training(profile)
    };
    record_fresh(
        &v.config.world(),
        v.env,
        &v.chromosome.decode(),
        &opts,
        seed,
        trials,
    )
}

/// The sensors a design has on, in words (`tactile#0, uv#8`).
pub fn sensors_text(c: &Chromosome) -> String {
    let on = c.decode().sensors_on_names();
    if on.is_empty() {
        "no sensors".into()
    } else {
        on.join(", ")
    }
}

/// One Fig. 6 panel: the blocks of the first trial, every trial's path, the robot with its
/// sensors at the first trial's start.
pub fn design_panel(
    v: &DesignView<'_>,
    trials: &[Trajectory],
    ghosts_every: Option<usize>,
) -> Panel {
    let world = v.config.world();
    let design = v.chromosome.decode();
    let mut scene = build_scene(
        &SceneInput::new(&world, &v.env.blocks)
            .trials(trials)
            .design(Some(&design))
            .coloring(v.coloring),
    );
    add_axes(&mut scene, world.colony.size as f32);
    if let (Some(every), Some(t)) = (ghosts_every, trials.first()) {
        for f in t.frames.iter().step_by(every.max(1)).skip(1) {
            let r = Robot::ghost(f.pose, world.robot.base_size as f32, 0.45);
            scene.robots.insert(0, r);
        }
    }
    let ok = trials
        .iter()
        .filter(|t| t.outcome.reached_at.is_some())
        .count();
    let on = design.sensors_on();
    let title = format!(
        "{}: {on} sensor{}, {ok}/{} reached",
        v.env.name,
        if on == 1 { "" } else { "s" },
        trials.len()
    );
    let title = if v.caption.is_empty() {
        title
    } else {
        format!("{title} ({})", v.caption)
    };
    let mut panel = Panel::new(title, scene);
    panel.labels_min_px = crate::render::figure::MIN_TICKED_PANEL_PX;
    panel
}

/// Tick labels every 100 units along the top (x) and left (y) edges of the colony, in cm,
/// with room made for them around the colony.
fn add_axes(scene: &mut ColonyScene, size: f32) {
    use crate::render::scene::{Anchor, Camera, Label, Space};
    let margin = size * 0.075;
    scene.camera = Camera::fit(scene.colony.expand(margin));
    let color = crate::render::theme::AXIS;
    let mut v = 0.0;
    while v <= size + 0.5 {
        let text = format!("{v:.0}");
        scene.labels.push(
            Label::new(
                text.clone(),
                glam::Vec2::new(v, -margin * 0.35),
                Space::Units,
                10.0,
                color,
            )
            .anchored(Anchor::BottomCenter),
        );
        scene.labels.push(
            Label::new(
                text,
                glam::Vec2::new(-margin * 0.3, v),
                Space::Units,
                10.0,
                color,
            )
            .anchored(Anchor::CenterRight),
        );
        v += 100.0;
    }
    scene.labels.push(
        Label::new(
            "cm",
            glam::Vec2::new(-margin * 0.3, -margin * 0.35),
            Space::Units,
            10.0,
            color,
        )
        .anchored(Anchor::BottomRight),
    );
    // Cones that reach past the walls are clipped by `build_scene` (`clip_to_walls`), the
    // one clipping path the studio shares.
}

fn legend(style: &theme::Style, coloring: PathColoring) -> Vec<LegendEntry> {
    let mut l = Figure::default_legend(style);
    if coloring == PathColoring::Gait {
        l.pop();
        l.extend(gait_legend());
    }
    l
}

/// A single-design figure (`hexevo render --run DIR`).
pub fn design_figure(v: &DesignView<'_>, trials: &[Trajectory]) -> Figure {
    let panel = design_panel(v, trials, None);
    let style = panel.scene.style.clone();
    let title = format!(
        "{} (sensors on: {})",
        v.env.name,
        sensors_text(&v.chromosome)
    );
    Figure::new(Some(title), vec![panel], 1).with_legend(legend(&style, v.coloring))
}

/// An environment with no design (`hexevo render --env NAME`): the walls, the blocks at
/// their nominal centres, the IR light, the UV goal and the start area, with cm ticks.
pub fn arena_figure(config: &ExperimentConfig, env: &Environment) -> Figure {
    let world = config.world();
    let mut scene = build_scene(&SceneInput::new(&world, &env.blocks));
    add_axes(&mut scene, world.colony.size as f32);
    let style = scene.style.clone();
    let n = env.blocks.len();
    let mut panel = Panel::new(
        format!(
            "{n} block{} at their nominal centres (each trial jitters them)",
            if n == 1 { "" } else { "s" }
        ),
        scene,
    );
    panel.labels_min_px = crate::render::figure::MIN_TICKED_PANEL_PX;
    let legend = vec![
        LegendEntry::new(Swatch::Fill(style.block_fill), "block"),
        LegendEntry::new(Swatch::Dot(style.ir_light), "IR light"),
        LegendEntry::new(Swatch::Dot(style.uv_light), "UV goal"),
        LegendEntry::new(Swatch::Fill(style.start_fill), "start area"),
    ];
    Figure::new(Some(format!("{}: the arena", env.name)), vec![panel], 1).with_legend(legend)
}

/// Fig. 6: one panel per environment.
pub fn figure6(mut panels: Vec<Panel>, coloring: PathColoring) -> Figure {
    // Grid panels are too small for tick labels: drop them and the margin they need.
    for p in &mut panels {
        p.scene.labels.clear();
        p.scene.camera = p.scene.fitted_camera();
    }
    let style = panels
        .first()
        .map(|p| p.scene.style.clone())
        .unwrap_or_default();
    let cols = if panels.len() > 4 {
        3
    } else {
        panels.len().max(1)
    };
    Figure::new(
        Some("Evolved sensors and paths after evolution (cf. the paper's Fig. 6)".into()),
        panels,
        cols,
    )
    .with_legend(legend(&style, coloring))
}

/// Fig. 7: the same design in the training world and in the `reality-gap` world, with
/// outlines of the robot every `every` steps.
pub fn figure7(
    v: &DesignView<'_>,
    train: &[Trajectory],
    gap: &[Trajectory],
    every: usize,
) -> Figure {
    let reached = |t: &[Trajectory]| t.iter().filter(|t| t.outcome.reached_at.is_some()).count();
    let mut left = design_panel(v, train, Some(every));
    left.title = format!(
        "training world `{}`: {}/{} reached",
        v.config.profile,
        reached(train),
        train.len()
    );
    let mut right = design_panel(v, gap, Some(every));
    right.title = format!(
        "`{}` world: {}/{} reached",
        v.config.paper_experiment.transfer_profile,
        reached(gap),
        gap.len()
    );
    let style = left.scene.style.clone();
    let title = format!(
        "{} ({}): outlines every {every} steps (cf. the paper's Fig. 7)",
        v.env.name,
        sensors_text(&v.chromosome)
    );
    let mut f = Figure::side_by_side(title, left, right);
    f.legend = legend(&style, v.coloring);
    f
}
