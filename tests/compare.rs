//! `hexevo compare` and `experiment::compare` (issue 10, "Compare"): a design's success in
//! every environment is what `hexevo evaluate` measures there; two designs compared side by
//! side run on the same trials; the figures have a panel per environment or per design.

mod common;

use common::cli::hexevo_xdg;
use hexevo::experiment::compare::{everywhere, matrix_environments, side_by_side};
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::render::build::PathColoring;
use hexevo::render::compare::{everywhere_figure, side_by_side_figure};
use serde_json::Value;

fn json_lines(out: &[u8]) -> Vec<Value> {
    String::from_utf8_lossy(out)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{l}: {e}")))
        .collect()
}

/// The row of every environment is `hexevo evaluate`'s result for the design there, on
/// the same fresh trials (an independent path through the CLI).
#[test]
fn every_environment_row_is_what_evaluate_measures() {
    let bits = common::designs::seeker().to_string();
    let out = hexevo_xdg()
        .args([
            "compare",
            "--chromosome",
            &bits,
            "--trials",
            "20",
            "--seed",
            "9",
        ])
        .arg("--json")
        .assert()
        .success()
        .get_output()
        .clone();
    let rows = json_lines(&out.stdout);
    let cfg = ExperimentConfig::shipped();
    assert_eq!(rows.len(), cfg.paper_experiment.environments.len());
    let mut rates = Vec::new();
    for (row, env) in rows.iter().zip(&cfg.paper_experiment.environments) {
        assert_eq!(row["env"], env.as_str());
        let ev = hexevo_xdg()
            .args(["evaluate", "--chromosome", &bits, "--env", env])
            .args(["--trials", "20", "--seed", "9", "--json"])
            .assert()
            .success()
            .get_output()
            .clone();
        let ev: Value = serde_json::from_slice(&ev.stdout).unwrap();
        for k in ["successes", "success_rate", "mean_fitness"] {
            assert_eq!(row[k], ev[k], "{env}: {k}");
        }
        rates.push(row["success_rate"].as_f64().unwrap());
    }
    // The seeker is not equally good everywhere: the rows differ.
    assert!(rates.iter().any(|r| *r != rates[0]), "{rates:?}");
}

/// Two designs on the same trials: trial k of both has the same blocks and start pose, and
/// only the design makes the paths differ.
#[test]
fn side_by_side_designs_run_on_the_same_trials() {
    let mut cfg = ExperimentConfig::shipped();
    cfg.evaluation.trials = 12;
    let env = load_environment("random-three", &cfg).unwrap();
    let (a, b) = (common::designs::seeker(), common::designs::mixed());
    let pair = side_by_side(&cfg, &env, [&a, &b], 4).unwrap();
    assert_eq!(pair[0].shown.len(), 4);
    for (ta, tb) in pair[0].shown.iter().zip(&pair[1].shown) {
        assert_eq!(ta.blocks, tb.blocks);
        assert_eq!(ta.frames[0].pose, tb.frames[0].pose);
    }
    assert_ne!(pair[0].shown, pair[1].shown);
    assert_eq!(pair[0].fresh.trials, 12);
    let f = side_by_side_figure(&cfg, &pair, ["seeker", "mixed"], PathColoring::Time);
    assert_eq!(f.panels.len(), 2);
    assert!(
        f.panels[0].title.starts_with("seeker: 1 sensor, "),
        "{}",
        f.panels[0].title
    );
    assert!(
        f.panels[1].title.starts_with("mixed: 4 sensors, "),
        "{}",
        f.panels[1].title
    );
    let rate =
        |o: &hexevo::experiment::compare::Outcome| format!("{}/12 reached", o.fresh.successes);
    assert!(f.panels[0].title.contains(&rate(&pair[0])));
    // One design in every environment: a panel each, titled with its rate there.
    let envs = matrix_environments(&cfg).unwrap();
    let all = everywhere(&cfg, &envs, &a, 2).unwrap();
    let f = everywhere_figure(&cfg, &all, PathColoring::Time);
    assert_eq!(f.panels.len(), envs.len());
    for (p, o) in f.panels.iter().zip(&all) {
        assert!(p.title.starts_with(&o.env.name), "{}", p.title);
        assert!(p.title.contains(&rate(o)), "{}", p.title);
        assert_eq!(o.shown.len(), 2);
    }
}

/// The figures are PNGs of the asked size (real rendering); bad input is one line, exit 2.
#[test]
fn compare_draws_the_figures_and_rejects_bad_input() {
    let tmp = tempfile::tempdir().unwrap();
    let bits = common::designs::seeker().to_string();
    let other = common::designs::feelers().to_string();
    let all = tmp.path().join("all.png");
    hexevo_xdg()
        .args([
            "compare",
            "--chromosome",
            &bits,
            "--trials",
            "6",
            "--width",
            "900",
        ])
        .args(["--height", "700", "--out"])
        .arg(&all)
        .assert()
        .success();
    let img = image::open(&all).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (900, 700));
    let pair = tmp.path().join("pair.png");
    hexevo_xdg()
        .args(["compare", "--chromosome", &bits, "--with", &other])
        .args([
            "--env",
            "double-ridge",
            "--trials",
            "6",
            "--width",
            "800",
            "--out",
        ])
        .arg(&pair)
        .assert()
        .success();
    assert_eq!(
        image::open(&pair).unwrap().to_rgba8().dimensions(),
        (800, 700)
    );
    // Bad input: one line, exit 2, nothing written.
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["compare", "--chromosome", &bits, "--with", "nonsense"],
            "--with nonsense",
        ),
        (
            vec!["compare", "--chromosome", &bits, "--with", &other],
            "--env",
        ),
        (
            vec!["compare", "--chromosome", &bits, "--env", "open"],
            "--with",
        ),
        (
            vec!["compare", "--chromosome", &bits, "--trials", "0"],
            "--trials 0",
        ),
        (vec!["compare", "--chromosome", "0101"], "--chromosome"),
        (
            vec!["compare", "--chromosome", &bits, "--out", "x.jpg"],
            "x.jpg",
        ),
    ];
    for (args, needle) in cases {
        let out = hexevo_xdg()
            .args(&args)
            .assert()
            .code(2)
            .get_output()
            .clone();
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 2);
}
