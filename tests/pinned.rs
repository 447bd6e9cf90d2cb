//! Pinned outputs: the whole CLI path (config, environment, random draws, simulation, GA,
//! formatting) compared byte for byte with committed fixtures, one set per noise profile
//! (`paper`, `reality-gap`, and `test` from tests/fixtures/pinned/config.toml). Every other
//! determinism test compares two runs of the same build, so a change in how random numbers
//! are drawn passes them; this one does not.
//!
//! A change that alters these outputs on purpose (a new draw, a model fix) regenerates them
//! with `UPDATE_PINNED=1 cargo test --test pinned` (exactly "1"; `.ci/run` refuses to run
//! with it set); review `git diff tests/fixtures/pinned` and say why in the commit.

mod common;

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use common::cli::hexevo;

const CONFIG: &str = "tests/fixtures/pinned/config.toml";
const ENV: &str = "central-mountain";
const PROFILES: [&str; 3] = ["paper", "reality-gap", "test"];

fn fixture(profile: &str, name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/pinned")
        .join(profile)
        .join(name)
}

/// Compares `actual` with the fixture (or rewrites it under UPDATE_PINNED=1); returns the
/// mismatch, naming the first differing line.
fn pin(profile: &str, name: &str, actual: &[u8]) -> Option<String> {
    let path = fixture(profile, name);
    if std::env::var_os("UPDATE_PINNED").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, actual).unwrap();
        eprintln!("UPDATE_PINNED=1: rewrote {}", path.display());
        return None;
    }
    let expected = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) => {
            return Some(format!(
                "{}: {e} (UPDATE_PINNED=1 cargo test --test pinned writes it)",
                path.display()
            ))
        }
    };
    if expected == actual {
        return None;
    }
    // Show the first difference with some context (simulate.json is one long line).
    let at = expected
        .iter()
        .zip(actual)
        .position(|(x, y)| x != y)
        .unwrap_or(expected.len().min(actual.len()));
    let line = expected[..at].iter().filter(|&&b| b == b'\n').count() + 1;
    let around = |b: &[u8]| {
        let from = at.saturating_sub(40);
        String::from_utf8_lossy(&b[from.min(b.len())..(at + 80).min(b.len())]).replace('\n', "\\n")
    };
    Some(format!(
        "{} differs from this build's output at byte {at} (line {line}):\n  pinned: ...{}\n  now:    ...{}",
        path.display(),
        around(&expected),
        around(actual)
    ))
}

fn check_all(results: Vec<Option<String>>) {
    let bad: Vec<String> = results.into_iter().flatten().collect();
    assert!(
        bad.is_empty(),
        "pinned outputs changed:\n{}",
        bad.join("\n")
    );
}

fn stdout(c: &mut Command) -> Vec<u8> {
    c.assert().success().get_output().stdout.clone()
}

#[test]
fn pinned_evolve_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let mut results = Vec::new();
    for profile in PROFILES {
        let out = tmp.path().join(profile);
        hexevo()
            .args(["evolve", "--config", CONFIG, "--env", ENV, "--seed", "7"])
            .args(["--profile", profile, "--threads", "2", "--out"])
            .arg(&out)
            .assert()
            .success();
        for f in ["generations.csv", "best.txt"] {
            results.push(pin(profile, f, &std::fs::read(out.join(f)).unwrap()));
        }
    }
    check_all(results);
}

#[test]
fn pinned_simulate_and_evaluate() {
    let bits = common::designs::mixed().to_string();
    let mut results = Vec::new();
    for profile in PROFILES {
        let sim = stdout(
            hexevo()
                .args(["simulate", "--config", CONFIG, "--env", ENV])
                .args(["--chromosome", &bits, "--profile", profile])
                .args(["--start", "40,150,30", "--seed", "5", "--json"]),
        );
        results.push(pin(profile, "simulate.json", &sim));
        let eval = stdout(
            hexevo()
                .args(["evaluate", "--config", CONFIG, "--env", ENV])
                .args(["--chromosome", &bits, "--profile", profile])
                .args(["--trials", "40", "--seed", "5", "--json"]),
        );
        results.push(pin(profile, "evaluate.json", &eval));
    }
    check_all(results);
}
