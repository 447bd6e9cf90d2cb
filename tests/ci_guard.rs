//! `.ci/run`, the CI entry point: it accepts only a README test command whose exit status is
//! the whole suite's, refuses to run with UPDATE_GOLDEN/UPDATE_PINNED set, compiles the
//! benches, and fails when the tests leave the tree changed. The full runs here use a copy
//! of `.ci/run` and README.md in a scratch git repository, with fake `cargo` and `apt-get`
//! first on PATH, so nothing real is installed or tested recursively.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `bash scripts/NAME.sh` steps of the README's test command, by file name.
fn service_scripts() -> Vec<String> {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let block = readme
        .split("<!-- test-command -->")
        .nth(1)
        .and_then(|r| r.split("<!-- /test-command -->").next())
        .expect("README.md has the test-command markers");
    block
        .split("bash scripts/")
        .skip(1)
        .filter_map(|rest| rest.split_whitespace().next())
        .filter(|n| n.ends_with(".sh"))
        .map(str::to_string)
        .collect()
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn check(cmd: &str) -> Output {
    Command::new("bash")
        .arg(root().join(".ci/run"))
        .args(["--check", cmd])
        .output()
        .unwrap()
}

/// Commands that filter the suite, hide its exit status or do not run it are rejected.
#[test]
fn ci_rejects_test_commands_that_filter_or_hide_the_suite() {
    let bad = [
        "cargo test --lib",
        "cargo test --test cli",
        "cargo test --all-targets --lib",
        "cargo test -- --skip golden",
        "cargo test golden",
        "cargo test || true",
        "cargo test; true",
        "cargo test; echo ok",
        "cargo test | tee log",
        "cargo test &",
        "echo cargo test",
        "true || cargo test",
        "UPDATE_GOLDEN=1 cargo test",
        "cargo test --release --lib",
        "apt-get update && cargo test || true",
        "apt-get update && apt-get install -y x; cargo test",
        "apt-get update && apt-get install -y $(echo x) && cargo test",
        "cargo test\ntrue",
        "bash scripts/slurm-cluster.sh; cargo test",
        "bash scripts/slurm-cluster.sh || cargo test",
        "bash scripts/slurm-cluster.sh && cargo test || true",
        "bash /tmp/x.sh && cargo test",
        "bash scripts/../x.sh && cargo test",
        "bash scripts/x.sh --y && cargo test",
        "cargo test && bash scripts/slurm-cluster.sh",
        "# cargo test",
        "",
    ];
    for cmd in bad {
        let out = check(cmd);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{cmd:?} was accepted: {err}");
        assert!(
            err.contains("README.md") && err.trim_end().lines().count() == 1,
            "{cmd:?}: {err}"
        );
    }
    for good in [
        "cargo test",
        "apt-get update && apt-get install -y --no-install-recommends mesa-vulkan-drivers libvulkan1 xvfb && cargo test",
        "apt-get update && apt-get install -y libx11-xcb1 && cargo test",
        "bash scripts/slurm-cluster.sh && cargo test",
        "apt-get update && apt-get install -y xvfb && bash scripts/slurm-cluster.sh && cargo test",
    ] {
        let out = check(good);
        assert!(
            out.status.success(),
            "{good:?} rejected: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let readme = Command::new("bash")
        .arg(root().join(".ci/run"))
        .arg("--check-readme")
        .output()
        .unwrap();
    assert!(
        readme.status.success(),
        "README.md's command: {}",
        String::from_utf8_lossy(&readme.stderr)
    );
}

/// A scratch repository holding `.ci/run` and README.md, and a bin folder with fake cargo
/// and apt-get that log their arguments to `calls.log` (outside the repository).
struct Scratch {
    _tmp: tempfile::TempDir,
    repo: PathBuf,
    bin: PathBuf,
    log: PathBuf,
}

fn git(repo: &Path, args: &[&str]) {
    let ok = Command::new("git")
        .args(["-c", "user.name=ci", "-c", "user.email=ci@example.invalid"])
        .args(args)
        .current_dir(repo)
        .output()
        .unwrap();
    assert!(ok.status.success(), "git {args:?}: {ok:?}");
}

impl Scratch {
    fn new() -> Self {
        let tmp = tempfile::tempdir().unwrap();
        let repo = tmp.path().join("repo");
        let bin = tmp.path().join("bin");
        std::fs::create_dir_all(repo.join(".ci")).unwrap();
        std::fs::create_dir_all(&bin).unwrap();
        std::fs::copy(root().join(".ci/run"), repo.join(".ci/run")).unwrap();
        std::fs::copy(root().join("README.md"), repo.join("README.md")).unwrap();
        let log = tmp.path().join("calls.log");
        // FAKE_TEST_RC: exit status of `cargo test`; FAKE_BENCH_RC: of `cargo bench`;
        // FAKE_LEAVE: a file `cargo test` leaves in the repository.
        let fake = format!(
            "#!/usr/bin/env bash\necho \"$(basename \"$0\") $*\" >> '{}'\nif [[ \"$(basename \"$0\") $1\" == 'cargo test' ]]; then\n  [[ -n \"${{FAKE_LEAVE:-}}\" ]] && echo x > \"$FAKE_LEAVE\"\n  exit \"${{FAKE_TEST_RC:-0}}\"\nfi\nif [[ \"$(basename \"$0\") $1\" == 'cargo bench' ]]; then exit \"${{FAKE_BENCH_RC:-0}}\"; fi\nexit 0\n",
            log.display()
        );
        for name in ["cargo", "apt-get"] {
            let p = bin.join(name);
            std::fs::write(&p, &fake).unwrap();
            Command::new("chmod").arg("+x").arg(&p).status().unwrap();
        }
        // The service scripts the README command starts and the quick start's studio.sh:
        // stand-ins that log their call (studio.sh also writes the screenshot it is asked for).
        std::fs::create_dir_all(repo.join("scripts")).unwrap();
        for name in service_scripts()
            .iter()
            .map(String::as_str)
            .chain(["studio.sh"])
        {
            let body = format!(
                "#!/usr/bin/env bash\necho \"script {name}\" >> '{}'\n{}",
                log.display(),
                if name == "studio.sh" {
                    "mkdir -p \"$(dirname \"$HEXEVO_SCREENSHOT\")\"\n[[ -n \"${FAKE_NO_SHOT:-}\" ]] || echo png > \"$HEXEVO_SCREENSHOT\"\n"
                } else {
                    ""
                }
            );
            std::fs::write(repo.join("scripts").join(name), body).unwrap();
        }
        std::fs::write(repo.join(".gitignore"), "/target\n").unwrap();
        git(&repo, &["init", "-q"]);
        git(&repo, &["add", "."]);
        git(&repo, &["commit", "-qm", "scratch"]);
        Self {
            _tmp: tmp,
            repo,
            bin,
            log,
        }
    }

    fn run(&self, env: &[(&str, &str)]) -> (Option<i32>, String, Vec<String>) {
        let path = format!("{}:{}", self.bin.display(), std::env::var("PATH").unwrap());
        let mut c = Command::new("bash");
        c.arg(self.repo.join(".ci/run"))
            .env("PATH", path)
            .env_remove("UPDATE_GOLDEN")
            .env_remove("UPDATE_PINNED");
        for (k, v) in env {
            c.env(k, v);
        }
        let out = c.output().unwrap();
        let calls = std::fs::read_to_string(&self.log)
            .unwrap_or_default()
            .lines()
            .map(str::to_string)
            .collect();
        let _ = std::fs::remove_file(&self.log);
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
            calls,
        )
    }
}

#[test]
fn ci_runs_the_suite_and_the_benches_with_the_suites_exit_status() {
    let s = Scratch::new();
    let (rc, err, calls) = s.run(&[]);
    assert_eq!(rc, Some(0), "{err}");
    // The README's package list, its service scripts, then the suite, the benches and the
    // quick start.
    let mut want = vec!["apt-get update".to_string(), calls[1].clone()];
    want.extend(service_scripts().iter().map(|n| format!("script {n}")));
    want.extend([
        "cargo test".to_string(),
        "cargo bench --no-run".to_string(),
        "script studio.sh".to_string(),
    ]);
    assert_eq!(calls, want);
    assert!(
        service_scripts().contains(&"slurm-cluster.sh".to_string()),
        "the README's test command starts the Slurm cluster: {calls:?}"
    );
    assert!(calls[1].starts_with("apt-get install -y"), "{calls:?}");
    // A failing suite fails the run with its own status, and nothing runs after it.
    let (rc, _, calls) = s.run(&[("FAKE_TEST_RC", "101")]);
    assert_eq!(rc, Some(101));
    assert_eq!(calls.last().map(String::as_str), Some("cargo test"));
    // Benches that do not compile fail the run.
    let (rc, _, _) = s.run(&[("FAKE_BENCH_RC", "101")]);
    assert_eq!(rc, Some(101));
    // A quick start that writes no screenshot fails the run.
    let (rc, err, _) = s.run(&[("FAKE_NO_SHOT", "1")]);
    assert_eq!(rc, Some(1), "{err}");
    assert!(
        err.contains("scripts/studio.sh wrote no screenshot"),
        "{err}"
    );
}

#[test]
fn ci_refuses_update_golden_and_update_pinned_whatever_their_value() {
    let s = Scratch::new();
    for var in ["UPDATE_GOLDEN", "UPDATE_PINNED"] {
        for v in ["1", "0", ""] {
            let (rc, err, calls) = s.run(&[(var, v)]);
            assert_eq!(rc, Some(1), "{var}={v:?}: {err}");
            assert!(err.contains(var) && err.contains("unset it"), "{err}");
            assert!(calls.is_empty(), "{var}={v:?} still ran {calls:?}");
        }
    }
}

#[test]
fn ci_fails_when_the_tests_leave_the_tree_changed() {
    let s = Scratch::new();
    // An untracked file left behind.
    let stray = s.repo.join("stray.png");
    let (rc, err, _) = s.run(&[("FAKE_LEAVE", stray.to_str().unwrap())]);
    assert_eq!(rc, Some(1), "{err}");
    assert!(
        err.contains("changed the tree") && err.contains("stray.png"),
        "{err}"
    );
    std::fs::remove_file(&stray).unwrap();
    // A tracked file rewritten (as UPDATE_GOLDEN=1 would a reference).
    let readme = s.repo.join("README.md");
    let (rc, err, _) = s.run(&[("FAKE_LEAVE", readme.to_str().unwrap())]);
    assert_eq!(rc, Some(1), "{err}");
    assert!(err.contains("README.md"), "{err}");
}
