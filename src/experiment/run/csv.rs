//! The files a run appends a row to per generation: `generations.csv` (its header and
//! rows) and the history files.

use crate::experiment::history::{
    morphology_header, LINEAGE_FILE, LINEAGE_HEADER, MORPHOLOGY_FILE,
};
use crate::ga::Summary;

/// Header of `generations.csv`.
pub const CSV_HEADER: &str =
    "generation,best,mean,min,successes,mutation_rate_next,sensors_on,rules_used,chromosome";

/// One CSV row of a summary.
pub fn csv_row(s: &Summary) -> String {
    format!(
        "{},{},{},{},{},{},{},{},{}",
        s.generation,
        s.best,
        s.mean,
        s.min,
        s.successes,
        s.mutation_rate_next,
        s.sensors_on,
        s.rules_used,
        s.best_chromosome
    )
}

/// The files a run appends one row to per generation, with their headers, in the order
/// a generation's rows are appended: the history first, `generations.csv` last, so a
/// reader that sees a generation's row in `generations.csv` finds its history rows too.
pub(super) fn appended_files() -> [(&'static str, String); 3] {
    [
        (LINEAGE_FILE, LINEAGE_HEADER.to_string()),
        (MORPHOLOGY_FILE, morphology_header()),
        ("generations.csv", CSV_HEADER.to_string()),
    ]
}
