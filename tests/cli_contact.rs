//! What a new user meets first on the command line (issue 7, items 7 and 11-18; issue 13,
//! item 7): one generation convention, quiet ends on closed pipes, no false "error" lines,
//! summaries of this session's work, clear errors for environment files, readable
//! `simulate`/`decode`/`sense` output, `encode` as the inverse of `decode`, one-line usage
//! errors, and figures whose titles fit.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command as StdCommand, Stdio};

use assert_cmd::Command;
use serde_json::Value;

mod common;
use common::cli::hexevo;
use common::designs::seeker_bits;

const SMALL: &str = "tests/fixtures/small.toml";

fn bin() -> PathBuf {
    assert_cmd::cargo::cargo_bin("hexevo")
}

fn json(out: &[u8]) -> Value {
    serde_json::from_slice(out)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(out)))
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A 6-generation run of the small config in `dir`, returning its JSON summary.
fn small_run(dir: &Path, generations: &str) -> Value {
    let out = hexevo()
        .args(["evolve", "--env", "central-mountain", "--config", SMALL])
        .args(["--generations", generations, "--json", "--out"])
        .arg(dir)
        .assert()
        .success()
        .get_output()
        .clone();
    json(&out.stdout)
}

/// A bad-input failure: exit 2, one line on stderr containing every needle, no panic.
fn one_line_error(cmd: &mut Command, needles: &[&str]) -> String {
    let out = cmd.assert().code(2).get_output().clone();
    let err = text(&out.stderr);
    for n in needles {
        assert!(err.contains(n), "stderr {err:?} does not mention {n:?}");
    }
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "one line expected: {err:?}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        out.stdout.is_empty(),
        "nothing on stdout: {:?}",
        text(&out.stdout)
    );
    err
}

// ---- issue 7 item 13: a closed stdout pipe ends every command quietly ----

/// Runs `args` with its stdout a pipe whose reading end is already closed (as after
/// `| head -c 0`), and returns (exit status, stderr).
fn with_closed_stdout(args: &[&str]) -> (std::process::ExitStatus, String) {
    let mut child = StdCommand::new(bin())
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    (child.wait().unwrap(), err)
}

#[test]
fn every_command_ends_quietly_when_its_stdout_pipe_closes() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    small_run(&run, "2");
    let run_s = run.to_str().unwrap();
    let bits = seeker_bits();
    let cases: Vec<Vec<&str>> = vec![
        vec!["simulate", "--run", run_s, "--json"],
        vec!["simulate", "--run", run_s],
        vec!["decode", &bits],
        vec!["decode", &bits, "--json"],
        vec!["envs", "list"],
        vec!["envs", "show", "double-ridge"],
        vec!["evaluate", "--run", run_s, "--trials", "2", "--json"],
        vec![
            "sense",
            "--chromosome",
            &bits,
            "--env",
            "central-mountain",
            "--pose",
            "40,150,0",
        ],
        vec!["evolve", "--resume", run_s, "--generations", "3", "--json"],
        vec!["--help"],
    ];
    for args in &cases {
        let (status, err) = with_closed_stdout(args);
        assert!(
            status.success(),
            "{args:?}: exit {status:?} with a closed stdout; stderr {err:?}"
        );
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe") && !err.contains("error"),
            "{args:?}: {err:?}"
        );
    }
}

#[test]
fn a_closed_stderr_does_not_stop_a_run() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let mut child = StdCommand::new(bin())
        .args([
            "evolve",
            "--env",
            "central-mountain",
            "--config",
            SMALL,
            "--json",
        ])
        .arg("--out")
        .arg(&run)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    let mut out = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    assert!(child.wait().unwrap().success());
    assert_eq!(json(out.as_bytes())["generations"], 6);
}

// ---- issue 13 item 7: usage errors are one line, exit 2 ----

#[test]
fn usage_errors_are_one_line_with_exit_2() {
    let e = one_line_error(hexevo().args(["evolve", "--xyzzy"]), &["--xyzzy"]);
    assert_eq!(
        e.trim_end(),
        "hexevo: error: unexpected argument '--xyzzy' found; see 'hexevo evolve --help'"
    );
    one_line_error(
        hexevo().arg("evolve"),
        &["--env", "see 'hexevo evolve --help'"],
    );
    one_line_error(
        hexevo().args(["envs", "show"]),
        &["<NAME>", "hexevo envs show --help"],
    );
    one_line_error(
        hexevo().arg("envs"),
        &["needs a subcommand", "hexevo envs --help"],
    );
    one_line_error(
        hexevo().args(["evolve", "--env", "x", "--seed", "abc"]),
        &["'abc'", "--seed"],
    );
    one_line_error(
        hexevo().args(["render", "--figure", "8", "--out", "a.png"]),
        &["possible values: 6, 7", "hexevo render --help"],
    );
    one_line_error(hexevo().arg("bogus"), &["'bogus'", "see 'hexevo --help'"]);
    // Help is not an error.
    hexevo().args(["evolve", "--help"]).assert().success();
}

// ---- issue 7 item 7: one generation convention ----

#[test]
fn progress_counts_generations_from_zero_and_says_k_of_n_done() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let out = hexevo()
        .args([
            "evolve",
            "--env",
            "central-mountain",
            "--config",
            SMALL,
            "--out",
        ])
        .arg(&run)
        .assert()
        .success()
        .get_output()
        .clone();
    let err = text(&out.stderr);
    // Plain progress (stderr is not a terminal): every 16th generation and the last.
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 2, "{err}");
    assert!(
        lines[0].starts_with("generation 0: best ")
            && lines[0].ends_with("; 1 of 6 generations done"),
        "{}",
        lines[0]
    );
    assert!(
        lines[1].starts_with("generation 5: ") && lines[1].ends_with("; 6 of 6 generations done"),
        "{}",
        lines[1]
    );
    assert!(
        lines[0].contains("of 16 individuals reached the goal"),
        "{}",
        lines[0]
    );
    assert!(!err.contains("/6"), "{err}");
    // Row k of generations.csv is generation k.
    let csv = std::fs::read_to_string(run.join("generations.csv")).unwrap();
    for (k, row) in csv.lines().skip(1).enumerate() {
        assert!(row.starts_with(&format!("{k},")), "row {k}: {row}");
    }
    // Asking for a generation past the end names the real range.
    one_line_error(
        hexevo()
            .args(["render", "--run"])
            .arg(&run)
            .args(["--generation", "6", "--out"])
            .arg(tmp.path().join("a.png")),
        &["--generation 6: the run has generations 0 to 5 (6 done)"],
    );
}

// ---- issue 7 item 15: summaries count this session's work ----

#[test]
fn summaries_count_this_sessions_work() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let first = small_run(&run, "4");
    assert_eq!(first["generations"], 4);
    assert_eq!(first["generations_before"], 0);
    let steps4 = first["robot_steps"].as_u64().unwrap();
    assert!(steps4 > 0);
    let resume = |extra: &[&str]| {
        hexevo()
            .args(["evolve", "--resume"])
            .arg(&run)
            .args(extra)
            .assert()
            .success()
            .get_output()
            .clone()
    };
    // Resuming a finished run: nothing left to do, no made-up rate.
    let v = json(&resume(&["--json"]).stdout);
    assert_eq!(v["generations"], 0, "{v}");
    assert_eq!(v["robot_steps"], 0, "{v}");
    assert_eq!(v["nothing_to_do"], true, "{v}");
    assert!(v["robot_steps_per_s"].is_null(), "{v}");
    assert_eq!(v["generations_total"], 4, "{v}");
    let t = text(&resume(&[]).stdout);
    assert!(
        t.starts_with("nothing left to do: the run already has all 4 of 4 generations (0..3)"),
        "{t}"
    );
    assert!(!t.contains("/s"), "{t}");
    // Extending 4 -> 6 reports the 2 new generations and their robot-steps.
    let v = json(&resume(&["--generations", "6", "--json"]).stdout);
    assert_eq!(v["generations"], 2, "{v}");
    assert_eq!(v["generations_before"], 4, "{v}");
    assert_eq!(v["generations_total"], 6, "{v}");
    let ext = v["robot_steps"].as_u64().unwrap();
    // The same 6 generations in one go simulate exactly the steps of both sessions.
    let full = small_run(&tmp.path().join("full"), "6");
    assert_eq!(full["robot_steps"].as_u64().unwrap(), steps4 + ext);
    // In words.
    hexevo()
        .args(["evolve", "--resume"])
        .arg(&run)
        .args(["--generations", "7"])
        .assert()
        .success()
        .stdout(predicates::str::starts_with(
            "1 generation (generations 6..6; the run now has 7 of 7) in ",
        ));
}

// ---- issue 7 item 14: nothing says "error" on success ----

#[test]
fn render_with_no_xdg_runtime_dir_prints_no_error() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("arena.png");
    let o = hexevo()
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        .args([
            "render",
            "--chromosome",
            &seeker_bits(),
            "--env",
            "double-ridge",
        ])
        .args(["--width", "200", "--height", "200", "--out"])
        .arg(&out)
        .assert()
        .success()
        .get_output()
        .clone();
    let err = text(&o.stderr);
    assert!(!err.to_lowercase().contains("error"), "{err}");
    assert!(err.starts_with("wrote "), "{err}");
    assert_eq!(image::open(&out).unwrap().width(), 200);
}

// ---- issue 7 item 16: environment files ----

#[test]
fn environment_blocks_take_exactly_two_numbers() {
    let tmp = tempfile::tempdir().unwrap();
    let write = |name: &str, body: &str| {
        let p = tmp.path().join(name);
        std::fs::write(&p, body).unwrap();
        p
    };
    let three = write(
        "three.toml",
        "name = \"x\"\nblocks = [\n  [100.0, 250.0],\n  [150.0, 150.0, 3.0],\n]\n",
    );
    let e = one_line_error(
        hexevo().args(["envs", "show"]).arg(&three),
        &["three.toml:", "blocks[1]", "3 numbers, expected exactly 2"],
    );
    assert!(e.starts_with("error: "), "{e}");
    let one = write("one.toml", "name = \"x\"\nblocks = [[150.0]]\n");
    one_line_error(
        hexevo().args(["envs", "show"]).arg(&one),
        &["one.toml:2:", "blocks[0]", "1 number, expected exactly 2"],
    );
    // Evolving in it is refused before anything is written.
    let out = tmp.path().join("run");
    one_line_error(
        hexevo()
            .args(["evolve", "--config", SMALL, "--env"])
            .arg(&three)
            .arg("--out")
            .arg(&out),
        &["blocks[1]"],
    );
    assert!(!out.exists());
    // Two numbers are fine.
    let two = write("two.toml", "name = \"x\"\nblocks = [[150.0, 150.0]]\n");
    hexevo().args(["envs", "show"]).arg(&two).assert().success();
}

#[test]
fn toml_syntax_errors_say_what_is_wrong_at_which_line() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            "name = \"x\"\nblocks = [\n  [150.0 150.0],\n]\n",
            "bad.toml:3:4: missing comma between `150.0` and `150.0`",
        ),
        (
            "name = \"x\"\nblocks = [[1.0, 2.0] [3.0, 4.0]]\n",
            "bad.toml:2:22: missing comma between array elements",
        ),
        (
            "name = \"x\"\nblocks = [[1.0, 2.0],\n",
            "bad.toml:2:22: unclosed array",
        ),
        (
            "name = \"x\"\nblocks = []\nsize = 3\n",
            "bad.toml:3:1: unknown field `size`, expected one of `name`, `blocks`, `goal`, `ir_light`, `start`",
        ),
        (
            "name = x\nblocks = []\n",
            "bad.toml:1:8: string values must be quoted, expected literal string (at `x`)",
        ),
    ];
    for (body, want) in cases {
        let p = tmp.path().join("bad.toml");
        std::fs::write(&p, body).unwrap();
        let e = one_line_error(hexevo().args(["envs", "show"]).arg(&p), &[want]);
        assert!(!e.contains("TOML parse error"), "{e}");
    }
}

// ---- issue 7 item 12: render says what a figure needs; an arena needs no design ----

/// `render` with the XDG runtime folder of the render tests, so a window-system probe could
/// not hide behind its absence.
fn render_cmd() -> Command {
    let mut c = hexevo();
    let xdg = std::env::temp_dir().join("hexevo-xdg-contact");
    let _ = std::fs::create_dir_all(&xdg);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&xdg, std::fs::Permissions::from_mode(0o700));
    }
    c.env("XDG_RUNTIME_DIR", xdg).arg("render");
    c
}

#[test]
fn render_says_what_each_figure_needs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("f.png");
    one_line_error(
        render_cmd().args(["--figure", "6", "--out"]).arg(&out),
        &[
            "--figure 6",
            "--paper DIR",
            "hexevo paper --quick --out DIR",
        ],
    );
    // A design is not what Fig. 6 is made of.
    one_line_error(
        render_cmd()
            .args([
                "--figure",
                "6",
                "--chromosome",
                &seeker_bits(),
                "--env",
                "double-ridge",
                "--out",
            ])
            .arg(&out),
        &["--paper DIR"],
    );
    one_line_error(
        render_cmd()
            .args(["--figure", "7", "--env", "double-ridge", "--out"])
            .arg(&out),
        &["--figure 7", "--run DIR", "--chromosome BITS"],
    );
    one_line_error(
        render_cmd().arg("--out").arg(&out),
        &["--env NAME alone to draw the empty arena"],
    );
    assert!(!out.exists());
}

/// Pixels within 12 of `rgb` on every channel.
fn count_near(img: &image::RgbaImage, rgb: [u8; 3]) -> usize {
    img.pixels()
        .filter(|p| (0..3).all(|i| p.0[i].abs_diff(rgb[i]) <= 12))
        .count()
}

#[test]
fn render_env_alone_draws_the_empty_arena() {
    let tmp = tempfile::tempdir().unwrap();
    let draw = |env: &Path, name: &str| {
        let out = tmp.path().join(name);
        render_cmd()
            .arg("--env")
            .arg(env)
            .args(["--width", "400", "--height", "400", "--out"])
            .arg(&out)
            .assert()
            .success();
        image::open(&out).unwrap().to_rgba8()
    };
    let empty_env = tmp.path().join("empty.toml");
    std::fs::write(&empty_env, "name = \"empty\"\nblocks = []\n").unwrap();
    let ridge = draw(Path::new("double-ridge"), "ridge.png");
    let empty = draw(&empty_env, "empty.png");
    assert_eq!(ridge.dimensions(), (400, 400));
    // Eight blocks of 30 cm at about 1.1 px/cm: thousands of block-grey pixels; the empty
    // arena has only its legend swatch and grey it shares with the walls.
    let (b_ridge, b_empty) = (count_near(&ridge, [0x9a; 3]), count_near(&empty, [0x9a; 3]));
    assert!(
        b_ridge > b_empty + 3500,
        "block pixels {b_ridge} vs {b_empty}"
    );
    // The goal and the start area are drawn in both.
    for img in [&ridge, &empty] {
        assert!(count_near(img, [0x7b, 0x2c, 0xbf]) > 20, "UV goal");
        assert!(count_near(img, [0xd5, 0xe9, 0xd8]) > 200, "start area");
    }
}

// ---- issue 7 item 17: simulate prints its trajectory; decode and sense explain themselves ----

#[test]
fn simulate_prints_the_trajectory_table_its_help_promises() {
    let args = [
        "simulate",
        "--chromosome",
        &seeker_bits(),
        "--env",
        "central-mountain",
        "--no-noise",
        "--no-jitter",
        "--start",
        "40,150,0",
    ];
    let plain = text(&hexevo().args(args).assert().success().get_output().stdout);
    let v = json(
        &hexevo()
            .args(args)
            .arg("--json")
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    let traj = v["trajectory"].as_array().unwrap();
    let lines: Vec<&str> = plain.lines().collect();
    let head = lines
        .iter()
        .position(|l| {
            l.split_whitespace().collect::<Vec<_>>()
                == ["t", "x", "y", "theta", "gait", "rule", "detections"]
        })
        .unwrap_or_else(|| panic!("no table header in {plain}"));
    assert!(
        lines[head - 1].starts_with("trajectory (x, y in cm; theta in degrees"),
        "{plain}"
    );
    let rows = &lines[head + 1..];
    assert_eq!(rows.len(), traj.len(), "one row per frame");
    for (row, f) in rows.iter().zip(traj) {
        let c: Vec<&str> = row.split_whitespace().collect();
        assert_eq!(c[0], f["t"].to_string(), "{row}");
        let x: f64 = c[1].parse().unwrap();
        let y: f64 = c[2].parse().unwrap();
        assert!(
            (x - f["x"].as_f64().unwrap()).abs() <= 0.005,
            "{row} vs {f}"
        );
        assert!(
            (y - f["y"].as_f64().unwrap()).abs() <= 0.005,
            "{row} vs {f}"
        );
        match f["rule"].as_u64() {
            Some(r) => assert_eq!(c[5], r.to_string(), "{row}"),
            None => assert_eq!(c[5], "-", "{row}"),
        }
        let detecting = f["detections"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|d| d == &&Value::Bool(true))
            .count();
        if detecting == 0 {
            assert_eq!(c[6..], ["-"], "{row}");
        } else {
            assert_eq!(c.len() - 6, detecting, "{row}");
        }
    }
    // The seeker sees the goal: some row names uv#8 and walks straight by its rule 8.
    assert!(
        rows.iter()
            .any(|r| r.contains("straight") && r.ends_with("uv#8")),
        "{plain}"
    );
}

#[test]
fn decode_gives_angles_in_degrees_in_the_robot_frame_and_ranges_in_cm() {
    let out = text(
        &hexevo()
            .args(["decode", &seeker_bits()])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    let row8 = out
        .lines()
        .find(|l| l.trim_start().starts_with("8  uv"))
        .unwrap();
    assert!(
        row8.contains("   0 deg") && row8.contains("434 cm") && row8.ends_with("straight"),
        "{row8}"
    );
    let row0 = out
        .lines()
        .find(|l| l.trim_start().starts_with("0  tactile"))
        .unwrap();
    assert!(row0.contains("25 cm"), "{row0}");
    assert!(out.contains("robot frame: degrees clockwise from the robot's forward direction (0 = forward, 90 = right, 180 = back, 270 = left)"), "{out}");
    assert!(out.contains("range: in cm"), "{out}");
}

#[test]
fn sense_has_a_key_for_its_marks() {
    let out = text(
        &hexevo()
            .args([
                "sense",
                "--chromosome",
                &seeker_bits(),
                "--env",
                "central-mountain",
                "--pose",
                "240,150,0",
            ])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert!(
        out.starts_with("key: DETECTS = on and detecting; - = on, not detecting; off = disabled"),
        "{out}"
    );
    assert!(
        out.contains("sensor  8 uv      DETECTS") && out.contains("sensor  0 tactile off"),
        "{out}"
    );
}

// ---- issue 7 item 18: `encode`, the inverse of `decode` ----

/// `hexevo encode -` with `input` on stdin.
fn encode_stdin(input: &str) -> assert_cmd::assert::Assert {
    hexevo()
        .args(["encode", "-"])
        .write_stdin(input.to_string())
        .assert()
}

#[test]
fn decode_json_piped_into_encode_gives_back_the_bits() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(2010);
    let mut chromosomes: Vec<String> = (0..24)
        .map(|_| {
            (0..212)
                .map(|_| if rng.random::<bool>() { '1' } else { '0' })
                .collect()
        })
        .collect();
    chromosomes.push("0".repeat(212));
    chromosomes.push("1".repeat(212));
    chromosomes.push(seeker_bits());
    for bits in chromosomes {
        let j = hexevo()
            .args(["decode", &bits, "--json"])
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        let out = encode_stdin(&text(&j)).success().get_output().clone();
        assert_eq!(text(&out.stdout), format!("{bits}\n"));
        assert!(out.stderr.is_empty());
    }
}

#[test]
fn encode_help_documents_a_toml_format_that_works() {
    let help = text(
        &hexevo()
            .args(["encode", "--help"])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    // The example in the help, cut out and encoded, is the seeker design.
    let start = help
        .find("  # A front UV sensor")
        .expect("an example in the help");
    let example: String = help[start..]
        .lines()
        .take_while(|l| !l.trim().is_empty() || l.is_empty())
        .take_while(|l| !l.starts_with("Defaults"))
        .map(|l| format!("{}\n", l.trim_start()))
        .collect();
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("seeker.toml");
    std::fs::write(&p, &example).unwrap();
    hexevo()
        .arg("encode")
        .arg(&p)
        .assert()
        .success()
        .stdout(format!("{}\n", seeker_bits()));
    for needle in [
        "angle_deg",
        "clockwise",
        "range",
        "cm",
        "gait",
        "slot",
        "enabled",
        "decode BITS --json",
    ] {
        assert!(help.contains(needle), "help lacks {needle}: {help}");
    }
    // Unlisted sensors are off; a listed one may be off with its genes kept.
    let off = "default_gait = 0\n[[sensors]]\nslot = 3\nenabled = false\nangle_deg = 90\ngait = \"reverse\"\n";
    let out = encode_stdin(off).success().get_output().stdout.clone();
    let bits = text(&out);
    let j = json(
        &hexevo()
            .args(["decode", bits.trim(), "--json"])
            .assert()
            .success()
            .get_output()
            .stdout,
    );
    assert_eq!(j["sensors_on"], 0);
    assert_eq!(j["sensors"][3]["angle_deg"], 90);
    assert_eq!(j["sensors"][3]["gait"], 15);
}

#[test]
fn encode_rejects_bad_designs_in_one_line() {
    let base = "default_gait = \"right-7\"\n[[sensors]]\nslot = 8\nkind = \"uv\"\nangle_deg = 0\nrange = 434\ngait = \"straight\"\n";
    encode_stdin(base)
        .success()
        .stdout(format!("{}\n", seeker_bits()));
    let cases = [
        (
            "gait = \"straight\"",
            "gaitt = 1",
            vec!["<stdin>:7:1", "unknown field `gaitt`"],
        ),
        (
            "angle_deg = 0",
            "angle_deg = 12.5",
            vec!["uv#8", "angle_deg 12.5 is not representable"],
        ),
        (
            "angle_deg = 0",
            "angle_deg = -30",
            vec!["-30 is written 330"],
        ),
        (
            "range = 434",
            "range = 448",
            vec!["range 448 cm is out of range", "0..434"],
        ),
        (
            "range = 434",
            "range = 100",
            vec!["range 100 cm is not representable", "98 or 112"],
        ),
        (
            "kind = \"uv\"",
            "kind = \"tactile\"",
            vec!["kind \"tactile\" does not fit slot 8", "uv sensor"],
        ),
        (
            "slot = 8\nkind = \"uv\"",
            "slot = 0",
            vec!["tactile#0", "range 434 cm cannot be set", "25 cm"],
        ),
        (
            "slot = 8",
            "slot = 12",
            vec!["sensors[0]: slot 12: expected 0..11"],
        ),
        (
            "\"straight\"",
            "\"fast\"",
            vec!["unknown gait \"fast\"", "right-7"],
        ),
        (
            "\"right-7\"",
            "16",
            vec!["default_gait: gait 16: expected 0..15"],
        ),
    ];
    for (from, to, needles) in cases {
        let input = base.replace(from, to);
        let out = encode_stdin(&input).code(2).get_output().clone();
        let err = text(&out.stderr);
        for n in &needles {
            assert!(err.contains(n), "{to}: {err:?} lacks {n:?}");
        }
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(out.stdout.is_empty());
    }
    // Twice the same slot; JSON with an unknown key; not a design at all.
    let twice = format!("{base}[[sensors]]\nslot = 8\n");
    one_line_error(
        hexevo().args(["encode", "-"]).write_stdin(twice),
        &["uv#8", "given twice"],
    );
    one_line_error(
        hexevo()
            .args(["encode", "-"])
            .write_stdin("{\"default_gait\": 3, \"colour\": 1}"),
        &["<stdin>:1:", "unknown field `colour`"],
    );
    one_line_error(
        hexevo().args(["encode", "no-such.toml"]),
        &["no-such.toml: cannot read design file"],
    );
}

#[test]
fn paper_prints_no_error_and_counts_runs_done() {
    let tmp = tempfile::tempdir().unwrap();
    let out = hexevo()
        .env_remove("XDG_RUNTIME_DIR")
        .env_remove("NODEVICE_SELECT")
        .args(["paper", "--quick", "--out"])
        .arg(tmp.path().join("paper"))
        .assert()
        .success()
        .get_output()
        .clone();
    let err = text(&out.stderr);
    assert!(!err.to_lowercase().contains("error"), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 14, "{err}");
    for (k, l) in lines.iter().enumerate() {
        // The quick plan: 24 generations, numbered 0..23.
        assert!(
            l.starts_with(&format!("{} of 14 runs done: ", k + 1)),
            "{l}"
        );
        assert!(l.contains("(generation 23)"), "{l}");
    }
    assert!(
        tmp.path().join("paper/fig7.png").exists(),
        "figures written with a GPU"
    );
}
