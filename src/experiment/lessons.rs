//! Lessons: short guided scenarios for teaching, each a text (what to try, what to watch),
//! a preset world and a preset design. They are data: `assets/lessons/NAME.toml` with the
//! design's bits beside it in `assets/lessons/`, embedded with `include_str!` so that every
//! build (the CLI, the studio, a web build) has them. One loader ([`lesson`]) reads a
//! shipped lesson by name or a lesson file by path, and says in one line what is wrong with
//! a bad one.
//!
//! Every shipped design is made by a command, written in the lesson's `made_by` field:
//! `hexevo encode FILE` (a design written in words; the bits are its output) or
//! `hexevo evolve ... --out DIR` (the design is `DIR/best.txt`). `tests/lessons.rs` runs
//! each command and checks that it gives the shipped bits, so no design is hand-waved.

use std::path::Path;

use serde::Deserialize;

use super::config::{is_file_arg, load_environment, toml_message, ExperimentConfig};
use crate::error::{Error, Result};
use crate::ga::Chromosome;
use crate::sim::Environment;

/// The shipped lessons: (name, the text of `assets/lessons/NAME.toml`), in menu order.
pub const SHIPPED_LESSONS: [(&str, &str); 6] = [
    (
        "uv-homing",
        include_str!("../../assets/lessons/uv-homing.toml"),
    ),
    (
        "feeler-at-ridge",
        include_str!("../../assets/lessons/feeler-at-ridge.toml"),
    ),
    (
        "feeler-appeared",
        include_str!("../../assets/lessons/feeler-appeared.toml"),
    ),
    (
        "double-ridge-evolved",
        include_str!("../../assets/lessons/double-ridge-evolved.toml"),
    ),
    (
        "wrong-world",
        include_str!("../../assets/lessons/wrong-world.toml"),
    ),
    (
        "reality-gap",
        include_str!("../../assets/lessons/reality-gap.toml"),
    ),
];

/// The shipped designs a lesson's `design` field names: (file name in `assets/lessons/`,
/// its text: the 212 bits).
pub const SHIPPED_DESIGNS: [(&str, &str); 4] = [
    (
        "uv-homing.txt",
        include_str!("../../assets/lessons/uv-homing.txt"),
    ),
    (
        "feeler-at-ridge.txt",
        include_str!("../../assets/lessons/feeler-at-ridge.txt"),
    ),
    (
        "double-ridge-evolved.txt",
        include_str!("../../assets/lessons/double-ridge-evolved.txt"),
    ),
    (
        "central-mountain-evolved.txt",
        include_str!("../../assets/lessons/central-mountain-evolved.txt"),
    ),
];

/// The shipped designs written in words (the design file format `hexevo encode` reads),
/// whose bits a lesson's `made_by` makes with `hexevo encode NAME`: (file name in
/// `assets/lessons/`, its text). Embedded, so the recipe works from any folder
/// ([`shipped_design_source`]).
pub const SHIPPED_DESIGN_SOURCES: [(&str, &str); 1] = [(
    "uv-homing.design.toml",
    include_str!("../../assets/lessons/uv-homing.design.toml"),
)];

/// The text of the shipped design in words named `path`'s file name (`uv-homing.design.toml`,
/// or `assets/lessons/uv-homing.design.toml`), if there is one.
pub fn shipped_design_source(path: &Path) -> Option<(&'static str, &'static str)> {
    let name = path.file_name()?.to_str()?;
    SHIPPED_DESIGN_SOURCES
        .iter()
        .find(|(n, _)| *n == name)
        .copied()
}

/// A lesson file as written (`assets/lessons/NAME.toml`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LessonFile {
    title: String,
    summary: String,
    env: String,
    #[serde(default)]
    profile: Option<String>,
    design: String,
    made_by: String,
    text: String,
    #[serde(rename = "try")]
    try_: Vec<String>,
    watch: Vec<String>,
    #[serde(default)]
    trial: Option<usize>,
}

/// A loaded lesson: its text, world and design, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Lesson {
    /// Its name (`uv-homing`), or the file it was read from.
    pub name: String,
    /// The title in the menu and above the text.
    pub title: String,
    /// One line for the list.
    pub summary: String,
    /// The preset world: a shipped environment name or an environment file.
    pub env: String,
    /// The noise profile its trials and a run started from it use (None: the config's).
    pub profile: Option<String>,
    /// The design's file (in `assets/lessons/` for a shipped lesson).
    pub design_file: String,
    /// The preset design.
    pub design: Chromosome,
    /// The command that made the design.
    pub made_by: String,
    /// The lesson's text (paragraphs separated by blank lines).
    pub text: String,
    /// What to try.
    pub try_: Vec<String>,
    /// What to watch.
    pub watch: Vec<String>,
    /// The trial the replay opens on: the one the text is about (the file's `trial`,
    /// else 0). Checked to be one of the configuration's trials.
    pub trial: usize,
}

/// The shipped lessons' names, comma-separated, for messages.
pub fn shipped_lesson_names() -> String {
    SHIPPED_LESSONS
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Every shipped lesson, in menu order.
pub fn shipped_lessons() -> Result<Vec<Lesson>> {
    SHIPPED_LESSONS.iter().map(|(n, _)| lesson(n)).collect()
}

/// A shipped lesson by name, or a lesson file by path (its design and an environment file
/// it names are read relative to the lesson file's folder).
pub fn lesson(arg: &str) -> Result<Lesson> {
    if is_file_arg(arg) {
        let path = Path::new(arg);
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::input(format!("{arg}: cannot read lesson file: {e}")))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        parse_lesson(arg, arg, &text, &|file| {
            let p = dir.join(file);
            std::fs::read_to_string(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))
        })
    } else {
        let (name, text) = SHIPPED_LESSONS
            .iter()
            .find(|(n, _)| *n == arg)
            .ok_or_else(|| {
                Error::input(format!(
                    "unknown lesson {arg:?}: expected one of {}, or a .toml file",
                    shipped_lesson_names()
                ))
            })?;
        parse_lesson(
            name,
            &format!("assets/lessons/{name}.toml"),
            text,
            &|file| {
                SHIPPED_DESIGNS
                    .iter()
                    .find(|(f, _)| *f == file)
                    .map(|(_, t)| t.to_string())
                    .ok_or_else(|| format!("no shipped design {file:?} in assets/lessons/"))
            },
        )
    }
}

/// Parses and checks a lesson's text. `origin` names it in messages; `read_design` reads
/// the file its `design` field names (from the embedded assets or beside a lesson file).
pub fn parse_lesson(
    name: &str,
    origin: &str,
    text: &str,
    read_design: &dyn Fn(&str) -> std::result::Result<String, String>,
) -> Result<Lesson> {
    let f: LessonFile =
        toml::from_str(text).map_err(|e| Error::input(toml_message(origin, text, &e)))?;
    let field = |k: &str, what: &str| Error::input(format!("{origin}: field `{k}`: {what}"));
    for (k, v) in [
        ("title", &f.title),
        ("summary", &f.summary),
        ("made_by", &f.made_by),
        ("text", &f.text),
    ] {
        if v.trim().is_empty() {
            return Err(field(k, "expected some text, found none"));
        }
    }
    if f.summary.contains('\n') {
        return Err(field("summary", "expected one line"));
    }
    if f.try_.is_empty() || f.watch.is_empty() {
        let k = if f.try_.is_empty() { "try" } else { "watch" };
        return Err(field(k, "expected at least one item"));
    }
    let cfg = ExperimentConfig::load(None)?;
    // The world: checked now, so a lesson that opens has a world that loads.
    let env_arg = resolve_beside(origin, &f.env);
    load_environment(&env_arg, &cfg).map_err(|e| field("env", &e.to_string()))?;
    if let Some(p) = &f.profile {
        cfg.noise_profile(p)
            .map_err(|e| field("profile", &e.to_string()))?;
    }
    let trial = f.trial.unwrap_or(0);
    if trial >= cfg.trial.trials.max(1) as usize {
        return Err(field(
            "trial",
            &format!(
                "{trial}: expected a trial the view replays, 0..{}",
                cfg.trial.trials.max(1)
            ),
        ));
    }
    let bits = read_design(&f.design).map_err(|e| field("design", &e))?;
    let design =
        Chromosome::parse(&bits).map_err(|e| field("design", &format!("{}: {e}", f.design)))?;
    Ok(Lesson {
        name: name.to_string(),
        title: f.title.trim().to_string(),
        summary: f.summary.trim().to_string(),
        env: env_arg,
        profile: f.profile,
        design_file: f.design,
        design,
        made_by: f.made_by.trim().to_string(),
        text: f.text.trim().to_string(),
        try_: f.try_,
        watch: f.watch,
        trial,
    })
}

/// An environment file named by a lesson file is relative to the lesson's folder; a
/// shipped name (or a shipped lesson's world) is kept as it is.
fn resolve_beside(origin: &str, env: &str) -> String {
    if !is_file_arg(env) || origin.starts_with("assets/lessons/") || Path::new(env).is_absolute() {
        return env.to_string();
    }
    match Path::new(origin).parent() {
        Some(d) if !d.as_os_str().is_empty() => d.join(env).display().to_string(),
        _ => env.to_string(),
    }
}

impl Lesson {
    /// The lesson's environment, loaded with `cfg`.
    pub fn environment(&self, cfg: &ExperimentConfig) -> Result<Environment> {
        load_environment(&self.env, cfg)
    }

    /// The text `hexevo lessons show NAME` prints: the title, the text, what to try and
    /// watch, and the preset (world, design, and the command that made it).
    pub fn show_text(&self) -> String {
        let rule = "=".repeat(self.title.chars().count());
        let mut s = format!("{}\n{rule}\n\n{}\n\nTry:\n", self.title, self.text);
        for t in &self.try_ {
            s.push_str(&format!("  - {t}\n"));
        }
        s.push_str("\nWatch:\n");
        for w in &self.watch {
            s.push_str(&format!("  - {w}\n"));
        }
        s.push_str(&format!("\nPreset world: {}\n", self.env));
        if let Some(p) = &self.profile {
            s.push_str(&format!("Noise profile: {p}\n"));
        }
        // `evolve ... --out DIR` writes the design to DIR/best.txt; `encode` prints it.
        let made_where = if self.made_by.contains("--out DIR") {
            " (the design: DIR/best.txt)"
        } else {
            ""
        };
        s.push_str(&format!(
            "Preset design ({}): {}\nMade by: {}{made_where}\n",
            self.design_file, self.design, self.made_by
        ));
        // The design in words the recipe encodes, so the recipe can be read and re-made
        // without the source tree (`hexevo encode NAME` finds the shipped file anywhere).
        if let Some(w) = self.made_by.strip_prefix("hexevo encode ") {
            if let Some((name, text)) = shipped_design_source(Path::new(w.trim())) {
                s.push_str(&format!("\nThe design in words ({name}, shipped):\n\n"));
                for l in text.lines() {
                    s.push_str(&format!("    {l}\n"));
                }
            }
        }
        s
    }
}
