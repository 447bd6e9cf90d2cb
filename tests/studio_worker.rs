//! The studio's worker/UI protocol without a window: commands in, typed events out, and
//! the run folder it writes equals `hexevo evolve`'s.

use std::path::Path;
use std::process::Command as Proc;
use std::time::{Duration, Instant};

mod common;

use hexevo::app::worker::{Command, Event, Pace, RunSpec, RunState, WorkerHandle};
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::fitness::trial_fitness;

fn spec(out: &Path, seed: u64, pause_at: Option<u32>) -> RunSpec {
    let mut config = ExperimentConfig::load(None).expect("shipped config");
    config.seed = seed;
    let env = load_environment("central-mountain", &config).expect("shipped environment");
    RunSpec {
        config,
        env,
        out: out.to_path_buf(),
        pause_at,
        extend_to: None,
        in_memory: false,
    }
}

/// Collects events until `done` says so (or panics after `timeout`).
fn wait_for(
    w: &WorkerHandle,
    seen: &mut Vec<Event>,
    timeout: Duration,
    done: impl Fn(&[Event]) -> bool,
) {
    let t0 = Instant::now();
    while !done(seen) {
        assert!(
            t0.elapsed() < timeout,
            "timed out waiting for the worker; events so far: {}",
            seen.len()
        );
        if let Some(e) = w.recv_timeout(Duration::from_millis(200)) {
            if let Event::Error(m) = &e {
                panic!("worker error: {m}");
            }
            seen.push(e);
        }
    }
}

fn last_state(seen: &[Event]) -> Option<RunState> {
    seen.iter().rev().find_map(|e| match e {
        Event::State(s) => Some(*s),
        _ => None,
    })
}

fn generations(seen: &[Event]) -> usize {
    seen.iter()
        .filter(|e| matches!(e, Event::Generation(_)))
        .count()
}

fn cli_csv(dir: &Path, generations: u32) -> String {
    let out = dir.join("cli");
    common::run::evolve(
        &out,
        &[
            "--env",
            "central-mountain",
            "--seed",
            "1",
            "--generations",
            &generations.to_string(),
        ],
    );
    std::fs::read_to_string(out.join("generations.csv")).expect("CLI csv")
}

#[test]
fn studio_worker_step_start_pause_matches_cli() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let run = tmp.path().join("studio");
    let w = WorkerHandle::spawn(spec(&run, 1, Some(3)), 0, || {}).expect("spawn worker");
    let mut seen = Vec::new();

    // Step: exactly one generation, then paused.
    w.send(Command::Step);
    wait_for(&w, &mut seen, Duration::from_secs(60), |s| {
        generations(s) == 1 && last_state(s) == Some(RunState::Paused)
    });
    assert!(matches!(seen.first(), Some(Event::Prepared { .. })));

    // Start: runs on to the pause limit (3 generations) and pauses there.
    w.send(Command::Start);
    wait_for(&w, &mut seen, Duration::from_secs(120), |s| {
        generations(s) == 3 && last_state(s) == Some(RunState::Paused)
    });
    // Nothing more once paused at the limit.
    w.send(Command::Resume);
    std::thread::sleep(Duration::from_millis(300));
    seen.extend(w.drain());
    assert_eq!(generations(&seen), 3);

    // The best design's recorded trials are exactly the ones the GA evaluated.
    let problem = seen
        .iter()
        .find_map(|e| match e {
            Event::Prepared { problem, .. } => Some(problem.clone()),
            _ => None,
        })
        .expect("prepared");
    let summaries: Vec<_> = seen
        .iter()
        .filter_map(|e| match e {
            Event::Generation(s) => Some(s.clone()),
            _ => None,
        })
        .collect();
    let bests: Vec<_> = seen
        .iter()
        .filter_map(|e| match e {
            Event::Best(b) => Some(b.clone()),
            _ => None,
        })
        .collect();
    assert_eq!(bests.len(), 3);
    for (s, b) in summaries.iter().zip(&bests) {
        assert_eq!(s.generation, b.generation);
        assert_eq!(s.best_chromosome, b.chromosome);
        assert_eq!(b.trials.len(), problem.trials as usize);
        let off = b.design.sensors_off();
        let mean = b
            .trials
            .iter()
            .map(|t| trial_fitness(&problem.fitness, off, &t.outcome))
            .sum::<f64>()
            / b.trials.len() as f64;
        assert_eq!(
            mean.to_bits(),
            s.best.to_bits(),
            "generation {}",
            s.generation
        );
        for t in &b.trials {
            assert!(t.frames.len() >= 2);
        }
    }

    // Population paths on demand.
    w.send(Command::WantPopulation(true));
    wait_for(&w, &mut seen, Duration::from_secs(60), |s| {
        s.iter().any(|e| matches!(e, Event::Population(_)))
    });
    let pop = seen
        .iter()
        .find_map(|e| match e {
            Event::Population(p) => Some(p.clone()),
            _ => None,
        })
        .expect("population");
    assert_eq!(pop.generation, 2);
    assert_eq!(pop.paths.len(), problem.ga.population);

    // Stop, then the run folder: the same CSV as the CLI's, byte for byte.
    w.send(Command::Stop);
    wait_for(&w, &mut seen, Duration::from_secs(30), |s| {
        last_state(s) == Some(RunState::Stopped)
    });
    drop(w);
    let studio_csv = std::fs::read_to_string(run.join("generations.csv")).expect("studio csv");
    assert_eq!(studio_csv.lines().count(), 4, "header + 3 rows");
    assert_eq!(studio_csv, cli_csv(tmp.path(), 3));
    // The history too (issue 22), against the CLI run `cli_csv` made.
    for f in ["lineage.csv", "morphology.csv"] {
        assert_eq!(
            std::fs::read_to_string(run.join(f)).expect("the studio's history"),
            std::fs::read_to_string(tmp.path().join("cli").join(f)).expect("the CLI's"),
            "{f}: studio against CLI"
        );
    }
    assert!(run.join("checkpoint.json").is_file());
    assert!(run.join("config.toml").is_file());
    assert!(run.join("environment.toml").is_file());
}

#[test]
fn studio_worker_reset_starts_a_new_run_in_a_new_folder() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let a = tmp.path().join("a");
    let b = tmp.path().join("b");
    let w = WorkerHandle::spawn(spec(&a, 7, Some(1)), 2, || {}).expect("spawn worker");
    let mut seen = Vec::new();
    w.send(Command::Start);
    wait_for(&w, &mut seen, Duration::from_secs(60), |s| {
        generations(s) == 1 && last_state(s) == Some(RunState::Paused)
    });
    w.send(Command::Reset(Box::new(spec(&b, 7, Some(1)))));
    wait_for(&w, &mut seen, Duration::from_secs(10), |s| {
        last_state(s) == Some(RunState::Idle)
    });
    w.send(Command::Step);
    wait_for(&w, &mut seen, Duration::from_secs(60), |s| {
        generations(s) == 2
    });
    drop(w);
    let ca = std::fs::read_to_string(a.join("generations.csv")).expect("a");
    let cb = std::fs::read_to_string(b.join("generations.csv")).expect("b");
    assert_eq!(ca.lines().count(), 2);
    // Same seed and settings: the same first generation.
    assert_eq!(ca, cb);
}

#[test]
fn studio_without_display_fails_in_one_line() {
    let out = Proc::new(env!("CARGO_BIN_EXE_hexevo"))
        .arg("studio")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run hexevo studio");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("no display found"), "{err}");
    assert!(err.contains("hexevo evolve"), "{err}");
    // No subcommand: the studio too.
    let out = Proc::new(env!("CARGO_BIN_EXE_hexevo"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("run hexevo");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no display found"));
}

/// Item 8: a paced run (here 8 generations per second) writes the same `generations.csv`,
/// byte for byte, as an unpaced one; the pace only waits between generations.
#[test]
fn studio_worker_pace_does_not_change_results() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let n = 4u32;
    let mut csvs = Vec::new();
    for (name, pace) in [("fast", Pace::Fastest), ("paced", Pace::PerSecond(8.0))] {
        let run = tmp.path().join(name);
        let w = WorkerHandle::spawn(spec(&run, 1, Some(n)), 0, || {}).expect("spawn worker");
        w.send(Command::SetPace(pace));
        let t0 = Instant::now();
        w.send(Command::Start);
        let mut seen = Vec::new();
        wait_for(&w, &mut seen, Duration::from_secs(120), |s| {
            generations(s) == n as usize && last_state(s) == Some(RunState::Paused)
        });
        if let Pace::PerSecond(r) = pace {
            // n generations at r per second take at least (n - 1) / r seconds.
            let least = Duration::from_secs_f32((n - 1) as f32 / r);
            assert!(
                t0.elapsed() >= least,
                "the paced run took {:?}, less than {least:?}",
                t0.elapsed()
            );
        }
        drop(w);
        csvs.push(std::fs::read(run.join("generations.csv")).expect("csv"));
    }
    assert_eq!(
        String::from_utf8_lossy(&csvs[0]).lines().count(),
        n as usize + 1
    );
    assert!(
        csvs[0] == csvs[1],
        "the paced run's generations.csv differs"
    );
    assert_eq!(csvs[0], cli_csv(tmp.path(), n).into_bytes());
}

/// Item 8: "pause after each generation": Start and Resume evaluate exactly one generation
/// each, then the worker waits.
#[test]
fn studio_worker_step_pace_evaluates_one_generation_per_start() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let w = WorkerHandle::spawn(spec(&tmp.path().join("run"), 1, None), 0, || {})
        .expect("spawn worker");
    w.send(Command::SetPace(Pace::Step));
    let mut seen = Vec::new();
    w.send(Command::Start);
    wait_for(&w, &mut seen, Duration::from_secs(60), |s| {
        last_state(s) == Some(RunState::Paused) || generations(s) > 1
    });
    std::thread::sleep(Duration::from_millis(400));
    seen.extend(w.drain());
    assert_eq!(generations(&seen), 1, "one generation per Start");
    assert_eq!(last_state(&seen), Some(RunState::Paused));
    for k in 2..=3 {
        w.send(Command::Resume);
        wait_for(&w, &mut seen, Duration::from_secs(60), |s| {
            (generations(s) == k && last_state(s) == Some(RunState::Paused)) || generations(s) > k
        });
        std::thread::sleep(Duration::from_millis(400));
        seen.extend(w.drain());
        assert_eq!(generations(&seen), k, "one generation per Resume");
    }
    // Back to full speed: it runs on.
    w.send(Command::SetPace(Pace::Fastest));
    w.send(Command::Resume);
    wait_for(&w, &mut seen, Duration::from_secs(60), |s| {
        generations(s) >= 6
    });
    w.send(Command::Stop);
}

/// Item 5: continuing a finished run with `extend_to` rewrites its generation count and
/// evolves on in the same folder; the result is the run evolved to that count in one go.
#[test]
fn studio_worker_extends_a_run_as_if_uninterrupted() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let short = tmp.path().join("short");
    common::run::evolve(
        &short,
        &[
            "--env",
            "central-mountain",
            "--seed",
            "1",
            "--generations",
            "2",
        ],
    );
    let mut s = spec(&short, 1, None);
    s.extend_to = Some(4);
    let w = WorkerHandle::spawn(s, 0, || {}).expect("spawn worker");
    let mut seen = Vec::new();
    w.send(Command::Start);
    wait_for(&w, &mut seen, Duration::from_secs(120), |s| {
        last_state(s) == Some(RunState::Finished)
    });
    assert_eq!(generations(&seen), 2, "generations 2 and 3 evaluated");
    drop(w);
    let extended = std::fs::read_to_string(short.join("generations.csv")).expect("csv");
    assert_eq!(extended, cli_csv(tmp.path(), 4));
}

/// One writer per run folder (issue 23): the studio holds its live run's lock from its
/// first step, so `hexevo evolve --resume` of that folder is refused (exit 2, naming this
/// process) until the studio lets the run go; and the studio refuses to continue a run
/// another process writes, in one line, without touching it.
#[test]
fn studio_worker_and_the_cli_never_write_one_run_together() {
    use hexevo::experiment::lock::RunLock;
    let tmp = tempfile::tempdir().expect("tempdir");
    let short = tmp.path().join("short");
    let args = ["--env", "central-mountain", "--seed", "1"];
    common::run::evolve(&short, &[&args[..], &["--generations", "2"]].concat());
    let mut s = spec(&short, 1, Some(3));
    s.extend_to = Some(4);
    let w = WorkerHandle::spawn(s, 0, || {}).expect("spawn worker");
    let mut seen = Vec::new();
    w.send(Command::Start);
    wait_for(&w, &mut seen, Duration::from_secs(120), |s| {
        last_state(s) == Some(RunState::Paused)
    });
    let resume = || {
        Proc::new(env!("CARGO_BIN_EXE_hexevo"))
            .args(["evolve", "--generations", "4", "--resume"])
            .arg(&short)
            .output()
            .expect("run hexevo evolve")
    };
    let out = resume();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(
        err.trim_end(),
        format!(
            "error: {} is being written by another hexevo process (pid {}); wait for it or stop it",
            short.display(),
            std::process::id()
        )
    );
    // The studio lets the run go when it ends; the CLI then completes it, and the result
    // is the run evolved to 4 generations at once.
    drop(w);
    let out = resume();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(short.join("generations.csv")).expect("csv");
    assert_eq!(csv, cli_csv(tmp.path(), 4));

    // Another process writes the run: the studio says so and writes nothing.
    let before = std::fs::read_to_string(short.join("config.toml")).expect("config");
    let lock = RunLock::acquire(&short).expect("lock");
    let mut s = spec(&short, 1, None);
    s.extend_to = Some(6);
    let w = WorkerHandle::spawn(s, 0, || {}).expect("spawn worker");
    w.send(Command::Start);
    let t0 = Instant::now();
    let error = loop {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no error from the worker"
        );
        match w.recv_timeout(Duration::from_millis(200)) {
            Some(Event::Error(m)) => break m,
            Some(Event::Generation(_)) => panic!("the studio evolved a run another process writes"),
            _ => {}
        }
    };
    assert!(
        error.contains("is being written by another hexevo process") && !error.contains('\n'),
        "{error}"
    );
    drop(w);
    drop(lock);
    assert_eq!(
        std::fs::read_to_string(short.join("config.toml")).expect("config"),
        before,
        "the refused extension rewrote config.toml"
    );
}
