//! The `hexevo` command line: thin clap subcommands over the library.

/// Prints to stdout like `print!`; a closed pipe (`hexevo ... | head`) ends the process
/// quietly (see [`out::stdout`]).
macro_rules! out {
    ($($t:tt)*) => { $crate::cli::out::stdout(format_args!($($t)*)) };
}
/// Prints a line to stdout like `println!`; a closed pipe ends the process quietly.
macro_rules! outln {
    ($($t:tt)*) => { $crate::cli::out::stdout(format_args!("{}\n", format_args!($($t)*))) };
}
/// Prints a line to stderr like `eprintln!`, but never panics when stderr is closed.
macro_rules! errln {
    ($($t:tt)*) => { $crate::cli::out::stderr(format_args!("{}\n", format_args!($($t)*))) };
}

mod animate;
mod args;
mod compare;
mod encode;
mod evolve;
mod figures;
mod lessons;
mod lineage;
pub mod out;
mod paper;
mod render;
mod render_args;
mod serve;
mod sim_cmds;
mod study;
mod sweep;
mod sweep_figures;
mod trace;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::error::Result;
pub use args::*;
pub use figures::PngFigures;

/// hexevo: co-evolve a hexapod's sensor morphology and reactive controller (Parker & Nathan,
/// CEC 2010), headless or in a GPU studio.
#[derive(Debug, Parser)]
#[command(name = "hexevo", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evolve designs in an environment into a run folder (resumable).
    Evolve(evolve::EvolveArgs),
    /// Show a chromosome's morphology and rules in words.
    Decode(sim_cmds::DecodeArgs),
    /// Write a design's 212 bits from words: the inverse of `decode` (its JSON, or a TOML
    /// design file; see `hexevo encode --help` for the format).
    Encode(encode::EncodeArgs),
    /// Run one trial of a design and print its trajectory (a table of t, x, y, theta, gait,
    /// rule and detections; --json for the same as JSON).
    Simulate(sim_cmds::SimulateArgs),
    /// What each sensor reads at a pose, and the rule that fires.
    Sense(sim_cmds::SenseArgs),
    /// Success rate, steps to goal and fitness of a design over fresh trials.
    Evaluate(sim_cmds::EvaluateArgs),
    /// List, show or generate environments.
    Envs(sim_cmds::EnvsArgs),
    /// The studio's guided lessons: list them, or show one's text and preset world and
    /// design.
    Lessons(lessons::LessonsArgs),
    /// Run the paper's experiments and compare with its claims.
    Paper(paper::PaperArgs),
    /// The replication study: each claim's probability over many seeds, the unpublished
    /// choices that decide it, a calibrated world (resumable; local or Slurm).
    Study(study::StudyArgs),
    /// Many runs from one plan: run it on every core or on Slurm, status, collect.
    Sweep(sweep::SweepArgs),
    /// Render a design's paths, or the paper's Fig. 6 / Fig. 7, to PNG; or animate a replay
    /// or a run's time-lapse to GIF or APNG (headless GPU).
    Render(render_args::RenderArgs),
    /// Compare designs: one design in every environment (success rates and paths), or two
    /// designs side by side in one environment on the same trials.
    Compare(compare::CompareArgs),
    /// How a generation of a run was bred: parents and roulette draws, crossover cuts,
    /// mutated bits and the elite of each child (the studio's generation view, headless).
    Trace(trace::TraceArgs),
    /// How a run's best body (or any individual) was found: its line of descent with what
    /// changed at each step, and where each sensor came from (--json; --out tree.png).
    Lineage(lineage::LineageArgs),
    /// Plot learning curves (mean and best per generation), or with --morphology the
    /// population's sensors, angles and diversity over generations, to PNG (CPU).
    Plot(render::PlotArgs),
    /// Open the desktop evolution studio (the default with no subcommand; needs a display).
    Studio(crate::app::StudioArgs),
    /// Serve the studio's web site (dist/, built by scripts/build-web.sh) on 127.0.0.1.
    ServeWeb(serve::ServeWebArgs),
}

/// Runs the CLI on the process arguments and returns the exit code.
pub fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let cli = match Cli::try_parse_from(&args) {
        Ok(c) => c,
        Err(e) if e.use_stderr() => {
            let path = out::command_path(&<Cli as clap::CommandFactory>::command(), &args);
            errln!("{}", out::usage_error_line(&e, &path));
            return ExitCode::from(crate::error::EXIT_BAD_INPUT as u8);
        }
        Err(e) => {
            // --help and --version: clap's own text, on stdout.
            out!("{}", e.render());
            return ExitCode::SUCCESS;
        }
    };
    // Before any thread starts (setting the environment is only sound while the process
    // has one thread): the headless commands switch the Wayland probe off, the studio gets
    // a runtime directory where there is none; neither prints an "error" on success.
    let _runtime = if matches!(cli.command, None | Some(Command::Studio(_))) {
        crate::app::RuntimeDir::ensure()
    } else {
        crate::render::gpu::quiet_headless_probe();
        None
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            errln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        None => crate::app::run(crate::app::StudioArgs::default()),
        Some(Command::Studio(a)) => crate::app::run(a),
        Some(Command::Render(a)) => render::render(a),
        Some(Command::Plot(a)) => render::plot(a),
        Some(Command::Compare(a)) => compare::run(a),
        Some(Command::Trace(a)) => trace::run(a),
        Some(Command::Lineage(a)) => lineage::run(a),
        Some(Command::Evolve(a)) => evolve::run(a),
        Some(Command::Decode(a)) => sim_cmds::decode(a),
        Some(Command::Encode(a)) => encode::run(a),
        Some(Command::Simulate(a)) => sim_cmds::simulate(a),
        Some(Command::Sense(a)) => sim_cmds::sense(a),
        Some(Command::Evaluate(a)) => sim_cmds::evaluate(a),
        Some(Command::Envs(a)) => sim_cmds::envs(a),
        Some(Command::Lessons(a)) => lessons::run(a),
        Some(Command::Paper(a)) => paper::run(a),
        Some(Command::Study(a)) => study::run(a),
        Some(Command::Sweep(a)) => sweep::run(a),
        Some(Command::ServeWeb(a)) => serve::run(a),
    }
}
