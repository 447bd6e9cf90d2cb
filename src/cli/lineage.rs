//! `hexevo lineage`: how a run's best body (or any individual) was found: its line of
//! descent back to generation 0 with what changed at each step, and where each of its
//! sensors came from; `--json` for the same as data, `--out` for the tree as a PNG.

use std::path::PathBuf;

use clap::Args;

use super::args::print_json;
use crate::error::Result;

use crate::experiment::history;
use crate::experiment::lineage::{resolve, Lineage};
use crate::experiment::RunDir;

/// `hexevo lineage`.
#[derive(Debug, Args)]
pub struct LineageArgs {
    /// A run folder.
    #[arg(long, value_name = "DIR")]
    pub run: PathBuf,
    /// The generation of the individual (default: the last one done).
    #[arg(long, value_name = "G")]
    pub generation: Option<u32>,
    /// The individual's index in its generation (default: the generation's best).
    #[arg(long, value_name = "I")]
    pub individual: Option<u32>,
    /// Print the lineage as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Also draw the line of descent as a tree of designs to this PNG (headless GPU).
    #[arg(long, value_name = "FILE.png")]
    pub out: Option<PathBuf>,
    /// The tree's width in pixels.
    #[arg(long, default_value_t = 1400)]
    pub width: u32,
    /// Play the line of descent into this animation: FILE.gif, or FILE.png for an animated
    /// PNG (400 px, 4 frames a second, at most 60 frames; headless GPU).
    #[arg(long, value_name = "FILE.gif|FILE.png")]
    pub animate: Option<PathBuf>,
    /// Draw the tree (and the animation) in the dark theme.
    #[arg(long)]
    pub dark: bool,
}

/// Runs `hexevo lineage`.
pub fn run(a: LineageArgs) -> Result<()> {
    if let Some(out) = &a.out {
        super::render::check_png(out, a.width, 100)?;
    }
    let format = match &a.animate {
        None => None,
        Some(p) => Some(
            crate::render::anim_encode::AnimFormat::of_path(p).ok_or_else(|| {
                crate::error::Error::input(format!(
                    "--animate {}: expected FILE.gif (animated GIF) or FILE.png (animated PNG)",
                    p.display()
                ))
            })?,
        ),
    };
    let rd = RunDir::open(&a.run)?;
    let h = history::read_dir(&rd, &mut super::render::recompute_progress(&a.run))?;
    let who = resolve(&h.pedigree, a.generation, a.individual)?;
    let l = Lineage::of(&h, who);
    if a.json {
        print_json(&l);
    } else {
        print_text(&l);
    }
    if let Some(out) = &a.out {
        let inputs = rd.inputs()?;
        super::render::draw_lineage(&inputs, &l, a.width, a.dark, out)?;
        errln!("wrote {}", out.display());
    }
    if let (Some(path), Some(format)) = (&a.animate, format) {
        let world = rd.inputs()?.config.world();
        let ctx = crate::render::GpuContext::headless()?;
        let style = crate::render::history::descent_style(a.dark);
        let bytes =
            crate::render::history::descent_animation(&ctx, &world, &l, &style, format, 4, 60)?;
        crate::render::anim_encode::save_animation_atomic(&bytes, path)?;
        errln!("wrote {}", path.display());
    }
    Ok(())
}

fn print_text(l: &Lineage) {
    let who = l.individual;
    outln!(
        "line of descent of generation {} #{}: {} generations, {} steps changed the design",
        who.generation,
        who.index,
        l.line.len(),
        l.key_steps.len().saturating_sub(2)
    );
    for k in &l.key_steps {
        let s = &l.line[k.at];
        let how = match s.birth {
            "random" => "random".to_string(),
            "elite" => format!("elite, copied from #{}", s.parents[0]),
            _ => format!(
                "bred from #{} and #{}",
                s.parents[0],
                s.parents.get(1).copied().unwrap_or(s.parents[0])
            ),
        };
        let what = if s.change_labels.is_empty() {
            format!("sensors {}", join_or_none(&s.sensors))
        } else {
            s.change_labels.join(", ")
        };
        let other = if s.from_other_parent.is_empty() {
            String::new()
        } else {
            format!(
                " [from the other parent: {}]",
                s.from_other_parent.join(", ")
            )
        };
        outln!(
            "  g{:<4} #{:<3} fitness {:>7.1} ({}/{} trials reached) {how}: {what}{other}",
            s.individual.generation,
            s.individual.index,
            k.fitness,
            k.successes,
            k.trials,
        );
    }
    outln!("sensor origins:");
    if l.sensor_origins.is_empty() {
        outln!("  (no sensor on)");
    }
    for o in &l.sensor_origins {
        let when = match o.how {
            "mutation" => format!(
                "switched on by mutation in generation {} #{}",
                o.origin.generation, o.origin.index
            ),
            _ => format!("on at random in generation 0 #{}", o.origin.index),
        };
        outln!("  {:<10} {when}", o.sensor);
    }
}

fn join_or_none(v: &[String]) -> String {
    if v.is_empty() {
        "none".into()
    } else {
        v.join(" ")
    }
}
