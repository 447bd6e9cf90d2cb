//! Reference runs made by the CLI, as the tests compare the studio, the worker and the
//! renderer against them.

use std::path::Path;
use std::process::Command;

/// Runs `hexevo evolve ARGS... --out DIR` and fails the test with the command's stderr if
/// it does not succeed.
pub fn evolve(dir: &Path, args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .arg("evolve")
        .args(args)
        .arg("--out")
        .arg(dir)
        .output()
        .expect("run hexevo evolve");
    assert!(
        out.status.success(),
        "hexevo evolve {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
