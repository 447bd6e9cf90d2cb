//! Animations of a design: one trial replayed step by step (as the studio's replay shows
//! it), or a run's best design generation by generation (a time-lapse of how evolution
//! found it). Every frame is a colony scene from [`build_scene`], the builder of the
//! studio's view and of every figure, drawn by the same [`Offscreen`] renderer, under a
//! one-line caption. The encoders (GIF, APNG) are in [`super::anim_encode`].

use glam::Vec2;
use image::RgbaImage;

use super::build::{build_scene, PathColoring, SceneInput};
use super::figures::{record_trials, DesignView};
use super::text_fit::fit_text;
use crate::experiment::run::CurveRow;
use crate::render::colony::ColonyScene;
use crate::render::renderer::Layer;
use crate::render::scene::{auto_px_scale, Anchor, Label, Rect, Scene, Space, Viewport};
use crate::render::{theme, Offscreen, RenderError};
use crate::sim::{NoiseProfile, Trajectory};

/// What an animation shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnimationKind {
    /// One trial of a design, step by step: the robot and its sensors move along the path.
    Replay,
    /// A run's best design of each generation with its paths on fresh trials.
    Timelapse,
}

impl AnimationKind {
    /// The name on the command line (`--animate replay|timelapse`).
    pub fn name(self) -> &'static str {
        match self {
            AnimationKind::Replay => "replay",
            AnimationKind::Timelapse => "timelapse",
        }
    }
}

/// How the frames look.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnimationStyle {
    /// Side of the square frames in pixels.
    pub size: u32,
    /// Dark colours (the studio's dark theme).
    pub dark: bool,
    /// How the shown trial's path is coloured.
    pub coloring: PathColoring,
}

/// One frame before it is drawn: the colony scene and the caption above it.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSpec {
    /// The colony as [`build_scene`] makes it.
    pub scene: ColonyScene,
    /// One line of text above the colony (shortened with "..." if it does not fit).
    pub caption: String,
}

/// `cap` indices spread evenly over `0..n`, first and last included (all of them when
/// `n <= cap`): the frames kept when an animation is subsampled.
pub fn even_indices(n: usize, cap: usize) -> Vec<usize> {
    match (n, cap) {
        (0, _) | (_, 0) => Vec::new(),
        (n, cap) if n <= cap => (0..n).collect(),
        (n, 1) => vec![n - 1],
        // Rounded to the nearest index: i * (n - 1) / (cap - 1), exactly, in integers.
        (n, cap) => (0..cap)
            .map(|i| (2 * i * (n - 1) + (cap - 1)) / (2 * (cap - 1)))
            .collect(),
    }
}

/// The frames of a replay of `trials[trial]` (the other trials' paths faint, as in the
/// studio), subsampled evenly to at most `cap` frames from the start to the last step.
pub fn replay_frames(
    v: &DesignView<'_>,
    trials: &[Trajectory],
    trial: usize,
    cap: usize,
    style: &AnimationStyle,
) -> Vec<FrameSpec> {
    let Some(t) = trials.get(trial) else {
        return Vec::new();
    };
    let world = v.config.world();
    let design = v.chromosome.decode();
    let last = t.frames.len().saturating_sub(1);
    let ending = match t.outcome.reached_at {
        Some(s) => format!("reached the goal at step {s}"),
        None => format!("not reached in {} steps", t.outcome.limit),
    };
    even_indices(t.frames.len(), cap)
        .into_iter()
        .map(|k| FrameSpec {
            scene: build_scene(
                &SceneInput::new(&world, &v.env.blocks)
                    .trials(trials)
                    .at(trial, k)
                    .design(Some(&design))
                    .dark(style.dark)
                    .coloring(style.coloring)
                    // The travelled part and the part to come look different.
                    .split_at_frame(true),
            ),
            caption: format!(
                "{}: trial {trial}, step {}/{last} ({ending})",
                v.env.name, t.frames[k].t
            ),
        })
        .collect()
}

/// What a time-lapse re-simulates: each shown generation's best on the same fresh trials.
#[derive(Clone, Copy, Debug)]
pub struct TimelapseTrials<'a> {
    /// The world the trials are drawn in.
    pub profile: &'a NoiseProfile,
    /// Seed of the fresh trials (keyed like `hexevo evaluate --seed`).
    pub seed: u64,
    /// Trials per generation.
    pub trials: u32,
}

/// The frames of a time-lapse of a run: `rows` are its `generations.csv` (each generation's
/// best), subsampled evenly to at most `cap` generations, first and last included. Each
/// frame is that generation's best with its paths on the same fresh trials and the robot
/// at the first trial's start, as `hexevo render --run DIR --generation G` draws it.
pub fn timelapse_frames(
    v: &DesignView<'_>,
    rows: &[CurveRow],
    fresh: &TimelapseTrials<'_>,
    cap: usize,
    style: &AnimationStyle,
) -> Vec<FrameSpec> {
    let world = v.config.world();
    let last = rows.last().map_or(0, |r| r.generation);
    even_indices(rows.len(), cap)
        .into_iter()
        .map(|i| {
            let r = &rows[i];
            let g = DesignView {
                chromosome: r.chromosome,
                ..v.clone()
            };
            let trials = record_trials(&g, fresh.profile, fresh.seed, fresh.trials, true);
            let design = r.chromosome.decode();
            let ok = trials
                .iter()
                .filter(|t| t.outcome.reached_at.is_some())
                .count();
            let on = design.sensors_on();
            FrameSpec {
                scene: build_scene(
                    &SceneInput::new(&world, &v.env.blocks)
                        .trials(&trials)
                        .design(Some(&design))
                        .dark(style.dark)
                        .coloring(style.coloring),
                ),
                caption: format!(
                    "{}: generation {}/{last}, fitness {:.1}, {on} sensor{}, {ok}/{} reached",
                    v.env.name,
                    r.generation,
                    r.best,
                    if on == 1 { "" } else { "s" },
                    trials.len()
                ),
            }
        })
        .collect()
}

/// Caption font size in pixels at scale 1.
const CAPTION_PX: f32 = 13.0;

/// Draws one frame: the caption in a band along the top, the colony fitted below it, on
/// the theme's surround colour. Frames are opaque.
pub fn render_frame(
    off: &mut Offscreen,
    frame: &FrameSpec,
    style: &AnimationStyle,
) -> Result<RgbaImage, RenderError> {
    let n = style.size;
    let size = n as f32;
    let s = auto_px_scale(n, n);
    let surround = theme::surround(style.dark);
    let mut overlay = Scene::blank(Rect::new(0.0, 0.0, size, size));
    overlay.background = Some(surround);
    let pad = 4.0 * s;
    let fitted = {
        let r = off.renderer();
        fit_text(
            &frame.caption,
            CAPTION_PX * s,
            size - 2.0 * pad,
            1,
            &mut |t, px| r.measure_text(t, px).x,
        )
    };
    let band = fitted.as_ref().map_or(0.0, |f| f.height() + 2.0 * pad);
    if let Some(f) = fitted {
        for line in f.lines {
            overlay.labels.push(
                Label::new(
                    line,
                    Vec2::new(size * 0.5, pad),
                    Space::Units,
                    f.size_px / s,
                    theme::text(style.dark),
                )
                .anchored(Anchor::TopCenter),
            );
        }
    }
    let colony = Viewport::sub(Rect::new(0.0, band.round(), size, size), [n, n], s);
    off.clear = surround;
    off.render_layers(
        n,
        n,
        &[
            Layer {
                scene: &overlay,
                viewport: Viewport::full(n, n).with_px_scale(s),
            },
            Layer {
                scene: &frame.scene,
                viewport: colony,
            },
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn even_indices_keep_the_ends_and_spread_evenly() {
        assert_eq!(even_indices(5, 10), vec![0, 1, 2, 3, 4]);
        assert_eq!(even_indices(11, 3), vec![0, 5, 10]);
        assert_eq!(even_indices(10, 4), vec![0, 3, 6, 9]);
        assert_eq!(even_indices(7, 1), vec![6]);
        assert!(even_indices(0, 4).is_empty());
        for n in 2..200 {
            for cap in 2..n {
                let v = even_indices(n, cap);
                assert_eq!(v.len(), cap);
                assert_eq!((v[0], v[cap - 1]), (0, n - 1));
                assert!(v.windows(2).all(|w| w[0] < w[1]), "{n} {cap}: {v:?}");
                // Evenly: the gaps differ by at most one.
                let gaps: Vec<usize> = v.windows(2).map(|w| w[1] - w[0]).collect();
                let (lo, hi) = (gaps.iter().min().unwrap(), gaps.iter().max().unwrap());
                assert!(hi - lo <= 1, "{n} {cap}: {gaps:?}");
            }
        }
    }
}
