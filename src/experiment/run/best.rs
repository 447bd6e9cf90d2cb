//! The best files: `best.txt` and `best.json`, written after a run's last generation.

use super::dir::RunDir;
use super::inputs::RunInputs;
use crate::error::Result;
use crate::experiment::design_file::design_json;
use crate::experiment::fsutil::write_atomic;
use crate::ga::Summary;

/// Writes `best.txt` and `best.json` for the last generation's best.
pub fn write_best(dir: &RunDir, inputs: &RunInputs, s: &Summary) -> Result<()> {
    for (name, text) in best_files(inputs, s) {
        write_atomic(&dir.file(name), text.as_bytes())?;
    }
    Ok(())
}

/// The names and contents of `best.txt` and `best.json` for the last generation's best.
pub fn best_files(inputs: &RunInputs, s: &Summary) -> [(&'static str, String); 2] {
    [
        ("best.txt", format!("{}\n", s.best_chromosome)),
        (
            "best.json",
            design_json(&s.best_chromosome, &inputs.config, Some(s.best)),
        ),
    ]
}
