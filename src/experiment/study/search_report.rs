//! The search study's report (`report.md`) and its data (`claims.csv`, `quantities.csv`,
//! `sensitivity.csv`, `search.csv`, `calibrated.toml`, the plan), every table written with
//! the `csv` crate so any CSV reader reads it, and every number the report quotes taken
//! from those tables' values (tests/docs.rs checks that the shipped docs agree with them).
//!
//! Findings are the confirmation's probabilities with their intervals; search and screen
//! figures are labelled "screen" wherever they appear, never presented as findings.

//!
//! Split by concern: `cells` holds what the report and the tables share, `tables` the
//! data files, `markdown` the report's text, one function per section.

mod cells;
mod markdown;
mod tables;

use std::path::Path;

pub use cells::{robust, verdict, world_name, COMMIT, DATA_FILES};
pub use markdown::report;
pub use tables::{calibrated_toml, data};

use super::search::SearchResults;
use crate::error::Result;
use crate::experiment::fsutil::write_atomic;

/// Writes `report.md` and the data files into `out`.
pub fn write_search_report(
    r: &SearchResults,
    out: &Path,
    figures: &[(String, String)],
) -> Result<()> {
    for (name, bytes) in data(r)? {
        write_atomic(&out.join(name), &bytes)?;
    }
    write_atomic(&out.join("report.md"), report(r, figures).as_bytes())
}
