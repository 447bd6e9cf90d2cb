//! Reference runs made by the CLI, as the tests compare the studio, the worker and the
//! renderer against them.

use std::path::{Path, PathBuf};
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

/// A central-mountain run of the small config (`tests/fixtures/small.toml`: 16
/// individuals), `generations` long, made by `hexevo evolve` in `dir/cli`; its folder.
pub fn small_run(dir: &Path, generations: u32) -> PathBuf {
    let run = dir.join("cli");
    evolve(
        &run,
        &[
            "--env",
            "central-mountain",
            "--config",
            "tests/fixtures/small.toml",
            "--generations",
            &generations.to_string(),
        ],
    );
    run
}
