//! `hexevo sweep collect` draws each cell's morphology pooled over its seeds (issue 22 item
//! 4), from the runs' own `morphology.csv`: one figure per cell and environment, the pooled
//! rows being the runs' counts summed.

use std::path::Path;

use hexevo::experiment::history::{parse_morphology, pooled, MORPHOLOGY_FILE};

mod common;

/// Runs `hexevo ARGS LAST` to its end.
fn hexevo(args: &[&str], last: &Path) -> std::process::Output {
    common::cli::hexevo().args(args).arg(last).output().unwrap()
}

#[test]
fn sweep_collect_draws_each_cells_morphology_pooled_over_seeds() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = tmp.path().join("plan.toml");
    std::fs::write(
        &plan,
        "name = \"m\"\nenvironments = [\"central-mountain\"]\nseeds = \"1..2\"\n\
         generations = 6\npopulation = 16\n[grid]\n\"sensors.light_spread_deg\" = [15.0, 45.0]\n",
    )
    .unwrap();
    let dir = tmp.path().join("sweep");
    let o = hexevo(
        &[
            "sweep",
            "run",
            "--jobs",
            "1",
            "--out",
            dir.to_str().unwrap(),
        ],
        &plan,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // One run without its history (a folder older than it): left out, said once.
    let tasks: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sweep.json")).unwrap()).unwrap();
    let tasks = tasks["tasks"].as_array().unwrap().clone();
    let old = dir.join(tasks[3]["dir"].as_str().unwrap());
    std::fs::remove_file(old.join(MORPHOLOGY_FILE)).unwrap();
    std::fs::remove_file(old.join("lineage.csv")).unwrap();
    let o = hexevo(&["sweep", "collect"], &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.matches("no morphology drawn").count(), 1, "{err}");
    for cell in ["light_spread_deg-15", "light_spread_deg-45"] {
        let png = dir
            .join("figures")
            .join(format!("{cell}-morphology-central-mountain.png"));
        let img = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
        assert_eq!((img.width(), img.height()), (1200, 800));
    }
    // The pooled rows are the runs' counts summed.
    let rows: Vec<_> = tasks[..2]
        .iter()
        .map(|t| {
            let p = dir.join(t["dir"].as_str().unwrap()).join(MORPHOLOGY_FILE);
            parse_morphology(&std::fs::read_to_string(&p).unwrap(), "m", 16).unwrap()
        })
        .collect();
    assert_eq!(tasks[0]["cell"], tasks[1]["cell"]);
    let p = pooled(&rows);
    assert_eq!(p.len(), 6);
    for g in 0..6 {
        for s in 0..12 {
            assert_eq!(
                p[g].morphology.on[s],
                rows[0][g].morphology.on[s] + rows[1][g].morphology.on[s]
            );
        }
    }
}
