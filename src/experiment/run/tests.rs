//! Unit tests of [`super`] (`run.rs` and its submodules).

use std::collections::BTreeMap;
use std::path::Path;

use super::*;
use crate::experiment::config::{load_environment, ExperimentConfig};
use crate::experiment::lock::LOCK_FILE;
use crate::ga::ElitePolicy;
use crate::sim::Environment;

/// The shipped settings in central-mountain, seed 1, `generations` generations.
fn settings(generations: u32, elite: ElitePolicy) -> (ExperimentConfig, Environment) {
    let mut cfg = ExperimentConfig::shipped();
    cfg.seed = 1;
    cfg.ga.generations = generations;
    cfg.ga.elite = elite;
    let env = load_environment("central-mountain", &cfg).unwrap();
    (cfg, env)
}

/// Every file of a run folder, by name (but the writer's lock file).
fn folder_files(dir: &Path) -> BTreeMap<String, String> {
    std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name() != LOCK_FILE)
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().into_string().unwrap();
            (name, std::fs::read_to_string(e.path()).unwrap())
        })
        .collect()
}

/// Steps `r` in slices of `n` individuals to its end; returns the generations it
/// reported completed.
fn run_sliced(r: &mut Runner, n: usize) -> Vec<u32> {
    let mut completed = Vec::new();
    loop {
        match r.step_slice(n).unwrap() {
            SliceProgress::Finished => return completed,
            SliceProgress::Generation(g) => completed.push(g),
            SliceProgress::Partial {
                evaluated,
                population,
                ..
            } => assert!(evaluated < population),
        }
    }
}

/// A run evolved in slices (on disk or in memory) writes the very files of the same
/// run evolved a whole generation at a time on the thread pool, as `hexevo evolve` does:
/// generations.csv, the history, checkpoint, best.txt and best.json, byte for byte, whichever slice
/// size, elite policy, and however slices and whole steps are mixed.
#[test]
fn a_run_in_slices_writes_the_files_of_the_whole_run() {
    let tmp = tempfile::tempdir().unwrap();
    for (elite, generations) in [(ElitePolicy::Reevaluate, 5), (ElitePolicy::Keep, 3)] {
        let (cfg, env) = settings(generations, elite);
        let tag = format!("{elite:?}");
        let whole = tmp.path().join(format!("whole-{tag}"));
        let (dir, lock) = RunDir::create(&whole, &cfg, &env).unwrap();
        let done = run_evolution(&dir, lock, &mut Quiet).unwrap();
        assert_eq!(done.generations, generations);
        let expected = folder_files(&whole);
        assert_eq!(
            expected.keys().collect::<Vec<_>>(),
            [
                "best.json",
                "best.txt",
                "checkpoint.json",
                "config.toml",
                "environment.toml",
                "generations.csv",
                "lineage.csv",
                "morphology.csv"
            ]
        );
        assert_eq!(
            expected["generations.csv"].lines().count(),
            generations as usize + 1
        );

        // On disk, in slices of 7 (256 is not a multiple of 7).
        let sliced = tmp.path().join(format!("sliced-{tag}"));
        let (dir, lock) = RunDir::create(&sliced, &cfg, &env).unwrap();
        let mut r = Runner::open(&dir, lock).unwrap();
        assert!(r.files().is_none());
        let completed = run_sliced(&mut r, 7);
        assert_eq!(completed, (0..generations).collect::<Vec<_>>());
        assert_eq!(folder_files(&sliced), expected, "{tag}: sliced on disk");

        // In memory, in slices of 100, then of one individual.
        for n in [100, 1] {
            let mut r = Runner::in_memory(&cfg, &env).unwrap();
            run_sliced(&mut r, n);
            let files = r.files().unwrap();
            let got: BTreeMap<String, String> = files
                .names()
                .map(|k| (k.to_string(), files.get(k).unwrap().to_string()))
                .collect();
            assert_eq!(got, expected, "{tag}: in memory, slices of {n}");
        }

        // Part of a generation in slices, the rest whole. A kept elite needs no
        // evaluation, so it counts as evaluated from the start.
        let mut r = Runner::in_memory(&cfg, &env).unwrap();
        r.step().unwrap();
        let kept = (elite == ElitePolicy::Keep) as usize;
        assert_eq!(
            r.step_slice(50).unwrap(),
            SliceProgress::Partial {
                generation: 1,
                evaluated: 50 + kept,
                population: 256
            }
        );
        while r.step().unwrap().is_some() {}
        assert_eq!(
            r.files().unwrap().get("generations.csv"),
            Some(expected["generations.csv"].as_str())
        );
        assert_eq!(r.step_slice(5).unwrap(), SliceProgress::Finished);
    }
}
/// A small, fast run (16 individuals) checkpointed every 3 generations, so a reader
/// can meet rows written past the last checkpoint.
fn small(generations: u32) -> (ExperimentConfig, Environment) {
    let (mut cfg, env) = settings(generations, ElitePolicy::Reevaluate);
    cfg.ga.population = 16;
    cfg.ga.checkpoint_every = 3;
    cfg.validate().unwrap();
    (cfg, env)
}

/// Reads `dir`'s state over and over until `writing` is false; returns how many
/// readings it made. Each must be what a writer stopped at that instant leaves (never
/// damaged), and the generations kept never go back.
fn read_while_written(dir: &RunDir, writing: &std::sync::atomic::AtomicBool) -> usize {
    use std::sync::atomic::Ordering;
    let (mut readings, mut kept) = (0, 0);
    while writing.load(Ordering::Acquire) {
        let g = match dir.state() {
            FolderState::Damaged(why) => {
                panic!("a folder being written read as damaged: {why}")
            }
            FolderState::NotStarted => 0,
            FolderState::Partial(r) | FolderState::Done(r) => r.generations_done(),
        };
        assert!(g >= kept, "generations kept went back from {kept} to {g}");
        kept = g;
        readings += 1;
    }
    readings
}

/// Readers take no lock: a reader looking at a folder while its writer evolves it (and
/// then extends it) never finds it damaged, and at the end reads it done.
#[test]
fn a_folder_being_written_or_extended_never_reads_as_damaged() {
    use std::sync::atomic::{AtomicBool, Ordering};
    let tmp = tempfile::tempdir().unwrap();
    let (cfg, env) = small(20);
    let (dir, lock) = RunDir::create(&tmp.path().join("r"), &cfg, &env).unwrap();
    let writing = AtomicBool::new(true);
    let readings = std::thread::scope(|s| {
        s.spawn(|| {
            run_evolution(&dir, lock, &mut Quiet).unwrap();
            writing.store(false, Ordering::Release);
        });
        read_while_written(&dir, &writing)
    });
    assert!(readings > 0);
    assert!(matches!(dir.state(), FolderState::Done(r) if r.generations_done() == 20));

    // Extended to 31 (not a checkpoint multiple) by a new writer.
    let writing = AtomicBool::new(true);
    std::thread::scope(|s| {
        s.spawn(|| {
            let lock = dir.lock().unwrap();
            dir.extend_to(&lock, 31, "test").unwrap();
            run_evolution(&dir, lock, &mut Quiet).unwrap();
            writing.store(false, Ordering::Release);
        });
        read_while_written(&dir, &writing)
    });
    let FolderState::Done(r) = dir.state() else {
        panic!("not done after the extension")
    };
    assert_eq!((r.generations_done(), r.rows.len()), (31, 31));
}

/// A finished run extended but not yet resumed has no best files (they would be the
/// old last generation's): it is partial, and resuming it writes the run of 31
/// generations evolved at once.
#[test]
fn an_extended_run_is_partial_until_resumed_and_then_equals_the_longer_run() {
    let tmp = tempfile::tempdir().unwrap();
    let (cfg, env) = small(31);
    let (whole, lock) = RunDir::create(&tmp.path().join("whole"), &cfg, &env).unwrap();
    run_evolution(&whole, lock, &mut Quiet).unwrap();
    let (cfg, env) = small(20);
    let (dir, lock) = RunDir::create(&tmp.path().join("r"), &cfg, &env).unwrap();
    run_evolution(&dir, lock, &mut Quiet).unwrap();
    let lock = dir.lock().unwrap();
    dir.extend_to(&lock, 31, "test").unwrap();
    assert!(!dir.file("best.txt").exists() && !dir.file("best.json").exists());
    assert!(matches!(dir.state(), FolderState::Partial(r) if r.generations_done() == 20));
    run_evolution(&dir, lock, &mut Quiet).unwrap();
    assert_eq!(folder_files(&dir.path), folder_files(&whole.path));
}

/// What no single writer leaves is damaged, and the line says where and what was
/// expected; `RunDir::open` (every reader) refuses it with that line.
#[test]
fn a_damaged_folder_is_named_with_its_file_line_and_what_was_expected() {
    let tmp = tempfile::tempdir().unwrap();
    let (cfg, env) = small(7);
    let path = tmp.path().join("r");
    let (dir, lock) = RunDir::create(&path, &cfg, &env).unwrap();
    run_evolution(&dir, lock, &mut Quiet).unwrap();
    let read = |name: &str| std::fs::read_to_string(path.join(name)).unwrap();
    let (csv, best, config) = (
        read("generations.csv"),
        read("best.txt"),
        read("config.toml"),
    );
    let csv_name = path.join("generations.csv").display().to_string();
    let ck_name = path.join(CHECKPOINT).display().to_string();
    let lines: Vec<&str> = csv.lines().collect();
    let with = |rows: &[&str]| rows.iter().map(|l| format!("{l}\n")).collect::<String>();
    // The last row (generation 6, checkpointed) with another mean.
    let mut fields: Vec<&str> = lines[7].split(',').collect();
    fields[2] = "1.5";
    let changed = fields.join(",");
    let mut rows = lines.clone();
    rows[7] = &changed;
    let other_best = best.replace('0', "x").replace('1', "0").replace('x', "1");
    let cases: Vec<(&str, &str, String, String)> = vec![
        (
            "generations.csv",
            "a changed checkpoint row",
            with(&rows),
            format!("{csv_name}:8: the row of generation 6 does not match {ck_name}"),
        ),
        (
            "generations.csv",
            "no header",
            with(&lines[1..]),
            format!("{csv_name}:1: expected the header"),
        ),
        (
            "generations.csv",
            "rows missing before the checkpoint",
            with(&lines[..5]),
            format!("{csv_name}:6: ends after generation 3, expected rows up to generation 6"),
        ),
        (
            "best.txt",
            "another best",
            other_best,
            format!(
                "{}: is not the best of the last generation (6)",
                path.join("best.txt").display()
            ),
        ),
        (
            "config.toml",
            "fewer generations than checkpointed",
            config.replace("generations = 7", "generations = 5"),
            format!("{ck_name}: generation 6, but config.toml has 5 generations"),
        ),
    ];
    for (file, what, text, says) in cases {
        let saved = read(file);
        assert_ne!(saved, text, "{what}: nothing changed");
        std::fs::write(path.join(file), &text).unwrap();
        let e = RunDir::open(&path).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().starts_with(&says), "{what}: {e}");
        assert!(
            matches!(dir.state(), FolderState::Damaged(w) if w == e.to_string()),
            "{what}"
        );
        std::fs::write(path.join(file), saved).unwrap();
    }
    assert!(matches!(dir.state(), FolderState::Done(_)));
    RunDir::open(&path).unwrap();

    // Not started: only the header (or generation 0's row, written just before its
    // checkpoint), or no folder.
    std::fs::remove_file(path.join(CHECKPOINT)).unwrap();
    std::fs::write(path.join("generations.csv"), with(&lines[..2])).unwrap();
    assert!(matches!(dir.state(), FolderState::NotStarted));
    let absent = RunDir {
        path: tmp.path().join("absent"),
    };
    assert!(matches!(absent.state(), FolderState::NotStarted));
}
