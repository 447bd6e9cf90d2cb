//! `hexevo render` and `hexevo plot` write PNGs of the asked size; the scene built from
//! simulation data holds the right blocks, cones and paths. The GPU tests run on whatever
//! adapter wgpu finds (lavapipe in CI) and fail, not skip, when there is none.

mod common;

use common::cli::hexevo_xdg;
use common::pixels::{assert_colony, colony};
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::Chromosome;
use hexevo::render::build::{build_scene, SceneInput};
use hexevo::render::colony::{drawn_block, SensorShape};
use hexevo::sim::SensorKind as RKind;
use hexevo::sim::{record_trial, TrialKey, TrialOptions};

/// Front UV sensor (slot 8) at angle 10, range gene 20; front-left feeler (slot 0) at 330.
fn design_bits() -> String {
    let mut c = Chromosome::default();
    c.set_bit(8, true);
    c.set_value(12 + 9 * 8, 12 + 9 * 9, 10);
    c.set_value(140, 145, 20);
    c.set_bit(0, true);
    c.set_value(12, 21, 330);
    c.set_value(208, 212, 14);
    c.to_string()
}

fn png_size(path: &std::path::Path) -> (u32, u32) {
    let img = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (img.width(), img.height())
}

#[test]
fn scene_from_a_trial_has_its_blocks_cones_and_path() {
    let cfg = ExperimentConfig::shipped();
    let world = cfg.world();
    let env = load_environment("central-mountain", &cfg).unwrap();
    let c = Chromosome::parse(&design_bits()).unwrap();
    let design = c.decode();
    let profile = cfg.noise_profile("paper").unwrap().clone();
    let opts = TrialOptions::training(&profile);
    let t = record_trial(&world, &env, &design, &TrialKey::fresh(5, 0), &opts);
    let trials = [t.clone()];
    let scene = build_scene(
        &SceneInput::new(&world, &env.blocks)
            .trials(&trials)
            .design(Some(&design)),
    );
    // The blocks as placed in that trial (jittered), not the nominal ones.
    assert_eq!(scene.blocks.len(), 8);
    for (b, sb) in t.blocks.iter().zip(&scene.blocks) {
        let (center, side) = drawn_block(sb);
        assert!(
            (center.x as f64 - b.center.x).abs() < 1e-4
                && (center.y as f64 - b.center.y).abs() < 1e-4
        );
        assert_eq!(side, 30.0);
    }
    assert_ne!(scene.blocks[0].center.x, env.blocks[0][0], "jittered");
    // The path has every point of the trajectory, in colony coordinates.
    let path = scene.paths.last().expect("a path");
    assert_eq!(path.points.len(), t.frames.len());
    for (p, f) in path.points.iter().zip(&t.frames) {
        assert!(
            (p.x as f64 - f.pose.pos.x).abs() < 1e-3 && (p.y as f64 - f.pose.pos.y).abs() < 1e-3
        );
    }
    // The robot at the start with one cone (range 14 * 20, spread 30, angle 10) and a feeler.
    let robot = &scene.robots[0];
    assert!((robot.pos().x as f64 - t.frames[0].pose.pos.x).abs() < 1e-4);
    assert_eq!(robot.sensors.len(), 2);
    let cone = robot
        .sensors
        .iter()
        .find(|s| s.kind == RKind::Uv)
        .expect("uv cone");
    match cone.shape {
        SensorShape::Cone {
            mount,
            angle_deg,
            range,
            spread_deg,
        } => {
            assert_eq!((mount.x, mount.y), (15.0, 0.0));
            assert_eq!((angle_deg, range, spread_deg), (10.0, 280.0, 30.0));
        }
        _ => panic!("not a cone"),
    }
    let feeler = robot
        .sensors
        .iter()
        .find(|s| s.kind == RKind::Tactile)
        .expect("feeler");
    match feeler.shape {
        SensorShape::Feeler { start, end } => {
            assert_eq!((start.x, start.y), (15.0, -15.0));
            assert!(((end - start).length() - 25.0).abs() < 1e-4);
        }
        _ => panic!("not a feeler"),
    }
    // Lights: IR and the UV goal with its radius.
    assert_eq!(scene.lights.len(), 2);
    assert!(scene.lights.iter().any(|l| l.goal_radius == Some(15.0)));
}

#[test]
fn render_and_plot_write_pngs_of_the_asked_size() {
    let tmp = tempfile::tempdir().unwrap();
    let bits = design_bits();
    let one = tmp.path().join("one.png");
    hexevo_xdg()
        .args([
            "render",
            "--chromosome",
            &bits,
            "--env",
            "double-ridge",
            "--width",
            "480",
            "--height",
            "400",
            "--out",
        ])
        .arg(&one)
        .assert()
        .success();
    assert_eq!(png_size(&one), (480, 400));
    let run = tmp.path().join("run");
    common::run::evolve(
        &run,
        &[
            "--env",
            "central-mountain",
            "--config",
            "tests/fixtures/small.toml",
            // Enough generations for a best design that walks out of the start area.
            "--generations",
            "24",
        ],
    );
    let f7 = tmp.path().join("f7.png");
    hexevo_xdg()
        .args(["render", "--figure", "7", "--run"])
        .arg(&run)
        .args(["--width", "800", "--height", "440", "--out"])
        .arg(&f7)
        .assert()
        .success();
    assert_eq!(png_size(&f7), (800, 440));
    let g = tmp.path().join("g2.png");
    hexevo_xdg()
        .args(["render", "--run"])
        .arg(&run)
        .args([
            "--generation",
            "2",
            "--trials",
            "2",
            "--width",
            "400",
            "--height",
            "400",
            "--out",
        ])
        .arg(&g)
        .assert()
        .success();
    assert_eq!(png_size(&g), (400, 400));
    // The same design, trials and size coloured by gait: the paths change colour, nothing
    // else moves.
    let gait = tmp.path().join("gait.png");
    hexevo_xdg()
        .args(["render", "--run"])
        .arg(&run)
        .args([
            "--generation",
            "2",
            "--trials",
            "2",
            "--color-by",
            "gait",
            "--width",
            "400",
            "--height",
            "400",
            "--out",
        ])
        .arg(&gait)
        .assert()
        .success();
    assert_eq!(png_size(&gait), (400, 400));
    let (gi, ti) = (
        image::open(&gait).unwrap().to_rgba8(),
        image::open(&g).unwrap().to_rgba8(),
    );
    let c = colony(&ti, (0, 0, 400, 400));
    let (x0, y0, x1, y1) = c.floor;
    let changed = (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .filter(|&(x, y)| common::golden::pixel_error(gi.get_pixel(x, y), ti.get_pixel(x, y)) > 48)
        .count();
    assert!(
        changed >= 100,
        "--color-by gait changed only {changed} pixels of the colony"
    );
    let plot = tmp.path().join("plot.png");
    hexevo_xdg()
        .args(["plot", "--run"])
        .arg(&run)
        .args(["--width", "500", "--height", "300", "--out"])
        .arg(&plot)
        .assert()
        .success();
    assert_eq!(png_size(&plot), (500, 300));
    // The design figure shows the double ridge's blocks, the goal, the IR light and the path
    // where they are in the colony; so does each panel of Fig. 7.
    let img = image::open(&one).unwrap().to_rgba8();
    assert_colony(&colony(&img, (0, 0, 480, 400)), 8, "render --chromosome");
    let f7 = image::open(&f7).unwrap().to_rgba8();
    assert_colony(&colony(&f7, (0, 0, 400, 440)), 8, "Fig. 7 training panel");
    assert_colony(
        &colony(&f7, (400, 0, 800, 440)),
        8,
        "Fig. 7 reality-gap panel",
    );
}

#[test]
fn paper_folder_figures_and_curves() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    // A two-environment plan keeps this quick.
    let cfg = tmp.path().join("tiny.toml");
    std::fs::write(
        &cfg,
        "[paper_experiment.quick]\nenvironments = [\"central-mountain\", \"open\"]\nseeds = [1]\ngenerations = 4\npopulation = 16\ntrials = 5\n",
    )
    .unwrap();
    hexevo_xdg()
        .args(["paper", "--quick", "--config"])
        .arg(&cfg)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    for f in ["fig6.png", "fig7.png", "curves.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("![") && md.contains("(fig6.png)"));
    // Fig. 6: one panel per environment (central-mountain's 8 blocks, open's none), each
    // with the goal, the IR light and paths from the start area. Fig. 7: the design in
    // both worlds.
    let f6img = image::open(out.join("fig6.png")).unwrap().to_rgba8();
    let (w, h) = f6img.dimensions();
    assert_colony(
        &colony(&f6img, (0, 0, w / 2, h)),
        8,
        "fig6 central-mountain",
    );
    let open = colony(&f6img, (w / 2, 0, w, h));
    assert_colony(&open, 0, "fig6 open");
    // Less than half a block of grey (anti-aliased outlines are grey too).
    assert!(
        open.block_pixels < 600,
        "the open colony shows blocks: {open:?}"
    );
    let f7img = image::open(out.join("fig7.png")).unwrap().to_rgba8();
    let (w, h) = f7img.dimensions();
    assert_colony(&colony(&f7img, (0, 0, w / 2, h)), 8, "fig7 training");
    assert_colony(&colony(&f7img, (w / 2, 0, w, h)), 8, "fig7 reality-gap");
    let f6 = tmp.path().join("f6.png");
    hexevo_xdg()
        .args(["render", "--figure", "6", "--paper"])
        .arg(&out)
        .args(["--width", "600", "--height", "400", "--out"])
        .arg(&f6)
        .assert()
        .success();
    assert_eq!(png_size(&f6), (600, 400));
    let c = tmp.path().join("c.png");
    hexevo_xdg()
        .args(["plot", "--paper"])
        .arg(&out)
        .args(["--out"])
        .arg(&c)
        .assert()
        .success();
    assert_eq!(png_size(&c), (1200, 800));
}

#[test]
fn bad_render_arguments_get_clear_errors() {
    let bits = design_bits();
    let check = |args: &[&str], needle: &str| {
        let out = hexevo_xdg()
            .args(args)
            .assert()
            .code(2)
            .get_output()
            .clone();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{err:?} lacks {needle:?}");
    };
    check(
        &[
            "render",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--out",
            "x.jpg",
        ],
        "expected a .png",
    );
    check(
        &[
            "render",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--width",
            "0",
            "--out",
            "x.png",
        ],
        "--width 0",
    );
    check(
        &[
            "render",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--height",
            "100000",
            "--out",
            "x.png",
        ],
        "--height 100000",
    );
    check(
        &["render", "--chromosome", &bits, "--out", "x.png"],
        "--env NAME|FILE is required",
    );
    check(
        &[
            "render",
            "--figure",
            "6",
            "--paper",
            "/nonexistent",
            "--out",
            "x.png",
        ],
        "not a `hexevo paper` folder",
    );
    check(
        &[
            "render",
            "--figure",
            "5",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--out",
            "x.png",
        ],
        "invalid value",
    );
    check(
        &[
            "render",
            "--chromosome",
            "0",
            "--env",
            "open",
            "--out",
            "x.png",
        ],
        "expected 212",
    );
    check(
        &["plot", "--run", "/nonexistent", "--out", "x.png"],
        "not a run folder",
    );
    check(
        &[
            "render",
            "--chromosome",
            &bits,
            "--env",
            "open",
            "--trials",
            "0",
            "--out",
            "x.png",
        ],
        "--trials 0",
    );
    assert!(!std::path::Path::new("x.png").exists());
}
