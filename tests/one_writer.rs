//! One writer per run folder (issue 23), with real processes: a second `evolve --resume` is
//! refused while the first writes, a killed writer leaves no stale lock, two `sweep run`s on
//! one folder write each run once, and a damaged folder is refused by readers and redone by
//! `sweep run`.
//!
//! The overlaps are made, not hoped for: the test waits until a writer has taken its lock
//! (the lock file names its pid) and then stops it with SIGSTOP, so the second process
//! certainly starts while the first holds the lock; SIGCONT lets the first go on.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command as StdCommand, Stdio};
use std::time::{Duration, Instant};

use hexevo::experiment::lock::{RunLock, LOCK_FILE};
use serde_json::Value;

mod common;
use common::cli::hexevo;

const SMALL: &str = "tests/fixtures/small.toml";

fn spawn(args: &[&str], dir: &Path) -> Child {
    StdCommand::new(assert_cmd::cargo::cargo_bin("hexevo"))
        .args(args)
        .arg(dir)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn signal(child: &Child, sig: &str) {
    let ok = StdCommand::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success(), "kill {sig}");
}

/// The pid a lock file names (empty while nobody holds it).
fn holder(lock_file: &Path) -> Option<u32> {
    std::fs::read_to_string(lock_file)
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Waits until `child` holds the lock of `dir`, then stops it (SIGSTOP) holding it.
fn stop_holding(child: &Child, dir: &Path) {
    let t0 = Instant::now();
    while holder(&dir.join(LOCK_FILE)) != Some(child.id()) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "{} never took the lock of {}",
            child.id(),
            dir.display()
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    signal(child, "-STOP");
}

/// `hexevo evolve` of the small config in double-ridge, seed 3, into `dir`.
fn evolve(dir: &Path, generations: u32) {
    hexevo()
        .args(["evolve", "--env", "double-ridge", "--config", SMALL])
        .args(["--seed", "3", "--generations", &generations.to_string()])
        .arg("--out")
        .arg(dir)
        .assert()
        .success();
}

/// Every file of a run folder but the lock file, by name.
fn files(dir: &Path) -> BTreeMap<String, String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_name() != LOCK_FILE)
        .map(|e| (e.file_name().into_string().unwrap(), read(&e.path())))
        .collect()
}

fn exit_2_one_line(out: &std::process::Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err:?}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn a_second_resume_is_refused_while_the_first_writes_and_the_first_ends_as_an_uninterrupted_run() {
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    evolve(&full, 60);
    let r = tmp.path().join("r");
    evolve(&r, 10);

    let mut first = spawn(&["evolve", "--generations", "60", "--resume"], &r);
    stop_holding(&first, &r);
    let out = hexevo()
        .args(["evolve", "--generations", "60", "--resume"])
        .arg(&r)
        .output()
        .unwrap();
    let err = exit_2_one_line(&out);
    assert_eq!(
        err.trim_end(),
        format!(
            "error: {} is being written by another hexevo process (pid {}); wait for it or stop it",
            r.display(),
            first.id()
        )
    );
    // The studio's Continue/Extend opens a run the same way (the worker's open_or_create),
    // and so does a sweep task: neither gets in.
    signal(&first, "-CONT");
    let status = first.wait().unwrap();
    assert!(status.success(), "the first resume failed");
    assert_eq!(files(&r), files(&full), "the resumed run differs");
    assert_eq!(read(&r.join(LOCK_FILE)), "", "a released lock names nobody");
}

#[test]
fn a_writer_killed_with_sigkill_leaves_no_lock_and_a_resume_right_after_succeeds() {
    let tmp = tempfile::tempdir().unwrap();
    let full = tmp.path().join("full");
    evolve(&full, 40);
    let r = tmp.path().join("r");
    evolve(&r, 5);
    let mut writer = spawn(&["evolve", "--generations", "40", "--resume"], &r);
    stop_holding(&writer, &r);
    // Killed while it holds the lock (stopped, then SIGKILL: it never runs again).
    writer.kill().unwrap();
    writer.wait().unwrap();
    assert_eq!(holder(&r.join(LOCK_FILE)), Some(writer.id()), "stale pid");
    hexevo()
        .args(["evolve", "--generations", "40", "--resume"])
        .arg(&r)
        .assert()
        .success();
    assert_eq!(files(&r), files(&full));
}

#[test]
fn a_run_folder_with_a_duplicated_or_missing_row_is_refused_naming_the_line() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    evolve(&run, 8);
    let csv = read(&run.join("generations.csv"));
    let lines: Vec<&str> = csv.lines().collect();
    let with = |rows: Vec<&str>| rows.iter().map(|l| format!("{l}\n")).collect::<String>();
    // Line 6 is generation 4; duplicated, line 7 repeats it; removed, line 6 is generation 5.
    let mut dup = lines.clone();
    dup.insert(6, lines[5]);
    let mut gap = lines.clone();
    gap.remove(5);
    // A row past the last generation (a second writer's) and a deleted checkpoint.
    let mut extra = lines.clone();
    let gen8 = format!("8{}", &lines[8][1..]);
    extra.push(&gen8);
    let csv_path = run.join("generations.csv");
    let at = |line: usize| format!("{}:{line}: ", csv_path.display());
    let cases: [(&str, String, String, &str); 4] = [
        (
            "duplicated",
            with(dup),
            at(7),
            "generation 4, expected generation 5",
        ),
        (
            "missing",
            with(gap),
            at(6),
            "generation 5, expected generation 4",
        ),
        (
            "beyond the end",
            with(extra),
            at(10),
            "a row of generation 8, but",
        ),
        ("no checkpoint", csv.clone(), at(3), "there is no"),
    ];
    for (what, text, line, says) in cases {
        std::fs::write(&csv_path, &text).unwrap();
        let ck = run.join("checkpoint.json");
        let saved = read(&ck);
        if what == "no checkpoint" {
            std::fs::remove_file(&ck).unwrap();
        }
        for cmd in [
            vec!["evolve", "--generations", "9", "--resume"],
            vec!["evaluate", "--trials", "2", "--run"],
        ] {
            let out = hexevo().args(&cmd).arg(&run).output().unwrap();
            let err = exit_2_one_line(&out);
            assert!(
                err.contains(&line) && err.contains(says),
                "{what}, {cmd:?}: {err}"
            );
        }
        assert_eq!(read(&csv_path), text, "{what}: a refused resume wrote");
        std::fs::write(&ck, saved).unwrap();
    }
    // Restored, it reads again.
    std::fs::write(&csv_path, &csv).unwrap();
    hexevo()
        .args(["evaluate", "--trials", "2", "--run"])
        .arg(&run)
        .assert()
        .success();
}

/// 2 environments x 3 seeds of the small population.
fn plan(dir: &Path) -> PathBuf {
    let p = dir.join("plan.toml");
    std::fs::write(
        &p,
        "name = \"w\"\nenvironments = [\"central-mountain\", \"double-ridge\"]\nseeds = \"1..3\"\n\
         generations = 12\npopulation = 12\n",
    )
    .unwrap();
    p
}

fn run_dirs(dir: &Path) -> Vec<String> {
    let list: Value = serde_json::from_str(&read(&dir.join("sweep.json"))).unwrap();
    list["tasks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["dir"].as_str().unwrap().to_string())
        .collect()
}

/// Every run's files, by run folder and name.
fn sweep_files(dir: &Path) -> BTreeMap<String, BTreeMap<String, String>> {
    run_dirs(dir)
        .into_iter()
        .map(|r| (r.clone(), files(&dir.join(&r))))
        .collect()
}

fn status(dir: &Path) -> Value {
    let out = hexevo()
        .args(["sweep", "status", "--json"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The run folders a `sweep run`'s progress lines say it evolved ("...: final best").
fn evolved(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter_map(|l| l.split_once(" runs done: ")?.1.split_once(": final best"))
        .map(|(dir, _)| dir.to_string())
        .collect()
}

#[test]
fn two_sweep_runs_on_one_folder_write_each_run_once_and_equal_a_single_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let p = plan(tmp.path());
    let single = tmp.path().join("single");
    hexevo()
        .args(["sweep", "run"])
        .arg(&p)
        .arg("--out")
        .arg(&single)
        .assert()
        .success();
    let want = sweep_files(&single);

    let dir = tmp.path().join("twice");
    let p1_args = ["sweep", "run", p.to_str().unwrap(), "--jobs", "1", "--out"];
    let first = spawn(&p1_args, &dir);
    // Stop the first while it holds a run (it may be between two runs: then let it go on a
    // moment and look again).
    let t0 = Instant::now();
    let held = loop {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the first never held a run"
        );
        std::thread::sleep(Duration::from_millis(3));
        if !dir.join("sweep.json").is_file() {
            continue;
        }
        signal(&first, "-STOP");
        let held: Vec<String> = run_dirs(&dir)
            .into_iter()
            .filter(|r| holder(&dir.join(r).join(LOCK_FILE)) == Some(first.id()))
            .collect();
        if held.len() == 1 {
            break held[0].clone();
        }
        signal(&first, "-CONT");
    };
    let second = hexevo()
        .args(["sweep", "run"])
        .arg(&p)
        .args(["--jobs", "2", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let err2 = exit_2_one_line_last(&second);
    let last = err2.lines().last().unwrap();
    assert!(
        last.contains("5 of 6 runs done, 1 running elsewhere") && last.contains(&held),
        "the second's summary: {last}"
    );
    assert!(
        err2.lines().any(
            |l| l.contains(&format!("{held}: skipped, running elsewhere ("))
                && l.contains(&format!("(pid {})", first.id()))
        ),
        "{err2}"
    );
    let st = status(&dir);
    assert_eq!(st["done"], 5, "{st}");
    signal(&first, "-CONT");
    let out1 = first.wait_with_output().unwrap();
    let err1 = String::from_utf8_lossy(&out1.stderr).into_owned();
    assert!(out1.status.success(), "{err1}");
    assert!(
        String::from_utf8_lossy(&out1.stdout).contains("all 6 runs done"),
        "{err1}"
    );
    // Each run was evolved by exactly one of the two.
    let (mut a, mut b) = (evolved(&err1), evolved(&err2));
    assert!(a.contains(&held) && !b.contains(&held), "{err1}\n{err2}");
    a.append(&mut b);
    a.sort();
    let mut all = run_dirs(&dir);
    all.sort();
    assert_eq!(a, all, "each run evolved once:\n{err1}\n{err2}");
    assert_eq!(
        sweep_files(&dir),
        want,
        "runs differ from the single sweep's"
    );
    assert_eq!(status(&dir)["done"], 6);
}

/// The last stderr line is the exit-2 summary; the earlier ones are progress.
fn exit_2_one_line_last(out: &std::process::Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.lines().last().unwrap().starts_with("error: "), "{err}");
    err
}

#[test]
fn a_run_held_by_another_process_is_skipped_and_a_damaged_run_is_redone() {
    let tmp = tempfile::tempdir().unwrap();
    let p = plan(tmp.path());
    let dir = tmp.path().join("s");
    let sweep = || {
        hexevo()
            .args(["sweep", "run"])
            .arg(&p)
            .args(["--jobs", "2", "--out"])
            .arg(&dir)
            .output()
            .unwrap()
    };
    assert!(sweep().status.success());
    let want = sweep_files(&dir);
    let runs = run_dirs(&dir);

    // Damage three runs: a duplicated row, a deleted checkpoint, a truncated file.
    let csv = |k: usize| dir.join(&runs[k]).join("generations.csv");
    let text = read(&csv(0));
    let mut lines: Vec<&str> = text.lines().collect();
    lines.insert(4, lines[4]);
    std::fs::write(csv(0), lines.join("\n") + "\n").unwrap();
    std::fs::remove_file(dir.join(&runs[1]).join("checkpoint.json")).unwrap();
    let t2 = read(&csv(2));
    std::fs::write(csv(2), &t2[..t2.len() / 2]).unwrap();
    // And hold a fourth, as another hexevo process starting it afresh would (its folder
    // empty but for the lock file).
    let held = dir.join(&runs[3]);
    std::fs::remove_dir_all(&held).unwrap();
    std::fs::create_dir(&held).unwrap();
    let lock = RunLock::acquire(&held).unwrap();

    let st = status(&dir);
    assert_eq!(
        (
            st["done"].as_u64(),
            st["damaged"].as_u64(),
            st["not_started"].as_u64()
        ),
        (Some(2), Some(3), Some(1)),
        "{st}"
    );
    for (k, says) in [
        (0, "expected generation 4"),
        (1, "there is no"),
        (2, "truncated"),
    ] {
        let r = &st["runs"][k];
        assert_eq!(r["state"], "damaged", "{r}");
        assert!(r["error"].as_str().unwrap().contains(says), "{r}");
    }
    // collect names them damaged and reads only the rest.
    let out = hexevo()
        .args(["sweep", "collect"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    for run in &runs[..3] {
        let name = dir.join(run).display().to_string();
        assert!(
            err.lines()
                .any(|l| l.contains(&name) && l.contains(": damaged: ")),
            "{err}"
        );
    }
    assert_eq!(read(&dir.join("runs.csv")).lines().count(), 1 + 2);

    // sweep run redoes the damaged runs, skips the held one and says so (exit 2).
    let out = sweep();
    let err = exit_2_one_line_last(&out);
    assert!(
        err.contains(&format!(
            "{}: skipped, running elsewhere ({} is being written by another hexevo process (pid {})",
            runs[3],
            dir.join(&runs[3]).display(),
            std::process::id()
        )),
        "{err}"
    );
    assert!(
        err.lines()
            .last()
            .unwrap()
            .contains("5 of 6 runs done, 1 running elsewhere"),
        "{err}"
    );
    for run in &runs[..3] {
        assert!(
            err.lines()
                .any(|l| l.contains(run.as_str()) && l.contains("was damaged, redone from scratch")),
            "{err}"
        );
    }
    drop(lock);
    assert!(sweep().status.success());
    assert_eq!(sweep_files(&dir), want, "redone runs differ");
    assert_eq!(status(&dir)["done"], 6);

    // A finished run held by another process (one reading it under its lock, or about to
    // extend it) is skipped and named, but it is done: the sweep is complete (exit 0).
    let lock = RunLock::acquire(&held).unwrap();
    let out = sweep();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains(&format!("{}: skipped, running elsewhere (", runs[3]))
            && err.contains(&format!(
                "1 run(s) were held by another hexevo process and are done: {}",
                runs[3]
            )),
        "{err}"
    );
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("all 6 runs done"),
        "{err}"
    );
    drop(lock);
    assert_eq!(sweep_files(&dir), want);
}
