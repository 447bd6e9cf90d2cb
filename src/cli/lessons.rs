//! `hexevo lessons`: the studio's guided lessons, headless (list them, show one's text and
//! preset).

use clap::{Args, Subcommand};

use crate::error::Result;
use crate::experiment::lessons::{lesson, shipped_lessons};

/// `hexevo lessons [show NAME|FILE]`.
#[derive(Debug, Args)]
pub struct LessonsArgs {
    /// What to do (default: list the shipped lessons).
    #[command(subcommand)]
    pub command: Option<LessonsCommand>,
}

/// The subcommands of `hexevo lessons`.
#[derive(Debug, Subcommand)]
pub enum LessonsCommand {
    /// List the shipped lessons: name, world and title.
    List,
    /// Print a lesson's text, what to try and watch, and its preset world and design.
    Show {
        /// A shipped lesson's name, or a lesson .toml file.
        #[arg(value_name = "NAME|FILE")]
        name: String,
    },
}

/// Runs `hexevo lessons`.
pub fn run(a: LessonsArgs) -> Result<()> {
    match a.command {
        None | Some(LessonsCommand::List) => {
            let all = shipped_lessons()?;
            let w = all.iter().map(|l| l.name.len()).max().unwrap_or(0);
            let e = all.iter().map(|l| l.env.len()).max().unwrap_or(0);
            for l in &all {
                outln!("{:<w$}  {:<e$}  {}", l.name, l.env, l.title);
            }
            outln!(
                "(`hexevo lessons show NAME` prints one; `hexevo studio --lesson NAME` opens it)"
            );
        }
        Some(LessonsCommand::Show { name }) => out!("{}", lesson(&name)?.show_text()),
    }
    Ok(())
}
