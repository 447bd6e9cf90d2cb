//! The pieces the report and the data tables share: the constants, a world's name, a
//! claim's verdict, and how a number or a claim's cell is written.

use crate::experiment::claims::REPRODUCES;
use crate::experiment::study::choice::Setting;
use crate::experiment::study::search::{interval_label, SearchResults};
use crate::experiment::study::v1::{pct, WorldResult};

/// The commit the binary was built from (build.rs).
pub const COMMIT: &str = env!("HEXEVO_COMMIT");

/// The data files of a search study, in the order the report lists them.
pub const DATA_FILES: [&str; 8] = [
    "plan.toml",
    "claims.csv",
    "supplementary.csv",
    "true_curve.csv",
    "quantities.csv",
    "sensitivity.csv",
    "search.csv",
    "calibrated.toml",
];

/// A world's plain-words name in the report.
pub fn world_name(r: &SearchResults, s: &Setting) -> &'static str {
    if s.values.is_empty() {
        "default"
    } else if *s == r.study.origin() {
        "origin"
    } else if *s == r.winner {
        "winner"
    } else {
        "setting"
    }
}

/// Whether a probability reproduces (>= 0.5) and, with its interval, robustly (lower end
/// >= 0.5).
pub fn verdict(p: Option<f64>, i: Option<(f64, f64)>) -> &'static str {
    match (p, i) {
        (Some(p), Some((lo, _))) if p >= REPRODUCES && lo >= REPRODUCES => "reproduces robustly",
        (Some(p), _) if p >= REPRODUCES => "reproduces",
        (Some(_), _) => "does not reproduce",
        _ => "n/a",
    }
}

/// Claims reproduced robustly (interval's lower end >= 0.5).
pub fn robust(w: &WorldResult) -> usize {
    (0..6)
        .filter(|&k| {
            verdict(w.probs.probability[k], w.intervals.and_then(|i| i[k])) == "reproduces robustly"
        })
        .count()
}

/// A probability with four decimals, empty when there is none.
pub(super) fn num(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:.4}"))
}

/// A claim's cell in a table: its probability and interval, bold when it reproduces.
pub(super) fn cell(w: &WorldResult, k: usize) -> String {
    let p = w.probs.probability[k];
    let i = w.intervals.and_then(|i| i[k]);
    let text = format!("{} {}", pct(p), interval_label(&w.intervals, k));
    match verdict(p, i) {
        "reproduces robustly" => format!("**{text}** (robust)"),
        "reproduces" => format!("**{text}**"),
        _ => text,
    }
}
