use std::path::Path;

use super::*;
use crate::error::Result;

fn plan(text: &str) -> Result<SweepPlan> {
    SweepPlan::parse(text, "p.toml", Path::new("."))
}

#[test]
fn seeds_ranges_and_lists() {
    let v = |s: &str| -> toml::Value {
        format!("x = {s}").parse::<toml::Table>().unwrap()["x"].clone()
    };
    assert_eq!(parse_seeds(&v("\"1..3\""), "p").unwrap(), vec![1, 2, 3]);
    assert_eq!(parse_seeds(&v("\"4..=4\""), "p").unwrap(), vec![4]);
    assert_eq!(parse_seeds(&v("[5, 2]"), "p").unwrap(), vec![5, 2]);
    for bad in [
        "\"3..1\"",
        "\"a..b\"",
        "[]",
        "[1, 1]",
        "[-1]",
        "\"0..100000\"",
        "2",
    ] {
        let e = parse_seeds(&v(bad), "p").unwrap_err().to_string();
        assert!(
            e.starts_with("p: `seeds`") && !e.contains('\n'),
            "{bad}: {e}"
        );
    }
}

#[test]
fn cells_are_every_combination_with_readable_ids() {
    let p = plan(
        "environments = [\"open\"]\nseeds = [1]\ngenerations = 3\n[grid]\n\"sensors.light_spread_deg\" = [15.0, 30]\n\"profiles.paper.gait_noise_s\" = [0.2]\n",
    )
    .unwrap();
    let s = p.resolve().unwrap();
    let ids: Vec<&str> = s.cells.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "gait_noise_s=0.2,light_spread_deg=15",
            "gait_noise_s=0.2,light_spread_deg=30"
        ]
    );
    assert_eq!(s.cells[1].config.sensors.light_spread_deg, 30.0);
    assert_eq!(s.cells[0].config.ga.generations, 3);
    assert_eq!(s.list.tasks.len(), 2);
    assert_eq!(
        s.list.tasks[1].dir,
        "cells/gait_noise_s=0.2,light_spread_deg=30/open/seed-1"
    );
    // The hash identifies the resolved plan.
    let again = p.resolve().unwrap();
    assert_eq!(again.list.plan_hash, s.list.plan_hash);
    let other = plan("environments = [\"open\"]\nseeds = [2]\ngenerations = 3\n")
        .unwrap()
        .resolve()
        .unwrap();
    assert_ne!(other.list.plan_hash, s.list.plan_hash);
    assert_eq!(other.cells[0].id, "base");
}

#[test]
fn bad_grid_keys_use_the_configs_own_errors() {
    let err = |t: &str| plan(t).and_then(|p| p.resolve()).unwrap_err().to_string();
    let head = "environments = [\"open\"]\nseeds = [1]\n";
    assert_eq!(
        err(&format!("{head}[grid]\n\"sensors.bogus\" = [1.0]\n")),
        "p.toml [grid]: unknown key `sensors.bogus`"
    );
    assert_eq!(
        err(&format!(
            "{head}[grid]\n\"sensors.light_spread_deg\" = [\"wide\"]\n"
        )),
        "p.toml [grid]: `sensors.light_spread_deg` is a string, expected a number"
    );
    assert!(err(&format!("{head}[grid]\n")).contains("[grid] is empty"));
    assert!(err(&format!("{head}[grid]\n\"ga.population\" = []\n"))
        .contains("expected at least one value"));
    assert!(err(&format!("{head}colour = 1\n")).contains("unknown key `colour`"));
    assert!(err("seeds = [1]\n").contains("`environments`"));
    let many =
        format!(
        "environments = [\"open\"]\nseeds = \"1..1000\"\n[grid]\n\"sensors.light_spread_deg\" = [{}]\n",
        (1..=100).map(|i| i.to_string()).collect::<Vec<_>>().join(",")
    );
    assert!(err(&many).contains("100000 tasks"), "{}", err(&many));
}

#[test]
fn a_grid_takes_every_config_key_and_refuses_the_plans_own() {
    // Keys a run's config.toml leaves at their defaults are grid keys like any other.
    let p = plan(
        "environments = [\"open\"]\nseeds = [1]\n[grid]\n\"ga.elite\" = [\"keep\", \"reevaluate\"]\n\"fitness.combine\" = [\"min\"]\n",
    )
    .unwrap();
    let s = p.resolve().unwrap();
    assert_eq!(s.cells.len(), 2);
    let elites: Vec<String> = s
        .cells
        .iter()
        .map(|c| {
            toml::Value::try_from(c.config.ga.elite)
                .unwrap()
                .to_string()
        })
        .collect();
    assert_eq!(elites, ["\"keep\"", "\"reevaluate\""]);
    assert!(s
        .cells
        .iter()
        .all(|c| c.config.to_toml().contains("combine = \"min\"")));
    // A plan's own keys are refused in [grid], with one line naming the plan's key.
    let err = |t: &str| plan(t).and_then(|p| p.resolve()).unwrap_err().to_string();
    for (key, own) in [
        ("seed", "seeds"),
        ("generations", "generations"),
        ("ga.generations", "generations"),
        ("population", "population"),
        ("ga.population", "population"),
    ] {
        let e = err(&format!(
            "environments = [\"open\"]\nseeds = [1]\n[grid]\n\"{key}\" = [4]\n"
        ));
        assert!(
            e.starts_with(&format!(
                "p.toml: [grid] `{key}`: not a grid key; the plan's own `{own}`"
            )) && !e.contains('\n'),
            "{key}: {e}"
        );
    }
}

#[test]
fn bootstrap_interval_brackets_the_mean() {
    let v = [1.0, 2.0, 3.0, 4.0, 10.0];
    let [m, lo, hi] = mean_with_interval(&v, 7);
    assert_eq!(m, 4.0);
    assert!(lo < m && m < hi && lo >= 1.0 && hi <= 10.0, "{lo} {hi}");
    assert_eq!(mean_with_interval(&v, 7), [m, lo, hi]);
    assert_eq!(mean_with_interval(&[3.0], 1), [3.0; 3]);
}
