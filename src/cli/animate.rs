//! `hexevo render --animate replay|timelapse --out FILE.gif|FILE.png`: animations of a
//! design, headless, drawn by the same scene builder and renderer as every other image.

use std::path::PathBuf;

use super::args::resolve_design;
use super::render_args::RenderArgs;
use crate::error::{Error, Result};
use crate::experiment::RunDir;
use crate::render::anim_encode::{save_animation_atomic, AnimEncoder, AnimFormat, FPS_RANGE};
use crate::render::animation::{
    render_frame, replay_frames, timelapse_frames, AnimationKind, AnimationStyle, TimelapseTrials,
};
use crate::render::build::PathColoring;
use crate::render::figures::{record_trials, DesignView};
use crate::render::{GpuContext, Offscreen};

/// Side of the frames by default: small enough for a README, large enough to read.
pub const DEFAULT_SIZE: u32 = 400;
/// Most frames by default: five seconds at the default rate.
pub const DEFAULT_FRAMES: usize = 60;
/// Frames per second by default.
pub const DEFAULT_FPS: u32 = 12;

/// Checks every animation flag before anything is simulated or written.
fn check(a: &RenderArgs, kind: AnimationKind) -> Result<(AnimFormat, AnimationStyle, u32, usize)> {
    let format = AnimFormat::of_path(&a.out).ok_or_else(|| {
        Error::input(format!(
            "--out {}: expected FILE.gif (animated GIF) or FILE.png (animated PNG) for --animate",
            a.out.display()
        ))
    })?;
    let m = &a.anim;
    let fps = m.fps.unwrap_or(DEFAULT_FPS);
    if !FPS_RANGE.contains(&fps) {
        return Err(Error::input(format!(
            "--fps {fps}: expected {}..={} frames per second",
            FPS_RANGE.start(),
            FPS_RANGE.end()
        )));
    }
    let frames = m.frames.unwrap_or(DEFAULT_FRAMES);
    if !(2..=2000).contains(&frames) {
        return Err(Error::input(format!(
            "--frames {frames}: expected 2..=2000"
        )));
    }
    let size = m.size.unwrap_or(DEFAULT_SIZE);
    if !(64..=2048).contains(&size) {
        return Err(Error::input(format!(
            "--size {size}: expected 64..=2048 pixels"
        )));
    }
    if let Some(k) = a.trials {
        if k == 0 || k > 1000 {
            return Err(Error::input(format!("--trials {k}: expected 1..=1000")));
        }
    }
    let trials = a.trials.unwrap_or(3);
    match kind {
        AnimationKind::Replay => {
            let t = m.trial.unwrap_or(0);
            if t >= trials {
                return Err(Error::input(format!(
                    "--trial {t}: expected 0..={} (one of the {trials} trials; --trials sets how many)",
                    trials - 1
                )));
            }
        }
        AnimationKind::Timelapse => {
            if a.run.is_none() {
                return Err(Error::input(
                    "--animate timelapse draws a run's best design generation by generation: give --run DIR (a run folder of `hexevo evolve`)",
                ));
            }
            if a.generation.is_some() {
                return Err(Error::input(
                    "--generation N goes with --animate replay (the time-lapse shows every generation)",
                ));
            }
            if m.trial.is_some() {
                return Err(Error::input(
                    "--trial K goes with --animate replay (the time-lapse draws every trial)",
                ));
            }
        }
    }
    let style = AnimationStyle {
        size,
        dark: m.theme.as_deref() == Some("dark"),
        coloring: match a.color_by.as_str() {
            "gait" => PathColoring::Gait,
            _ => PathColoring::Time,
        },
    };
    Ok((format, style, fps, frames))
}

/// Runs `hexevo render --animate ...`.
pub fn run(a: &RenderArgs, kind: AnimationKind) -> Result<()> {
    let (format, style, fps, cap) = check(a, kind)?;
    let d = resolve_design(
        a.chromosome.as_deref(),
        a.run.as_deref(),
        a.generation,
        a.env.as_deref(),
        a.config.as_deref(),
    )?;
    let v = DesignView {
        config: &d.config,
        env: &d.env,
        chromosome: d.chromosome,
        caption: d.caption.clone(),
        coloring: style.coloring,
    };
    let profile = d.config.noise_profile(&d.config.profile)?;
    let seed = a.seed.unwrap_or(d.config.evaluation.seed);
    let trials = a.trials.unwrap_or(3);
    let frames = match kind {
        AnimationKind::Replay => {
            let t = record_trials(&v, profile, seed, trials, true);
            replay_frames(&v, &t, a.anim.trial.unwrap_or(0) as usize, cap, &style)
        }
        AnimationKind::Timelapse => {
            let dir: &PathBuf = a.run.as_ref().expect("checked: --run is given");
            let rows = RunDir::open(dir)?.curves()?;
            let fresh = TimelapseTrials {
                profile,
                seed,
                trials,
            };
            timelapse_frames(&v, &rows, &fresh, cap, &style)
        }
    };
    if frames.len() < 2 {
        return Err(Error::input(format!(
            "--animate {}: only {} frame to show (a run needs two generations done; a replay two steps)",
            kind.name(),
            frames.len()
        )));
    }
    let ctx = GpuContext::headless()?;
    let mut off = Offscreen::new(&ctx);
    let mut enc = AnimEncoder::new(format, style.size, style.size, frames.len() as u32, fps)?;
    for f in &frames {
        enc.push(&render_frame(&mut off, f, &style)?)?;
    }
    let bytes = enc.finish()?;
    save_animation_atomic(&bytes, &a.out)?;
    errln!(
        "wrote {} ({} frames of {}x{} at {fps} fps, {} KB, {})",
        a.out.display(),
        frames.len(),
        style.size,
        style.size,
        bytes.len().div_ceil(1024),
        ctx.info
    );
    Ok(())
}
