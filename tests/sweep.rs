//! `hexevo sweep`: plans, the local executor, resume after SIGKILL, status and collect, all
//! through the binary.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use assert_cmd::Command;
use serde_json::Value;

mod common;
use common::cli::hexevo;

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn json(out: &[u8]) -> Value {
    serde_json::from_slice(out)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(out)))
}

/// 2 cells x 2 environments x 2 seeds.
fn plan(dir: &Path, generations: u32, population: usize) -> PathBuf {
    let p = dir.join("plan.toml");
    std::fs::write(
        &p,
        format!(
            "name = \"t\"\nenvironments = [\"central-mountain\", \"double-ridge\"]\nseeds = \"1..2\"\n\
             generations = {generations}\npopulation = {population}\n\
             [grid]\n\"sensors.light_spread_deg\" = [15.0, 45.0]\n"
        ),
    )
    .unwrap();
    p
}

fn tasks(dir: &Path) -> Vec<Value> {
    json(read(&dir.join("sweep.json")).as_bytes())["tasks"]
        .as_array()
        .unwrap()
        .clone()
}

/// The files of every run folder of a sweep, by relative path.
fn run_files(dir: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for t in tasks(dir) {
        let rel = t["dir"].as_str().unwrap();
        for f in [
            "config.toml",
            "environment.toml",
            "generations.csv",
            "lineage.csv",
            "morphology.csv",
            "checkpoint.json",
            "best.txt",
            "best.json",
        ] {
            out.push((format!("{rel}/{f}"), read(&dir.join(rel).join(f))));
        }
    }
    out
}

fn one_line_exit_2(cmd: &mut Command, needle: &str) -> String {
    let out = cmd.assert().code(2).get_output().clone();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(err.contains(needle), "{err:?} does not mention {needle:?}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one line expected: {err:?}"
    );
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn local_sweep_equals_evolve_with_each_cells_config_for_any_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let p = plan(tmp.path(), 10, 16);
    let a = tmp.path().join("a");
    hexevo()
        .args(["sweep", "run"])
        .arg(&p)
        .arg("--out")
        .arg(&a)
        .args(["--jobs", "2"])
        .assert()
        .success();
    let ts = tasks(&a);
    assert_eq!(ts.len(), 8);
    assert_eq!(read(&a.join("plan.toml")), read(&p));
    let cells: Vec<&str> = ts.iter().map(|t| t["cell"].as_str().unwrap()).collect();
    assert!(cells.contains(&"light_spread_deg=15") && cells.contains(&"light_spread_deg=45"));
    for (i, t) in ts.iter().enumerate() {
        let cell = t["cell"].as_str().unwrap();
        let env = t["env"].as_str().unwrap();
        let seed = t["seed"].as_u64().unwrap().to_string();
        let ev = tmp.path().join(format!("evolve-{i}"));
        hexevo()
            .arg("evolve")
            .arg("--config")
            .arg(a.join("cells").join(cell).join("config.toml"))
            .args(["--env", env, "--seed", &seed, "--out"])
            .arg(&ev)
            .assert()
            .success();
        let run = a.join(t["dir"].as_str().unwrap());
        assert_eq!(
            run,
            a.join("cells")
                .join(cell)
                .join(env)
                .join(format!("seed-{seed}"))
        );
        let csv = read(&run.join("generations.csv"));
        assert_eq!(csv.lines().count(), 11, "header + generations 0..9");
        assert_eq!(csv, read(&ev.join("generations.csv")), "{}", run.display());
        assert_eq!(read(&run.join("best.txt")), read(&ev.join("best.txt")));
        for f in ["lineage.csv", "morphology.csv"] {
            assert_eq!(
                read(&run.join(f)),
                read(&ev.join(f)),
                "{f}: sweep against evolve"
            );
        }
    }
    // The cells differ, so their runs do too.
    let csv = |k: usize| {
        read(
            &a.join(ts[k]["dir"].as_str().unwrap())
                .join("generations.csv"),
        )
    };
    assert_ne!(csv(0), csv(4));
    // One job, two threads per run: the same files (the executor and order change nothing).
    let b = tmp.path().join("b");
    hexevo()
        .args(["sweep", "run"])
        .arg(&p)
        .arg("--out")
        .arg(&b)
        .args(["--jobs", "1", "--threads", "2"])
        .assert()
        .success();
    assert_eq!(run_files(&a), run_files(&b));
    // Every task again through `sweep task`, in reverse order: all skipped, nothing changes.
    for i in (0..8).rev() {
        hexevo()
            .args(["sweep", "task"])
            .arg(&b)
            .args(["--index", &i.to_string()])
            .assert()
            .success()
            .stdout(predicates::str::contains("already done"));
    }
    assert_eq!(run_files(&a), run_files(&b));
    one_line_exit_2(
        hexevo()
            .args(["sweep", "task"])
            .arg(&b)
            .args(["--index", "8"]),
        "--index 8",
    );
}

#[test]
fn a_sigkilled_sweep_resumes_to_identical_files() {
    let tmp = tempfile::tempdir().unwrap();
    let p = plan(tmp.path(), 60, 96);
    let reference = tmp.path().join("ref");
    hexevo()
        .args(["sweep", "run"])
        .arg(&p)
        .arg("--out")
        .arg(&reference)
        .assert()
        .success();
    let dir = tmp.path().join("killed");
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("hexevo"))
        .args(["sweep", "run"])
        .arg(&p)
        .arg("--out")
        .arg(&dir)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Kill it as soon as some run is checkpointed past generation 5.
    let t0 = Instant::now();
    let first = dir.join("cells/light_spread_deg=15/central-mountain/seed-1/checkpoint.json");
    loop {
        if let Ok(t) = std::fs::read_to_string(&first) {
            let v: Result<Value, _> = serde_json::from_str(&t);
            if v.is_ok_and(|v| v["generation"].as_u64().unwrap_or(0) >= 5) {
                break;
            }
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no checkpoint appeared"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let st = json(
        &hexevo()
            .args(["sweep", "status", "--json"])
            .arg(&dir)
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    let n = |k: &str| st[k].as_u64().unwrap();
    assert_eq!(n("tasks"), 8);
    assert_eq!(n("done") + n("partial") + n("not_started") + n("failed"), 8);
    assert!(n("done") < 8 && n("partial") >= 1, "killed too late: {st}");
    assert_eq!(n("failed"), 0);
    let runs = st["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 8);
    assert!(runs
        .iter()
        .any(|r| r["state"] == "partial" && r["generations_done"].as_u64().unwrap() >= 6));
    // The same command again completes the sweep with the uninterrupted sweep's files.
    hexevo()
        .args(["sweep", "run"])
        .arg(&p)
        .arg("--out")
        .arg(&dir)
        .assert()
        .success();
    assert_eq!(run_files(&dir), run_files(&reference));
    let st = json(
        &hexevo()
            .args(["sweep", "status", "--json"])
            .arg(&dir)
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(
        (st["done"].as_u64(), st["partial"].as_u64()),
        (Some(8), Some(0))
    );
    // Another plan on this folder: one line, exit 2, nothing changed.
    let other = tmp.path().join("other.toml");
    std::fs::write(
        &other,
        read(&p).replace("seeds = \"1..2\"", "seeds = [1, 3]"),
    )
    .unwrap();
    let before = run_files(&dir);
    one_line_exit_2(
        hexevo()
            .args(["sweep", "run"])
            .arg(&other)
            .arg("--out")
            .arg(&dir),
        "another plan",
    );
    assert_eq!(run_files(&dir), before);
}

#[test]
fn malformed_plans_exit_2_with_one_line_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let head = "environments = [\"open\"]\nseeds = [1, 2]\ngenerations = 2\n";
    let cases: Vec<(String, &str)> = vec![
        (
            format!("{head}[grid]\n\"sensors.light_spread\" = [15.0]\n"),
            "[grid]: unknown key `sensors.light_spread`",
        ),
        (
            format!("{head}[grid]\n\"sensors.light_spread_deg\" = [\"wide\"]\n"),
            "`sensors.light_spread_deg` is a string, expected a number",
        ),
        (
            format!("{head}[grid]\n\"sensors.light_spread_deg\" = [200.0]\n"),
            "sensors.light_spread_deg = 200: expected 0 < spread < 180",
        ),
        (format!("{head}[grid]\n"), "[grid] is empty"),
        (
            format!("{head}[grid]\n\"ga.population\" = []\n"),
            "expected at least one value",
        ),
        (
            "environments = [\"open\"]\nseeds = \"5..1\"\n".into(),
            "`seeds` = \"5..1\": the range is empty",
        ),
        (
            "environments = [\"open\"]\nseeds = \"one..two\"\n".into(),
            "`seeds` = \"one..two\"",
        ),
        (
            format!(
                "environments = [\"open\", \"double-ridge\"]\nseeds = \"1..500\"\n[grid]\n\"sensors.light_spread_deg\" = [{}]\n",
                (1..=100).map(|i| format!("{i}.0")).collect::<Vec<_>>().join(", ")
            ),
            "100000 tasks (100 cells x 2 environments x 500 seeds), expected fewer than 100000",
        ),
        (format!("{head}colour = \"red\"\n"), "unknown key `colour`"),
        (
            "environments = [\"open\"]\nseeds = [1]\ngenerations = \"many\"\n".into(),
            "`generations` is a string, expected an integer",
        ),
        (
            "environments = [\"nowhere\"]\nseeds = [1]\n".into(),
            "unknown environment \"nowhere\"",
        ),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let p = tmp.path().join(format!("plan-{i}.toml"));
        std::fs::write(&p, text).unwrap();
        let out = tmp.path().join(format!("out-{i}"));
        let err = one_line_exit_2(
            hexevo()
                .args(["sweep", "run"])
                .arg(&p)
                .arg("--out")
                .arg(&out),
            needle,
        );
        assert!(
            err.contains(&p.display().to_string()),
            "names the file: {err}"
        );
        assert!(!out.exists(), "case {i} wrote {}", out.display());
    }
}

#[test]
fn collect_names_missing_truncated_and_foreign_runs_and_status_counts_failures() {
    let tmp = tempfile::tempdir().unwrap();
    let p = plan(tmp.path(), 6, 12);
    let dir = tmp.path().join("s");
    hexevo()
        .args(["sweep", "run"])
        .arg(&p)
        .arg("--out")
        .arg(&dir)
        .assert()
        .success();
    let ok = hexevo()
        .args(["sweep", "collect"])
        .arg(&dir)
        .assert()
        .success()
        .get_output()
        .clone();
    assert!(String::from_utf8_lossy(&ok.stderr).is_empty());
    let runs = read(&dir.join("runs.csv"));
    let header = runs.lines().next().unwrap();
    assert_eq!(
        header,
        "cell,sensors.light_spread_deg,env,seed,final_best,generations,converged,fresh_success_rate,sensors_on,rules_used,ir_step_fraction,run_dir"
    );
    assert_eq!(runs.lines().count(), 9);
    let first = runs.lines().nth(1).unwrap();
    assert!(
        first.starts_with("light_spread_deg=15,15,central-mountain,1,"),
        "{first}"
    );
    let curves = read(&dir.join("curves.csv"));
    // 2 cells x 2 environments x 6 generations.
    assert_eq!(curves.lines().count(), 1 + 24);
    for l in curves.lines().skip(1) {
        let f: Vec<f64> = l.split(',').skip(3).map(|v| v.parse().unwrap()).collect();
        assert_eq!(f[0], 2.0, "two seeds per row: {l}");
        assert!(
            f[2] <= f[1] && f[1] <= f[3] && f[5] <= f[4] && f[4] <= f[6],
            "{l}"
        );
    }
    let md = read(&dir.join("summary.md"));
    assert!(
        md.contains("| light_spread_deg=45 | double-ridge | 2 |"),
        "{md}"
    );
    for cell in ["light_spread_deg-15", "light_spread_deg-45", "cells"] {
        assert!(md.contains(&format!("(figures/{cell}.png)")), "{md}");
        let png = std::fs::read(dir.join("figures").join(format!("{cell}.png"))).unwrap();
        assert!(png.starts_with(b"\x89PNG"));
    }
    // The figures as drawn (issue 21 item 22), kept for a look.
    for f in ["light_spread_deg-15.png", "cells.png"] {
        std::fs::copy(
            dir.join("figures").join(f),
            std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("sweep-{f}")),
        )
        .unwrap();
    }

    let ts = tasks(&dir);
    let run = |k: usize| dir.join(ts[k]["dir"].as_str().unwrap());
    std::fs::remove_dir_all(run(1)).unwrap();
    let csv = read(&run(2).join("generations.csv"));
    std::fs::write(run(2).join("generations.csv"), &csv[..csv.len() * 2 / 3]).unwrap();
    let cfg = read(&run(3).join("config.toml"));
    std::fs::write(
        run(3).join("config.toml"),
        cfg.replace("light_spread_deg = 15.0", "light_spread_deg = 20.0"),
    )
    .unwrap();
    let out = hexevo()
        .args(["sweep", "collect"])
        .arg(&dir)
        .assert()
        .success()
        .get_output()
        .clone();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(err.lines().count(), 3, "{err}");
    for (k, why) in [(1, "missing"), (2, "truncated"), (3, "another plan")] {
        let line = err
            .lines()
            .find(|l| l.contains(&run(k).display().to_string()))
            .unwrap_or_else(|| panic!("{} not named: {err}", run(k).display()));
        assert!(line.contains(why), "{line}");
    }
    assert!(!err.contains("panicked"));
    assert_eq!(read(&dir.join("runs.csv")).lines().count(), 1 + 5);
    assert!(read(&dir.join("summary.md")).contains("## Not collected"));

    // A run whose checkpoint is garbage is damaged, as is the truncated one; the foreign
    // run is a failure (never overwritten); status shows each with its line.
    let ck = run(4).join("checkpoint.json");
    std::fs::write(&ck, "garbage").unwrap();
    std::fs::remove_file(run(4).join("best.txt")).unwrap();
    let status = || {
        json(
            &hexevo()
                .args(["sweep", "status", "--json"])
                .arg(&dir)
                .assert()
                .success()
                .get_output()
                .stdout,
        )
    };
    let st = status();
    let counts =
        |st: &Value| ["done", "not_started", "damaged", "failed"].map(|k| st[k].as_u64().unwrap());
    assert_eq!(counts(&st), [4, 1, 2, 1], "{st}");
    assert_eq!(st["runs"][4]["state"], "damaged");
    assert!(st["runs"][4]["error"]
        .as_str()
        .unwrap()
        .contains("checkpoint.json"));
    assert_eq!(st["runs"][3]["state"], "failed");
    assert!(st["runs"][3]["error"]
        .as_str()
        .unwrap()
        .contains("another plan"));
    let text = hexevo()
        .args(["sweep", "status"])
        .arg(&dir)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8_lossy(&text).to_string();
    assert!(
        text.starts_with(
            "sweep \"t\": 8 runs: 4 done, 0 partial, 1 not started, 2 damaged, 1 failed"
        ),
        "{text}"
    );
    assert!(text.contains("damaged  task 4:"), "{text}");
    assert!(text.contains("failed   task 3:"), "{text}");
    // A task redoes the damaged run; the foreign one it refuses (exit 2), untouched.
    let e = hexevo()
        .args(["sweep", "task"])
        .arg(&dir)
        .args(["--index", "4"])
        .assert()
        .success()
        .get_output()
        .clone();
    let e = String::from_utf8_lossy(&e.stderr).to_string();
    assert!(
        e.contains("was damaged, redone from scratch") && e.contains("checkpoint.json"),
        "{e}"
    );
    let foreign = read(&run(3).join("config.toml"));
    one_line_exit_2(
        hexevo()
            .args(["sweep", "task"])
            .arg(&dir)
            .args(["--index", "3"]),
        "another plan",
    );
    assert_eq!(read(&run(3).join("config.toml")), foreign);
    assert_eq!(counts(&status()), [5, 1, 1, 1]);
    one_line_exit_2(
        hexevo().args(["sweep", "status"]).arg(tmp.path()),
        "not a sweep folder",
    );
}

#[test]
fn paper_collect_rewrites_the_same_report_and_a_finished_folder_is_not_rerun() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    hexevo()
        .args(["paper", "--quick", "--jobs", "2", "--out"])
        .arg(&out)
        .assert()
        .success();
    let st = json(
        &hexevo()
            .args(["sweep", "status", "--json"])
            .arg(&out)
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(st["done"].as_u64(), Some(14));
    let files = [
        "curves.csv",
        "table.csv",
        "transfer.csv",
        "specialisation.csv",
        "claims.csv",
    ];
    let before: Vec<String> = files.iter().map(|f| read(&out.join(f))).collect();
    hexevo()
        .args(["paper", "--quick", "--collect"])
        .arg(&out)
        .assert()
        .success();
    let after: Vec<String> = files.iter().map(|f| read(&out.join(f))).collect();
    assert_eq!(before, after);
    one_line_exit_2(
        hexevo().args(["paper", "--collect"]).arg(&out),
        "another plan",
    );
    one_line_exit_2(
        hexevo().args(["paper", "--quick", "--out"]).arg(&out),
        "not empty",
    );
}
