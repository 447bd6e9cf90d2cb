//! The Slurm executor on a real cluster: `hexevo sweep run --executor slurm` submits a job
//! array with `sbatch`, its tasks run on the cluster, and the results equal the local
//! executor's byte for byte; a cancelled task (`scancel`) is completed by re-submitting.
//!
//! Needs a reachable Slurm cluster whose nodes share this machine's filesystem. CI starts a
//! one-node cluster with `bash scripts/slurm-cluster.sh` (as root) before `cargo test`; this
//! test FAILS, never skips, when `sinfo` cannot reach one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command as StdCommand;
use std::time::{Duration, Instant};

use assert_cmd::Command;
use hexevo::experiment::slurm::wait_for_job;
use serde_json::Value;

mod common;
use common::cli::hexevo;

/// 2 cells x 2 environments x 2 seeds = 8 tasks of 10 generations, a small population.
const PLAN: &str = r#"
name = "slurm-test"
environments = ["central-mountain", "double-ridge"]
seeds = [1, 2]
generations = 10
population = 12
[grid]
"sensors.light_spread_deg" = [15.0, 30.0]
"#;
const TASKS: usize = 8;

/// How long an array may take on a 2-core CI machine before the test gives up.
const JOB_TIMEOUT: Duration = Duration::from_secs(600);

/// Panics (the test fails) unless `sinfo` reaches a cluster with a node that can run jobs.
fn require_cluster() {
    let hint = "start a one-node cluster with `bash scripts/slurm-cluster.sh` (as root) \
                before cargo test";
    let out = StdCommand::new("sinfo")
        .args(["-h", "-o", "%T"])
        .output()
        .unwrap_or_else(|e| panic!("no Slurm cluster: cannot run sinfo ({e}); {hint}"));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "no Slurm cluster: sinfo failed ({}); {hint}",
        String::from_utf8_lossy(&out.stderr).trim()
    );
    assert!(
        stdout
            .lines()
            .any(|s| matches!(s.trim(), "idle" | "mixed" | "allocated" | "completing")),
        "no Slurm node can run jobs (sinfo states: {:?}); {hint}",
        stdout.trim()
    );
}

/// Runs `hexevo sweep run PLAN --out DIR` with `args`, asserting success; returns stdout.
fn sweep_run(plan: &Path, dir: &Path, args: &[&str]) -> String {
    let out = hexevo()
        .args(["sweep", "run"])
        .arg(plan)
        .arg("--out")
        .arg(dir)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "sweep run {args:?} failed: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The job id in `sweep run --executor slurm`'s output: its first all-digit word.
fn job_id(stdout: &str) -> String {
    stdout
        .split_whitespace()
        .find(|w| w.bytes().all(|b| b.is_ascii_digit()))
        .map(str::to_string)
        .unwrap_or_else(|| panic!("no job id in sweep run's output: {stdout:?}"))
}

/// Each task's run folder, relative to the sweep folder, from `sweep.json`.
fn run_dirs(dir: &Path) -> Vec<String> {
    let dirs = run_dirs_any(dir);
    assert_eq!(dirs.len(), TASKS, "{dirs:?}");
    dirs
}

/// The files of a run that must not depend on the executor (the history too: issue 22).
const RESULT_FILES: [&str; 4] = [
    "generations.csv",
    "best.txt",
    "lineage.csv",
    "morphology.csv",
];

/// Every run's result files, keyed by run folder and file name.
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut m = BTreeMap::new();
    for run in run_dirs(dir) {
        for f in RESULT_FILES {
            let p = dir.join(&run).join(f);
            let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            m.insert(format!("{run}/{f}"), bytes);
        }
    }
    m
}

/// Each task's state from `hexevo sweep status DIR --json`, by index.
fn states(dir: &Path) -> Vec<String> {
    let out = hexevo()
        .args(["sweep", "status"])
        .arg(dir)
        .arg("--json")
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "sweep status --json is not JSON ({e}): {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let tasks = v["runs"]
        .as_array()
        .unwrap_or_else(|| panic!("sweep status --json has no `runs` list: {v}"));
    let mut s = vec![String::new(); TASKS];
    for t in tasks {
        s[t["index"].as_u64().unwrap() as usize] = t["state"].as_str().unwrap().to_string();
    }
    s
}

fn wait(id: &str) {
    wait_for_job(id, JOB_TIMEOUT).unwrap_or_else(|e| panic!("{e}"));
}

fn slurm(args: &[&str]) {
    let out = StdCommand::new(args[0]).args(&args[1..]).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The state Slurm reports for one array task (`PENDING`, `RUNNING`, ...), empty once gone.
fn task_state(id: &str, index: usize) -> String {
    let out = StdCommand::new("squeue")
        .args(["-h", "-o", "%T", "-j", &format!("{id}_{index}")])
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

fn modified(dir: &Path, runs: &[String]) -> BTreeMap<String, std::time::SystemTime> {
    let mut m = BTreeMap::new();
    for run in runs {
        for f in RESULT_FILES {
            let p = dir.join(run).join(f);
            m.insert(
                p.display().to_string(),
                p.metadata().unwrap().modified().unwrap(),
            );
        }
    }
    m
}

/// A folder under the system temporary folder (shared with the one-node cluster), absolute.
fn tempdir() -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix("hexevo-slurm")
        .tempdir()
        .unwrap()
}

#[test]
fn slurm_array_equals_local_sweep_and_resubmission_completes_a_cancelled_task() {
    require_cluster();
    let tmp = tempdir();
    let root: PathBuf = std::fs::canonicalize(tmp.path()).unwrap();
    let plan = root.join("plan.toml");
    std::fs::write(&plan, PLAN).unwrap();

    // The reference: the same plan on the local executor.
    let local = root.join("local");
    sweep_run(&plan, &local, &["--executor", "local"]);
    let want = results(&local);

    // 1. One submission runs every task on the cluster; results equal the local ones.
    let dir = root.join("slurm");
    let started = Instant::now();
    let out = sweep_run(&plan, &dir, &["--executor", "slurm", "--jobs", "2"]);
    let id = job_id(&out);
    let script = std::fs::read_to_string(dir.join("slurm/array.sbatch")).unwrap();
    assert!(
        script.contains(&format!("#SBATCH --array=0-{}%2\n", TASKS - 1)),
        "{script}"
    );
    wait(&id);
    eprintln!(
        "array {id}: {TASKS} tasks in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    let logs: Vec<_> = (0..TASKS)
        .map(|i| dir.join(format!("slurm/logs/task-{i}.job-{id}.out")))
        .collect();
    for l in &logs {
        assert!(l.is_file(), "no task log {}", l.display());
    }
    assert_eq!(
        states(&dir),
        vec!["done"; TASKS],
        "after job {id}; task logs: {logs:?}"
    );
    assert_eq!(
        results(&dir),
        want,
        "Slurm runs differ from the local executor's"
    );
    hexevo()
        .args(["sweep", "collect"])
        .arg(&dir)
        .assert()
        .success();
    hexevo()
        .args(["sweep", "collect"])
        .arg(&local)
        .assert()
        .success();
    assert_eq!(
        std::fs::read(dir.join("runs.csv")).unwrap(),
        std::fs::read(local.join("runs.csv")).unwrap(),
        "runs.csv differs between the Slurm and local sweeps"
    );

    // 2. A second sweep, held so one task can be cancelled before it runs; the others run.
    let dir2 = root.join("slurm2");
    let held = sweep_run(
        &plan,
        &dir2,
        &["--executor", "slurm", "--sbatch-arg=--hold"],
    );
    let id2 = job_id(&held);
    let cancelled = 1;
    slurm(&["scancel", &format!("{id2}_{cancelled}")]);
    let deadline = Instant::now() + Duration::from_secs(30);
    while !task_state(&id2, cancelled).is_empty() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(200));
    }
    slurm(&["scontrol", "release", &id2]);
    wait(&id2);
    let after_cancel = states(&dir2);
    assert_ne!(after_cancel[cancelled], "done", "{after_cancel:?}");
    let runs = run_dirs(&dir2);
    let finished: Vec<String> = (0..TASKS)
        .filter(|&i| i != cancelled)
        .map(|i| runs[i].clone())
        .collect();
    for (i, s) in after_cancel.iter().enumerate() {
        assert!(i == cancelled || s == "done", "task {i}: {after_cancel:?}");
    }
    let before = modified(&dir2, &finished);

    // Re-submitting (the same command, without the hold) completes the sweep; the runs that
    // had finished are left as they were.
    let again = sweep_run(&plan, &dir2, &["--executor", "slurm"]);
    let id3 = job_id(&again);
    assert_ne!(id3, id2);
    wait(&id3);
    assert_eq!(states(&dir2), vec!["done"; TASKS]);
    assert_eq!(
        results(&dir2),
        want,
        "re-submitted runs differ from the local executor's"
    );
    assert_eq!(
        modified(&dir2, &finished),
        before,
        "re-submission rewrote finished runs"
    );
}

/// Runs `hexevo sweep run` expecting failure with `code`; returns its one-line stderr.
fn sweep_run_fails(cmd: &mut Command, code: i32) -> String {
    let out = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "stderr: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one-line error expected: {err:?}"
    );
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn sbatch_refusing_the_array_is_one_line_naming_sbatch_and_its_reason() {
    require_cluster();
    let tmp = tempdir();
    let plan = tmp.path().join("plan.toml");
    std::fs::write(&plan, PLAN).unwrap();
    let err = sweep_run_fails(
        hexevo()
            .args(["sweep", "run"])
            .arg(&plan)
            .arg("--out")
            .arg(tmp.path().join("sw"))
            .args([
                "--executor",
                "slurm",
                "--sbatch-arg=--partition=no-such-partition",
            ]),
        1,
    );
    assert!(
        err.contains("sbatch refused") && err.contains("array.sbatch"),
        "{err}"
    );
    assert!(err.to_lowercase().contains("partition"), "{err}");
}

#[test]
fn dry_run_writes_the_script_without_slurm_and_a_missing_sbatch_is_named() {
    let tmp = tempdir();
    let root = std::fs::canonicalize(tmp.path()).unwrap();
    let plan = root.join("plan.toml");
    std::fs::write(&plan, PLAN).unwrap();
    // No Slurm command on PATH: a dry run needs none and submits nothing.
    let dir = root.join("dry");
    let out = hexevo()
        .env("PATH", "")
        .args(["sweep", "run"])
        .arg(&plan)
        .arg("--out")
        .arg(&dir)
        .args([
            "--executor",
            "slurm",
            "--dry-run",
            "--jobs",
            "3",
            "--sbatch-arg=--time=00:10:00",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let script = std::fs::read_to_string(dir.join("slurm/array.sbatch")).unwrap();
    let exe = std::fs::canonicalize(assert_cmd::cargo::cargo_bin("hexevo")).unwrap();
    for line in [
        format!("#SBATCH --array=0-{}%3", TASKS - 1),
        "#SBATCH --cpus-per-task=1".to_string(),
        format!(
            "#SBATCH --output={}/slurm/logs/task-%a.job-%A.out",
            dir.display()
        ),
        "#SBATCH --time=00:10:00".to_string(),
        format!(
            "exec '{}' sweep task '{}' --index \"$SLURM_ARRAY_TASK_ID\"",
            exe.display(),
            dir.display()
        ),
    ] {
        assert!(
            script.lines().any(|l| l == line),
            "no line {line:?} in:\n{script}"
        );
    }
    assert!(dir.join("slurm/logs").is_dir());
    assert!(std::fs::read_dir(dir.join("slurm/logs"))
        .unwrap()
        .next()
        .is_none());

    // Submitting without sbatch on PATH: one line naming sbatch and what to do.
    let err = sweep_run_fails(
        hexevo()
            .env("PATH", "")
            .args(["sweep", "run"])
            .arg(&plan)
            .arg("--out")
            .arg(&dir)
            .args(["--executor", "slurm"]),
        1,
    );
    assert!(
        err.contains("sbatch not found") && err.contains("scripts/slurm-cluster.sh"),
        "{err}"
    );
}

/// One run long enough to be caught mid-way: 1 cell x 1 environment x 1 seed.
const LONG_PLAN: &str = r#"
name = "slurm-preempt"
environments = ["double-ridge"]
seeds = [3]
generations = 200
population = 12
"#;
const LONG_GENERATIONS: u64 = 200;

/// The one run's (state, generations done) from `sweep status --json`.
fn run_progress(dir: &Path) -> (String, u64) {
    let out = hexevo()
        .args(["sweep", "status"])
        .arg(dir)
        .arg("--json")
        .output()
        .unwrap();
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = &v["runs"][0];
    (
        r["state"].as_str().unwrap().to_string(),
        r["generations_done"].as_u64().unwrap(),
    )
}

#[test]
fn a_task_cancelled_while_running_resumes_from_its_checkpoint_on_resubmission() {
    require_cluster();
    let tmp = tempdir();
    let root = std::fs::canonicalize(tmp.path()).unwrap();
    let plan = root.join("plan.toml");
    std::fs::write(&plan, LONG_PLAN).unwrap();
    let local = root.join("local");
    sweep_run(&plan, &local, &["--executor", "local"]);
    let runs = run_dirs_any(&local);
    assert_eq!(runs.len(), 1, "{runs:?}");
    let run = runs[0].clone();
    let want: Vec<Vec<u8>> = RESULT_FILES
        .iter()
        .map(|f| std::fs::read(local.join(&run).join(f)).unwrap())
        .collect();

    let dir = root.join("slurm");
    let id = job_id(&sweep_run(&plan, &dir, &["--executor", "slurm"]));
    // Cancel the task as a pre-emption would, once it has evaluated a few generations
    // (read from its generations.csv: cheaper than a status call, so the poll is quick).
    let csv = dir.join(&run).join("generations.csv");
    let deadline = Instant::now() + JOB_TIMEOUT;
    while std::fs::read_to_string(&csv).map_or(0, |t| t.lines().count()) < 3 {
        assert!(Instant::now() < deadline, "task {id}_0 never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    slurm(&["scancel", &id]);
    wait(&id);
    let (state, done) = run_progress(&dir);
    assert!(
        state == "partial" && done < LONG_GENERATIONS,
        "after scancel: {state}, {done} generations"
    );
    eprintln!("job {id} cancelled after {done} of {LONG_GENERATIONS} generations");

    // Re-submitting resumes the run from its checkpoint; it ends as an uninterrupted run.
    let id2 = job_id(&sweep_run(&plan, &dir, &["--executor", "slurm"]));
    wait(&id2);
    assert_eq!(run_progress(&dir), ("done".to_string(), LONG_GENERATIONS));
    for (f, want) in RESULT_FILES.iter().zip(&want) {
        let got = std::fs::read(dir.join(&run).join(f)).unwrap();
        assert!(
            &got == want,
            "{run}/{f} differs from the uninterrupted local run"
        );
    }
}

/// Each task's run folder from `sweep.json`, any number of tasks.
fn run_dirs_any(dir: &Path) -> Vec<String> {
    let list: Value =
        serde_json::from_slice(&std::fs::read(dir.join("sweep.json")).unwrap()).unwrap();
    list["tasks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["dir"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn study_on_slurm_equals_the_local_study() {
    require_cluster();
    let tmp = tempdir();
    let (slurm_dir, local_dir) = (tmp.path().join("slurm"), tmp.path().join("local"));
    // Study v1's plan (assets/studies/v1.toml) cut to 5 seeds and two choices.
    let plan = tmp.path().join("v1-small.toml");
    std::fs::write(
        &plan,
        "name = \"v1-small\"\ndesign = \"v1\"\nbase = \"original\"\nseeds = 5\n\
         fresh_from = 101\nexperiments = 2000\ngrid_choices = 2\ncandidates = 1\n\
         [choices]\ngait_step = [3]\ngoal_radius = [10]\n",
    )
    .unwrap();
    for (dir, exec) in [(&slurm_dir, "slurm"), (&local_dir, "local")] {
        let o = hexevo()
            .arg("study")
            .arg(&plan)
            .arg("--quick")
            .args(["--executor", exec, "--out"])
            .arg(dir)
            .timeout(JOB_TIMEOUT * 2)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "study --executor {exec}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        if exec == "slurm" {
            let out = String::from_utf8_lossy(&o.stdout);
            assert!(out.contains("submitted job array"), "{out}");
        }
    }
    for f in [
        "claims.csv",
        "quantities.csv",
        "sensitivity.csv",
        "calibrated.toml",
    ] {
        assert_eq!(
            std::fs::read(slurm_dir.join(f)).unwrap(),
            std::fs::read(local_dir.join(f)).unwrap(),
            "{f}: Slurm and local studies differ"
        );
    }
}

/// Two submissions of one sweep's array at once (as a user resubmitting while the first
/// still runs): each task writes its run only under the run's lock, so the runs equal the
/// single array's. One run is held by this test, as an earlier task still running would
/// hold it, so that both arrays certainly meet a held run: both skip it and say so. Once it
/// is released the array completes it, and a finished sweep submits nothing.
#[test]
fn an_array_submitted_twice_at_once_gives_the_single_arrays_results() {
    require_cluster();
    let tmp = tempdir();
    let root = std::fs::canonicalize(tmp.path()).unwrap();
    let plan = root.join("plan.toml");
    std::fs::write(&plan, PLAN).unwrap();
    let local = root.join("local");
    sweep_run(&plan, &local, &["--executor", "local"]);
    let want = results(&local);

    let dir = root.join("twice");
    sweep_run(&plan, &dir, &["--executor", "slurm", "--dry-run"]);
    let runs = run_dirs(&dir);
    let held = 5;
    let held_dir = dir.join(&runs[held]);
    std::fs::create_dir_all(&held_dir).unwrap();
    let lock = hexevo::experiment::lock::RunLock::acquire(&held_dir).unwrap();
    // Both arrays queued on hold, then released together: their tasks run side by side.
    let hold = ["--executor", "slurm", "--sbatch-arg=--hold"];
    let a = job_id(&sweep_run(&plan, &dir, &hold));
    let b = job_id(&sweep_run(&plan, &dir, &hold));
    slurm(&["scontrol", "release", &a]);
    slurm(&["scontrol", "release", &b]);
    wait(&a);
    wait(&b);
    for id in [&a, &b] {
        let log = dir.join(format!("slurm/logs/task-{held}.job-{id}.out"));
        let text = std::fs::read_to_string(&log).unwrap();
        assert!(
            text.contains("skipped, running elsewhere")
                && text.contains(&format!("(pid {})", std::process::id())),
            "{}: {text}",
            log.display()
        );
    }
    let st = states(&dir);
    for (i, s) in st.iter().enumerate() {
        let want_state = if i == held { "not_started" } else { "done" };
        assert_eq!(s, want_state, "task {i}: {st:?}");
    }
    let others: Vec<String> = (0..TASKS)
        .filter(|&i| i != held)
        .map(|i| runs[i].clone())
        .collect();
    for run in &others {
        for f in RESULT_FILES {
            let k = format!("{run}/{f}");
            assert!(
                std::fs::read(dir.join(run).join(f)).ok().as_ref() == want.get(&k),
                "{k} differs from the local sweep's"
            );
        }
    }
    let before = modified(&dir, &others);
    drop(lock);

    // Released: the array completes the run; the results are the single array's.
    let c = job_id(&sweep_run(&plan, &dir, &["--executor", "slurm"]));
    wait(&c);
    assert_eq!(states(&dir), vec!["done"; TASKS]);
    assert_eq!(
        results(&dir),
        want,
        "two arrays at once differ from the local sweep"
    );
    assert_eq!(modified(&dir, &others), before, "finished runs rewritten");
    // Everything done: nothing is submitted.
    let out = sweep_run(&plan, &dir, &["--executor", "slurm"]);
    assert!(
        !out.contains("submitted") && out.contains("all 8 runs done"),
        "{out}"
    );
}
