//! The flags of `hexevo render`: the still's ([`RenderArgs`]) and the animation's
//! ([`AnimateArgs`]). `render.rs` and `animate.rs` both read them from here, so their
//! imports run one way: `render.rs` calls into `animate.rs`, never back.

use std::path::PathBuf;

use clap::Args;

use crate::render::animation::AnimationKind;

/// `hexevo render`.
#[derive(Debug, Args)]
#[command(after_help = ANIMATE_HELP)]
pub struct RenderArgs {
    /// `6`: a grid of every environment's best design from `--paper DIR` (a `hexevo paper`
    /// output folder); `7`: one design (--run or --chromosome) in the training world beside
    /// the `reality-gap` world. Default: one design in the Fig. 6 style, or with only
    /// `--env NAME` the empty arena.
    #[arg(long, value_parser = ["6", "7"])]
    pub figure: Option<String>,
    /// A `hexevo paper` output folder (for `--figure 6`).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["run", "chromosome"])]
    pub paper: Option<PathBuf>,
    /// A run folder: its final best design (or generation N's with --generation).
    #[arg(long, value_name = "DIR", conflicts_with = "chromosome")]
    pub run: Option<PathBuf>,
    /// Show the best design of this generation of the run.
    #[arg(long, value_name = "N", requires = "run")]
    pub generation: Option<u32>,
    /// The design as 212 characters of 0/1.
    #[arg(long, value_name = "BITS")]
    pub chromosome: Option<String>,
    /// Environment: a shipped name or a .toml file (default with --run: the run's). Alone,
    /// with no design: draw the empty arena (blocks, IR light, UV goal, start area).
    #[arg(long, value_name = "NAME|FILE")]
    pub env: Option<String>,
    /// Experiment config file merged over the shipped one.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Fresh trials drawn per panel (default 3; 1 for --figure 7).
    #[arg(long, value_name = "K")]
    pub trials: Option<u32>,
    /// Seed of the fresh trials (default: the config's evaluation seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Colour the paths by time (start blue, end red) or by the gait in use.
    #[arg(long, value_name = "time|gait", default_value = "time", value_parser = ["time", "gait"])]
    pub color_by: String,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1024)]
    pub width: u32,
    /// Image height in pixels (default 1024; for --figure 7, the height at which its two
    /// side-by-side panels fill the width: about 590 at the default width).
    #[arg(long)]
    pub height: Option<u32>,
    /// The PNG to write (atomically); with --animate, FILE.gif or FILE.png (animated).
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// Animations.
    #[command(flatten, next_help_heading = "Animation")]
    pub anim: AnimateArgs,
}

/// The animation flags of `hexevo render`, shown in its help under their own heading.
pub const ANIMATE_HELP: &str = "\
ANIMATIONS (--animate):
  replay     one trial of the design (--run DIR's final best, or --generation N's, or
             --chromosome BITS --env NAME) step by step, as the studio's replay shows it:
             the robot and its sensor cones move along the path; the other trials faint.
  timelapse  the run's best design of each generation (--run DIR), with its paths on the
             same fresh trials: how evolution found it.
  --out FILE.gif is an animated GIF (256 colours a frame); --out FILE.png (or .apng) is an
  animated PNG (APNG, lossless), which every current browser plays in an <img>. Animated
  WebP is not offered: the image library cannot encode it. Both loop forever and hold the
  last frame for a second. The frames are subsampled evenly to --frames, first and last
  kept. The defaults (400 px, at most 60 frames at 12 fps: five seconds) make a
  GIF of about 2 MB and an APNG of about 2.5 MB.";

/// The animation flags of `hexevo render`.
#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// Write an animation instead of a still: `replay` (one trial step by step) or
    /// `timelapse` (the run's best design generation by generation); see below.
    #[arg(long, value_name = "replay|timelapse", value_parser = ["replay", "timelapse"],
          conflicts_with_all = ["figure", "paper", "width", "height"])]
    pub animate: Option<String>,
    /// Frames per second of the animation [default: 12].
    #[arg(long, value_name = "N", requires = "animate")]
    pub fps: Option<u32>,
    /// Most frames: the trial's steps or the run's generations are subsampled evenly to
    /// this many, the first and the last kept [default: 60].
    #[arg(long, value_name = "N", requires = "animate")]
    pub frames: Option<usize>,
    /// Side of the square frames in pixels [default: 400].
    #[arg(long, value_name = "PX", requires = "animate")]
    pub size: Option<u32>,
    /// Colours: the figures' light page or the studio's dark theme [default: light].
    #[arg(long, value_name = "light|dark", value_parser = ["light", "dark"], requires = "animate")]
    pub theme: Option<String>,
    /// The trial replayed (0-based, below --trials) [default: 0].
    #[arg(long, value_name = "K", requires = "animate")]
    pub trial: Option<u32>,
}

impl AnimateArgs {
    /// The animation asked for, if any.
    pub fn kind(&self) -> Option<AnimationKind> {
        match self.animate.as_deref()? {
            "timelapse" => Some(AnimationKind::Timelapse),
            _ => Some(AnimationKind::Replay),
        }
    }
}
