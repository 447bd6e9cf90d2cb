//! The history's two pictures, made by the commands (issue 22): `hexevo lineage --out`
//! (the line of descent as designs, headless GPU: lavapipe in CI) and `hexevo plot
//! --morphology` (plotters, CPU), each in the light and the dark theme, against goldens
//! (`UPDATE_GOLDEN=1` rewrites them).

mod common;

use std::path::Path;
use std::process::Command;

fn hexevo(args: &[&str], run: &Path, out: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .args(args)
        .arg("--run")
        .arg(run)
        .arg("--out")
        .arg(out)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn the_lineage_tree_and_the_morphology_chart_in_both_themes() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    common::run::evolve(
        &run,
        &[
            "--env",
            "central-mountain",
            "--config",
            "tests/fixtures/small.toml",
            "--generations",
            "40",
        ],
    );
    for dark in [false, true] {
        let theme = if dark { "dark" } else { "light" };
        let tree = tmp.path().join(format!("tree-{theme}.png"));
        let chart = tmp.path().join(format!("morphology-{theme}.png"));
        let mut lineage = vec!["lineage", "--width", "1000"];
        let mut plot = vec!["plot", "--morphology", "--width", "900", "--height", "600"];
        if dark {
            lineage.push("--dark");
            plot.push("--dark");
        }
        hexevo(&lineage, &run, &tree);
        hexevo(&plot, &run, &chart);
        for (name, path) in [("lineage_tree", &tree), ("morphology", &chart)] {
            let img = image::open(path).unwrap().to_rgba8();
            if let Err(m) = common::golden::check(&format!("{name}_{theme}"), &img) {
                panic!("{m}");
            }
        }
    }
}
