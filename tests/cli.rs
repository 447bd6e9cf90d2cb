//! CLI integration tests: every subcommand, the run-folder contract and every bad-input class.

use std::path::{Path, PathBuf};
use std::process::Command as StdCommand;

use assert_cmd::Command;
use predicates::prelude::*;
use serde_json::Value;

mod common;
use common::cli::hexevo;
use common::designs::{seeker, seeker_bits, SEEKER_BITS};

const SMALL: &str = "tests/fixtures/small.toml";

fn json(out: &[u8]) -> Value {
    serde_json::from_slice(out)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(out)))
}

fn fail_with(cmd: &mut Command, needle: &str) -> String {
    let out = cmd.assert().code(2).get_output().clone();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(
        err.contains(needle),
        "stderr {err:?} does not mention {needle:?}"
    );
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one-line error expected: {err:?}"
    );
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn help_works_for_every_subcommand() {
    for sub in [
        "evolve", "decode", "simulate", "sense", "evaluate", "envs", "paper", "studio",
    ] {
        hexevo()
            .args([sub, "--help"])
            .assert()
            .success()
            .stdout(predicate::str::contains("Usage"));
    }
    hexevo().arg("--help").assert().success();
}

/// The library's encoder writes the seeker as the bit string written out by hand, so the
/// tests that compare a printed chromosome with [`SEEKER_BITS`] check the library against
/// an independent value.
#[test]
fn the_seeker_encodes_to_its_hand_written_bits() {
    assert_eq!(SEEKER_BITS.len(), 212);
    assert_eq!(seeker().to_string(), SEEKER_BITS);
}

#[test]
fn decode_in_words_and_json() {
    let bits = seeker_bits();
    hexevo().args(["decode", &bits]).assert().success().stdout(
        predicate::str::contains("default gait: right-7")
            .and(predicate::str::contains("sensors on: 1 (uv#8)")),
    );
    let v = json(
        &hexevo()
            .args(["decode", &bits, "--json"])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    let s = v["sensors"].as_array().unwrap();
    assert_eq!(s.len(), 12);
    assert_eq!(s[0]["kind"], "tactile");
    assert_eq!(s[0]["range"], 25.0);
    assert_eq!(s[4]["kind"], "ir");
    assert_eq!(s[8]["kind"], "uv");
    assert_eq!(s[8]["enabled"], true);
    assert_eq!(s[8]["range"], 434.0);
    assert_eq!(s[8]["gait"], 0);
    for k in ["slot", "kind", "enabled", "angle_deg", "range", "gait"] {
        assert!(s[3].get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["default_gait"], 14);
    assert_eq!(v["sensors_on"], 1);
    assert_eq!(v["rules_used"], 2);
}

#[test]
fn malformed_chromosomes_name_length_character_and_position() {
    fail_with(
        hexevo().args(["decode", "0101"]),
        "4 characters, expected 212",
    );
    let mut bad = "0".repeat(212);
    bad.replace_range(30..31, "2");
    fail_with(hexevo().args(["decode", &bad]), "'2' at position 30");
    fail_with(
        hexevo().args(["simulate", "--chromosome", "01", "--env", "open"]),
        "--chromosome",
    );
}

#[test]
fn simulate_is_deterministic_without_noise_and_jitter() {
    let bits = seeker_bits();
    let run = |seed: &str, quiet: bool| {
        let mut c = hexevo();
        c.args([
            "simulate",
            "--chromosome",
            &bits,
            "--env",
            "central-mountain",
            "--start",
            "40,150,0",
            "--seed",
            seed,
            "--json",
        ]);
        if quiet {
            c.args(["--no-noise", "--no-jitter"]);
        }
        String::from_utf8(c.assert().success().get_output().stdout.clone()).unwrap()
    };
    // Without noise and jitter nothing random is left: different seeds agree exactly ...
    let a = run("1", true);
    let b = run("2", true);
    assert_eq!(a, b, "--no-noise --no-jitter still depends on --seed");
    assert_eq!(a, run("77", true));
    // ... and with them the seed matters.
    assert_ne!(run("1", false), run("2", false), "noise ignores --seed");
    let v = json(a.as_bytes());
    let traj = v["trajectory"].as_array().unwrap();
    let steps = v["steps"].as_u64().unwrap() as usize;
    assert_eq!(traj.len(), steps + 1);
    assert!(traj[0]["gait"].is_null() && traj[0]["rule"].is_null());
    assert_eq!(traj[0]["x"], 40.0);
    assert_eq!(v["start"]["theta"], 0.0);
    assert_eq!(v["blocks"].as_array().unwrap().len(), 8);
    assert_eq!(v["blocks"][0], serde_json::json!([150.0, 105.0]));
    for f in &traj[1..] {
        assert_eq!(f["detections"].as_array().unwrap().len(), 12);
        let rule = f["rule"].as_u64().unwrap();
        let det = &f["detections"];
        // Rule 8 fires exactly when slot 8 detects (the only sensor on).
        assert_eq!(rule == 8, det[8] == true);
        assert!(f["theta"].as_f64().unwrap() >= 0.0 && f["theta"].as_f64().unwrap() < 360.0);
    }
    assert_eq!(
        v["reached"].as_bool().unwrap(),
        v["fitness"].as_f64().unwrap() > 6276.0
    );
    let last = traj.last().unwrap();
    assert_eq!(last["x"], v["final"]["x"]);
    // The light-seeker reaches the goal in the open.
    let open = json(
        &hexevo()
            .args([
                "simulate",
                "--chromosome",
                &bits,
                "--env",
                "open",
                "--start",
                "40,150,0",
                "--no-noise",
                "--json",
            ])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(open["reached"], true);
    // Noise changes with the seed.
    let s1 = hexevo()
        .args([
            "simulate",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--seed",
            "1",
            "--json",
        ])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let s2 = hexevo()
        .args([
            "simulate",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--seed",
            "2",
            "--json",
        ])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    assert_ne!(s1, s2);
    // --steps limits the trial.
    let short = json(
        &hexevo()
            .args([
                "simulate",
                "--chromosome",
                &bits,
                "--env",
                "open",
                "--steps",
                "3",
                "--json",
            ])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(short["steps"], 3);
}

#[test]
fn simulate_and_sense_reject_colliding_poses() {
    let bits = seeker_bits();
    fail_with(
        hexevo().args([
            "simulate",
            "--chromosome",
            &bits,
            "--env",
            "central-mountain",
            "--start",
            "150,150,0",
            "--no-jitter",
        ]),
        "overlaps",
    );
    fail_with(
        hexevo().args([
            "sense",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--pose",
            "5,150,0",
        ]),
        "overlaps",
    );
    fail_with(
        hexevo().args([
            "sense",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--pose",
            "5,150",
        ]),
        "X,Y,THETA",
    );
}

#[test]
fn sense_reports_detections_rule_and_gait() {
    let bits = seeker_bits();
    let v = json(
        &hexevo()
            .args([
                "sense",
                "--chromosome",
                &bits,
                "--env",
                "open",
                "--pose",
                "100,150,0",
                "--json",
            ])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(v["detections"].as_array().unwrap().len(), 12);
    assert_eq!(v["detections"][8], true);
    assert_eq!(v["rule"], 8);
    assert_eq!(v["gait"], 0);
    let v = json(
        &hexevo()
            .args([
                "sense",
                "--chromosome",
                &bits,
                "--env",
                "open",
                "--pose",
                "100,150,-90",
                "--json",
            ])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(v["rule"], 12);
    assert_eq!(v["gait"], 14);
    hexevo()
        .args([
            "sense",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--pose",
            "100,150,0",
        ])
        .assert()
        .success()
        .stdout(predicate::str::contains("rule 8 fires: gait straight"));
}

#[test]
fn evaluate_reports_success_rate() {
    let bits = seeker_bits();
    let v = json(
        &hexevo()
            .args([
                "evaluate",
                "--chromosome",
                &bits,
                "--env",
                "open",
                "--trials",
                "20",
                "--json",
            ])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(v["trials"], 20);
    assert!(v["success_rate"].as_f64().unwrap() > 0.9, "{v}");
    assert!(v["mean_steps_to_goal"].as_f64().unwrap() > 40.0);
    assert!(v["mean_fitness"].as_f64().unwrap() > 6276.0);
    // A design with nothing on never gets there.
    let none = "0".repeat(212);
    let v = json(
        &hexevo()
            .args([
                "evaluate",
                "--chromosome",
                &none,
                "--env",
                "open",
                "--trials",
                "5",
                "--steps",
                "50",
                "--json",
            ])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(v["successes"], 0);
    assert!(v["mean_steps_to_goal"].is_null());
    // Same answer on 1 and 2 threads, and in the reality-gap world it is noisier.
    let a = hexevo()
        .args([
            "evaluate",
            "--chromosome",
            &bits,
            "--env",
            "central-mountain",
            "--trials",
            "30",
            "--threads",
            "1",
            "--json",
        ])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let b = hexevo()
        .args([
            "evaluate",
            "--chromosome",
            &bits,
            "--env",
            "central-mountain",
            "--trials",
            "30",
            "--threads",
            "2",
            "--json",
        ])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    assert_eq!(a, b);
    // The reality-gap profile is the noisier world: the same design scores worse there, and
    // its 200-step limit shows in the mean arrival step.
    let eval = |profile: &str| {
        json(
            &hexevo()
                .args(["evaluate", "--chromosome", &bits, "--env", "open"])
                .args(["--profile", profile, "--trials", "60", "--json"])
                .assert()
                .success()
                .get_output()
                .stdout,
        )
    };
    let (paper, gap) = (eval("paper"), eval("reality-gap"));
    assert_eq!(gap["trials"], 60);
    let f = |v: &Value, k: &str| v[k].as_f64().unwrap_or(f64::NAN);
    assert!(
        f(&gap, "success_rate") < f(&paper, "success_rate"),
        "reality-gap {gap} vs paper {paper}"
    );
    if let Some(t) = gap["mean_steps_to_goal"].as_f64() {
        assert!(t <= 200.0, "{gap}");
    }
    fail_with(
        hexevo().args([
            "evaluate",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--trials",
            "0",
        ]),
        "--trials 0",
    );
    fail_with(
        hexevo().args([
            "evaluate",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--profile",
            "nope",
        ]),
        "reality-gap",
    );
}

/// Walking straight with no sensors for 40 steps from a fixed pose (clear of walls and the
/// goal), the final heading's
/// spread over seeds is the gait noise alone: +/-0.2 degrees a step in `paper`, +/-3 in
/// `reality-gap` (15 times the standard deviation).
#[test]
fn reality_gap_headings_spread_more_than_papers() {
    let sd = |profile: &str| {
        let thetas: Vec<f64> = (0..16)
            .map(|seed| {
                let v = json(
                    &hexevo()
                        .args(["simulate", "--chromosome", &"0".repeat(212)])
                        .args(["--env", "open", "--start", "40,100,0", "--steps", "40"])
                        .args(["--profile", profile, "--seed", &seed.to_string(), "--json"])
                        .assert()
                        .success()
                        .get_output()
                        .stdout,
                );
                let t = v["final"]["theta"].as_f64().unwrap();
                // Headings near 0 wrap to 360: centre them on 0.
                if t > 180.0 {
                    t - 360.0
                } else {
                    t
                }
            })
            .collect();
        let m = thetas.iter().sum::<f64>() / thetas.len() as f64;
        (thetas.iter().map(|t| (t - m).powi(2)).sum::<f64>() / (thetas.len() - 1) as f64).sqrt()
    };
    let (paper, gap) = (sd("paper"), sd("reality-gap"));
    // Expected sd: 0.2 / sqrt(3) * sqrt(40) = 0.73 and 3 / sqrt(3) * sqrt(40) = 11.
    assert!(
        paper > 0.3 && paper < 1.5,
        "paper heading sd {paper:.3} over 40 steps, expected ~0.73"
    );
    assert!(
        gap > 6.0 && gap < 18.0,
        "reality-gap heading sd {gap:.3} over 40 steps, expected ~11"
    );
}

#[test]
fn envs_list_show_generate() {
    let v = json(
        &hexevo()
            .args(["envs", "list", "--json"])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(v.as_array().unwrap().len(), 8);
    hexevo()
        .args(["envs", "show", "double-ridge"])
        .assert()
        .success()
        .stdout(predicate::str::contains("[110.0, 45.0]"));
    let a = hexevo()
        .args(["envs", "generate", "--seed", "7"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let b = hexevo()
        .args(["envs", "generate", "--seed", "7"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    assert_eq!(a, b);
    // A generated file loads as an environment.
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("mine.toml");
    hexevo()
        .args(["envs", "generate", "--seed", "7", "--out"])
        .arg(&f)
        .assert()
        .success();
    hexevo().args(["envs", "show"]).arg(&f).assert().success();
    // The committed random environments are what `envs generate` makes.
    for (seed, name) in [(1, "random-one"), (2, "random-two"), (3, "random-three")] {
        let out = hexevo()
            .args([
                "envs",
                "generate",
                "--seed",
                &seed.to_string(),
                "--name",
                name,
            ])
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        let file = std::fs::read_to_string(format!("assets/environments/{name}.toml")).unwrap();
        assert_eq!(String::from_utf8(out).unwrap(), file);
    }
}

#[test]
fn unknown_environments_list_the_valid_names() {
    fail_with(
        hexevo().args(["envs", "show", "moon"]),
        "central-mountain, single-left-ridge",
    );
    fail_with(
        hexevo().args(["evolve", "--env", "moon"]),
        "expected one of",
    );
    fail_with(
        hexevo().args(["envs", "show", "missing/file.toml"]),
        "missing/file.toml",
    );
}

#[test]
fn bad_environment_files_name_file_and_block() {
    let dir = tempfile::tempdir().unwrap();
    let w = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let p = w("start.toml", "name = \"x\"\nblocks = [[45.0, 150.0]]\n");
    fail_with(hexevo().args(["envs", "show"]).arg(&p), "blocks[0]");
    let p = w(
        "goal.toml",
        "name = \"x\"\nblocks = [[100.0, 100.0], [270.0, 150.0]]\n",
    );
    fail_with(
        hexevo().args(["envs", "show"]).arg(&p),
        "blocks[1] at (270, 150)",
    );
    let p = w("outside.toml", "name = \"x\"\nblocks = [[5.0, 100.0]]\n");
    fail_with(
        hexevo().args(["envs", "show"]).arg(&p),
        "inside the 300 x 300 colony",
    );
    let p = w("syntax.toml", "name = \"x\"\nblocks = [[5.0, 100.0]\n");
    fail_with(hexevo().args(["envs", "show"]).arg(&p), "syntax.toml:");
    let p = w("field.toml", "name = \"x\"\nblock = []\n");
    fail_with(hexevo().args(["envs", "show"]).arg(&p), "block");
    let many: Vec<String> = (0..65).map(|i| format!("[{}.0, 250.0]", 100 + i)).collect();
    let p = w(
        "many.toml",
        &format!("name = \"x\"\nblocks = [{}]\n", many.join(",")),
    );
    fail_with(hexevo().args(["envs", "show"]).arg(&p), "65 blocks");
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn evolve(dir: &Path, extra: &[&str]) -> Value {
    let out = hexevo()
        .args([
            "evolve",
            "--env",
            "central-mountain",
            "--config",
            SMALL,
            "--seed",
            "4",
            "--json",
            "--out",
        ])
        .arg(dir)
        .args(extra)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    json(&out)
}

#[test]
fn evolve_writes_the_run_folder_contract() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let v = evolve(&dir, &[]);
    for k in [
        "run_dir",
        "generations",
        "wall_s",
        "robot_steps",
        "robot_steps_per_s",
        "best_fitness",
    ] {
        assert!(v.get(k).is_some(), "summary lacks {k}: {v}");
    }
    assert_eq!(v["generations"], 6);
    for f in [
        "config.toml",
        "environment.toml",
        "generations.csv",
        "best.txt",
        "best.json",
        "checkpoint.json",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let csv = read(&dir.join("generations.csv"));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "generation,best,mean,min,successes,mutation_rate_next,sensors_on,rules_used,chromosome"
    );
    assert_eq!(lines.len(), 7);
    let last: Vec<&str> = lines[6].split(',').collect();
    assert_eq!(last[0], "5");
    assert_eq!(last[8].len(), 212);
    assert_eq!(read(&dir.join("best.txt")).trim(), last[8]);
    let best = json(read(&dir.join("best.json")).as_bytes());
    assert_eq!(
        best["fitness"].as_f64().unwrap(),
        last[1].parse::<f64>().unwrap()
    );
    assert_eq!(best["sensors"].as_array().unwrap().len(), 12);
    assert_eq!(
        v["best_fitness"].as_f64().unwrap(),
        last[1].parse::<f64>().unwrap()
    );
    let cfg = read(&dir.join("config.toml"));
    assert!(
        cfg.contains("seed = 4") && cfg.contains("population = 16"),
        "{cfg}"
    );
    // The run folder feeds the other commands: its best design, environment and config,
    // exactly as if given by hand.
    let cfg_path = dir.join("config.toml");
    let by_hand = |sub: &str, extra: &[&str]| {
        hexevo()
            .args([
                sub,
                "--chromosome",
                last[8],
                "--env",
                "central-mountain",
                "--config",
            ])
            .arg(&cfg_path)
            .args(extra)
            .assert()
            .success()
            .get_output()
            .stdout
            .clone()
    };
    let from_run = |sub: &str, extra: &[&str]| {
        hexevo()
            .args([sub, "--run"])
            .arg(&dir)
            .args(extra)
            .assert()
            .success()
            .get_output()
            .stdout
            .clone()
    };
    let ev = from_run("evaluate", &["--trials", "5", "--json"]);
    assert_eq!(json(&ev)["trials"], 5);
    assert_eq!(ev, by_hand("evaluate", &["--trials", "5", "--json"]));
    let sim = from_run("simulate", &["--json"]);
    assert!(json(&sim)["trajectory"].as_array().unwrap().len() > 1);
    assert_eq!(sim, by_hand("simulate", &["--json"]));
    // --out must be absent or empty.
    fail_with(
        hexevo()
            .args(["evolve", "--env", "open", "--out"])
            .arg(&dir),
        "not empty",
    );
}

#[test]
fn evolve_trains_in_the_reality_gap_profile_when_asked() {
    let tmp = tempfile::tempdir().unwrap();
    let paper = tmp.path().join("paper");
    let gap = tmp.path().join("gap");
    evolve(&paper, &["--generations", "2"]);
    evolve(&gap, &["--generations", "2", "--profile", "reality-gap"]);
    assert!(read(&gap.join("config.toml")).contains("profile = \"reality-gap\""));
    assert_ne!(
        read(&paper.join("generations.csv")),
        read(&gap.join("generations.csv"))
    );
}

#[test]
fn generations_csv_is_identical_on_one_and_two_threads() {
    let tmp = tempfile::tempdir().unwrap();
    evolve(&tmp.path().join("a"), &["--threads", "1"]);
    evolve(&tmp.path().join("b"), &["--threads", "2"]);
    for f in [
        "generations.csv",
        "best.txt",
        "best.json",
        "checkpoint.json",
    ] {
        assert_eq!(
            read(&tmp.path().join("a").join(f)),
            read(&tmp.path().join("b").join(f)),
            "{f}"
        );
    }
}

/// `generations.csv` is appended a row per generation (not rewritten and renamed), so a
/// kill can leave its last row cut short; resuming drops that row and ends bit-identical to
/// an uninterrupted run. The cut rows: part of the row after the checkpoint ("12,6..."),
/// and its first character alone, "1", which reads as an earlier generation.
#[test]
fn resume_after_a_torn_last_csv_row_equals_an_uninterrupted_run() {
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    evolve(&full, &["--generations", "14"]);
    let row12 = read(&full.join("generations.csv"))
        .lines()
        .nth(13)
        .unwrap()
        .to_string();
    assert!(row12.starts_with("12,"));
    for (k, torn) in [&row12[..row12.len() / 2], &row12[..1]].iter().enumerate() {
        let part = tmp.path().join(format!("part{k}"));
        evolve(&part, &["--generations", "12"]);
        let csv = part.join("generations.csv");
        let mut text = read(&csv);
        text.push_str(torn);
        std::fs::write(&csv, text).unwrap();
        hexevo()
            .args(["evolve", "--resume"])
            .arg(&part)
            .args(["--generations", "14"])
            .assert()
            .success();
        for f in ["generations.csv", "best.txt", "checkpoint.json"] {
            assert_eq!(
                read(&full.join(f)),
                read(&part.join(f)),
                "{f} after resuming past the torn row {torn:?}"
            );
        }
    }
}

#[test]
fn resume_equals_an_uninterrupted_run() {
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    evolve(&full, &[]);
    let part = tmp.path().join("part");
    evolve(&part, &["--generations", "3"]);
    // As if killed after writing a CSV row but before its checkpoint.
    let ck = read(&part.join("checkpoint.json"));
    hexevo()
        .args(["evolve", "--resume"])
        .arg(&part)
        .args(["--generations", "4"])
        .assert()
        .success();
    std::fs::write(part.join("checkpoint.json"), ck).unwrap();
    hexevo()
        .args(["evolve", "--resume"])
        .arg(&part)
        .args(["--generations", "6", "--threads", "1"])
        .assert()
        .success();
    for f in [
        "generations.csv",
        "best.txt",
        "best.json",
        "checkpoint.json",
    ] {
        assert_eq!(read(&full.join(f)), read(&part.join(f)), "{f}");
    }
    // A finished run resumes to nothing and changes nothing.
    let before = read(&part.join("generations.csv"));
    hexevo()
        .args(["evolve", "--resume"])
        .arg(&part)
        .assert()
        .success();
    assert_eq!(before, read(&part.join("generations.csv")));
    // Resume takes only --generations and --threads; and cannot shrink a run.
    let err = hexevo()
        .args(["evolve", "--resume"])
        .arg(&part)
        .args(["--seed", "3"])
        .assert()
        .code(2)
        .get_output()
        .stderr
        .clone();
    let err = String::from_utf8_lossy(&err);
    assert!(
        err.contains("--seed") && !err.contains("panicked"),
        "--resume with --seed: {err}"
    );
    assert_eq!(
        before,
        read(&part.join("generations.csv")),
        "a refused resume wrote"
    );
    fail_with(
        hexevo()
            .args(["evolve", "--resume"])
            .arg(&part)
            .args(["--generations", "2"]),
        "only extend",
    );
    fail_with(
        hexevo().args(["evolve", "--resume"]).arg(tmp.path()),
        "not a run folder",
    );
}

#[test]
fn ctrl_c_leaves_a_resumable_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let bin = assert_cmd::cargo::cargo_bin("hexevo");
    let mut child = StdCommand::new(&bin)
        .args([
            "evolve",
            "--env",
            "central-mountain",
            "--config",
            SMALL,
            "--seed",
            "4",
            "--generations",
            "1000000",
            "--out",
        ])
        .arg(&dir)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let csv = dir.join("generations.csv");
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&csv).map_or(0, |s| s.lines().count()) < 4 {
        assert!(t0.elapsed().as_secs() < 60, "the run did not start");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let ok = StdCommand::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let done = read(&csv).lines().count() as u32 - 1;
    let n = (done + 2).to_string();
    hexevo()
        .args(["evolve", "--resume"])
        .arg(&dir)
        .args(["--generations", &n])
        .assert()
        .success();
    let full = tmp.path().join("full");
    evolve(&full, &["--generations", &n]);
    assert_eq!(read(&full.join("generations.csv")), read(&csv));
    assert_eq!(read(&full.join("best.txt")), read(&dir.join("best.txt")));
}

#[test]
fn bad_config_files_get_one_line_errors_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let cfg = |name: &str, text: &str| -> PathBuf {
        let p = tmp.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let cases: Vec<(PathBuf, &str)> = vec![
        (
            tmp.path().join("missing.toml"),
            "missing.toml: cannot read config file",
        ),
        (
            cfg("syntax.toml", "[ga\npopulation = 3\n"),
            "syntax.toml:1:",
        ),
        (
            cfg("unknown.toml", "[ga]\npopulaton = 3\n"),
            "unknown key `ga.populaton`",
        ),
        (
            cfg("type.toml", "[ga]\npopulation = \"many\"\n"),
            "`ga.population` is a string, expected an integer",
        ),
        (
            cfg("zero.toml", "[ga]\npopulation = 0\n"),
            "ga.population = 0",
        ),
        (
            cfg("huge.toml", "[ga]\npopulation = 1000000000\n"),
            "ga.population = 1000000000",
        ),
        (
            cfg("neg.toml", "[colony]\ngoal_radius = -1.0\n"),
            "colony.goal_radius = -1",
        ),
        (
            cfg("negrange.toml", "[sensors]\nrange_step = -14.0\n"),
            "sensors.range_step = -14",
        ),
        (
            cfg("prob.toml", "[profiles.reality-gap]\nlight_miss = 1.5\n"),
            "profiles.reality-gap.light_miss",
        ),
        (
            cfg("gaits.toml", "gaits = []\n"),
            "gaits: found 0 entries, expected 16",
        ),
    ];
    for (path, needle) in cases {
        let mut c = hexevo();
        c.args(["evolve", "--env", "open", "--config"])
            .arg(&path)
            .arg("--out")
            .arg(&out);
        let err = fail_with(&mut c, needle);
        assert!(
            err.contains(path.file_name().unwrap().to_str().unwrap()),
            "{err} does not name the file"
        );
        assert!(!out.exists(), "a failed start left {}", out.display());
    }
    fail_with(
        hexevo()
            .args(["evolve", "--env", "open", "--generations", "0", "--out"])
            .arg(&out),
        "ga.generations = 0",
    );
    fail_with(
        hexevo()
            .args(["evolve", "--env", "open", "--threads", "0", "--out"])
            .arg(&out),
        "--threads 0",
    );
    assert!(!out.exists());
    fail_with(
        hexevo()
            .args(["evolve", "--env", "open", "--profile", "moon", "--out"])
            .arg(&out),
        "unknown profile",
    );
    assert!(!out.exists());
}

#[test]
fn unknown_arguments_exit_2() {
    hexevo().args(["evolve", "--bogus"]).assert().code(2);
    hexevo().args(["decode"]).assert().code(2);
}

/// With no GPU adapter (no Vulkan driver reachable), `paper` prints one warning, exits 0
/// and writes everything but fig6.png and fig7.png (README: Contracts).
#[test]
fn paper_quick_without_a_gpu_adapter_warns_once_and_writes_the_rest() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("tiny.toml");
    std::fs::write(
        &cfg,
        "[paper_experiment.quick]\nenvironments = [\"central-mountain\", \"open\"]\nseeds = [1]\ngenerations = 3\npopulation = 16\ntrials = 5\n",
    )
    .unwrap();
    let out = tmp.path().join("paper");
    let run = hexevo()
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_ICD_FILENAMES", tmp.path().join("no-driver.json"))
        .args(["paper", "--quick", "--config"])
        .arg(&cfg)
        .arg("--out")
        .arg(&out)
        .assert()
        .success()
        .get_output()
        .clone();
    let err = String::from_utf8_lossy(&run.stderr);
    let warnings: Vec<&str> = err.lines().filter(|l| l.contains("warning")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(
        warnings[0].contains("no GPU adapter") && warnings[0].contains("mesa-vulkan-drivers"),
        "{err}"
    );
    assert!(!err.contains("error") && !err.contains("panicked"), "{err}");
    for f in [
        "curves.csv",
        "table.csv",
        "transfer.csv",
        "specialisation.csv",
        "claims.csv",
        "report.md",
        "curves.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    for f in ["fig6.png", "fig7.png"] {
        assert!(!out.join(f).exists(), "{f} written without a GPU");
    }
    let md = read(&out.join("report.md"));
    assert!(md.contains("(curves.png)") && !md.contains("fig6.png") && !md.contains("fig7.png"));
}

#[test]
fn paper_quick_writes_the_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    hexevo()
        .args(["paper", "--quick", "--out"])
        .arg(&out)
        .assert()
        .success()
        .stdout(predicate::str::contains("paper:"));
    for f in [
        "curves.csv",
        "table.csv",
        "transfer.csv",
        "specialisation.csv",
        "claims.csv",
        "report.md",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    for env in ["central-mountain", "random-two"] {
        for seed in [1, 2] {
            assert!(out
                .join("runs")
                .join(env)
                .join(format!("seed-{seed}"))
                .join("best.txt")
                .is_file());
        }
    }
    let table = read(&out.join("table.csv"));
    assert_eq!(table.lines().count(), 8);
    let spec = read(&out.join("specialisation.csv"));
    assert_eq!(spec.lines().nth(1).unwrap().split(',').count(), 8);
    // Claim 2 (random-two: at most 1 run converged; each of the six: at least 3) is judged
    // from the runs the table counts: its verdict and its numbers follow `converged`.
    let cols: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let ci = cols.iter().position(|c| *c == "converged").unwrap();
    let converged: Vec<(&str, u32)> = table
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[0], f[ci].parse().unwrap())
        })
        .collect();
    let r2 = converged.iter().find(|c| c.0 == "random-two").unwrap().1;
    let expect = r2 <= 1
        && converged
            .iter()
            .filter(|c| c.0 != "random-two")
            .all(|c| c.1 >= 3);
    let claims = read(&out.join("claims.csv"));
    let row = claims.lines().find(|l| l.starts_with("2,")).unwrap();
    let (_, agrees) = row.rsplit_once(',').unwrap();
    assert!(
        row.contains(&format!("random-two {r2} of 2")),
        "claim 2: {row}"
    );
    for (env, c) in &converged {
        if *env != "random-two" {
            assert!(
                row.contains(&format!("{env} {c}")),
                "claim 2 lists {env}: {row}"
            );
        }
    }
    assert_eq!(agrees == "true", expect, "claim 2: {row}");
    let md = read(&out.join("report.md"));
    assert!(md.contains("| central-mountain |") && md.contains("| random-two |"));
    let md_row = md.lines().find(|l| l.starts_with("| 2 |")).unwrap();
    assert!(
        md_row.ends_with(if agrees == "true" {
            "| yes |"
        } else {
            "| no |"
        }),
        "{md_row}"
    );
    assert_eq!(read(&out.join("claims.csv")).lines().count(), 7);
    fail_with(
        hexevo().args(["paper", "--quick", "--out"]).arg(&out),
        "not empty",
    );
}
