//! The history's two pictures, made by the commands (issue 22): `hexevo lineage --out`
//! (the line of descent as designs, headless GPU: lavapipe in CI) and `hexevo plot
//! --morphology` (plotters, CPU), each in the light and the dark theme, against goldens
//! (`UPDATE_GOLDEN=1` rewrites them).

mod common;

use std::path::Path;

/// Runs `hexevo ARGS --run RUN --out OUT` to success.
fn draw(args: &[&str], run: &Path, out: &Path) {
    common::cli::hexevo()
        .args(args)
        .arg("--run")
        .arg(run)
        .arg("--out")
        .arg(out)
        .assert()
        .success();
}

#[test]
fn the_lineage_tree_and_the_morphology_chart_in_both_themes() {
    let tmp = tempfile::tempdir().unwrap();
    let run = common::run::small_run(tmp.path(), 40);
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
        draw(&lineage, &run, &tree);
        draw(&plot, &run, &chart);
        for (name, path) in [("lineage_tree", &tree), ("morphology", &chart)] {
            let img = image::open(path).unwrap().to_rgba8();
            if let Err(m) = common::golden::check(&format!("{name}_{theme}"), &img) {
                panic!("{m}");
            }
        }
    }
}

#[test]
fn the_line_of_descent_plays_as_an_animation() {
    let tmp = tempfile::tempdir().unwrap();
    let run = common::run::small_run(tmp.path(), 6);
    let run_lineage = |extra: &[&str]| {
        common::cli::hexevo()
            .arg("lineage")
            .arg("--run")
            .arg(&run)
            .args(extra)
            .output()
            .unwrap()
    };
    let gif = tmp.path().join("descent.gif");
    let o = run_lineage(&["--animate", gif.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // One frame per step that changed the design, the first and the last.
    let json = run_lineage(&["--json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let steps = v["key_steps"].as_array().unwrap().len();
    use image::AnimationDecoder;
    let d = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
        std::fs::File::open(&gif).unwrap(),
    ))
    .unwrap();
    let frames = d.into_frames().collect_frames().unwrap();
    assert_eq!(frames.len(), steps.min(60));
    assert_eq!(frames[0].buffer().dimensions(), (400, 400));
    // A name that is no animation: one line, exit 2, nothing written.
    let bad = tmp.path().join("descent.txt");
    let o = run_lineage(&["--animate", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("expected FILE.gif"), "{err}");
    assert!(o.stdout.is_empty() && !bad.exists());
}
