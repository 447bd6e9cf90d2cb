//! The studio's panels driven headlessly with egui_kittest: start, pause, step, the
//! Experiment panel, the run browser, the export, the view's fit, legends and glyphs. Most
//! tests draw the colony with egui's painter; `studio_wgpu_view_*` draws it with the wgpu
//! colony view (lavapipe), as the window does.

use std::sync::Arc;
use std::time::{Duration, Instant};

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use hexevo::app::studio::Shown;
use hexevo::app::worker::RunState;
use hexevo::app::{studio_from_args, Studio, StudioArgs};
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::Chromosome;
use hexevo::sim::{Pose, SensorGene, TrialOptions};

fn harness(out: &std::path::Path) -> Harness<'static, Studio> {
    let args = StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(out.to_path_buf()),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio");
    studio.connect(|| {}).expect("worker");
    Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), studio)
}

/// Steps the UI until `done` (drains the worker's events each frame), or panics.
fn step_until(h: &mut Harness<'static, Studio>, what: &str, done: impl Fn(&Studio) -> bool) {
    let t0 = Instant::now();
    while !done(h.state()) {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
}

#[test]
fn studio_panels_step_start_pause() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("run");
    let mut h = harness(&out);
    h.step();
    assert_eq!(h.state().state, RunState::Idle);
    assert!(h.state().shown.is_none());

    h.get_by_label("Step").click();
    h.step();
    step_until(&mut h, "one generation", |s| {
        s.summaries.len() == 1 && s.state == RunState::Paused
    });
    // The view shows generation 0's best, with its recorded trials.
    let shown = h.state().shown.clone().expect("a design is shown");
    assert_eq!(shown.generation, Some(0));
    assert_eq!(shown.trials.len(), 3);
    assert_eq!(h.state().run_dir.as_deref(), Some(out.as_path()));

    h.get_by_label("Resume").click();
    h.step();
    step_until(&mut h, "running", |s| s.state == RunState::Running);
    step_until(&mut h, "a second generation", |s| s.summaries.len() >= 2);
    h.get_by_label("Pause").click();
    h.step();
    step_until(&mut h, "paused", |s| s.state == RunState::Paused);
    let n = h.state().summaries.len();
    std::thread::sleep(Duration::from_millis(500));
    h.step();
    assert_eq!(h.state().summaries.len(), n, "no generation after a pause");
    let csv = std::fs::read_to_string(out.join("generations.csv")).expect("csv");
    assert_eq!(csv.lines().count(), n + 1);
}

#[test]
fn studio_panels_start_then_select_sensor_row() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    h.step();
    h.get_by_label("Start").click();
    h.step();
    step_until(&mut h, "a design", |s| s.shown.is_some());
    h.get_by_label("Stop").click();
    h.step();
    step_until(&mut h, "stopped", |s| s.state == RunState::Stopped);

    assert_eq!(h.state().selected_slot, None);
    h.get_by_label("7").click();
    h.step();
    assert_eq!(h.state().selected_slot, Some(7));
    // Selecting it again clears the selection.
    h.get_by_label("7").click();
    h.step();
    assert_eq!(h.state().selected_slot, None);

    // The theme toggle.
    assert!(h.state().dark);
    h.get_by_label("Light theme").click();
    h.step();
    assert!(!h.state().dark);
}

#[test]
fn studio_panels_open_a_cli_run_read_only() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let cli = tmp.path().join("cli");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .args([
            "evolve",
            "--env",
            "open",
            "--seed",
            "3",
            "--generations",
            "2",
            "--out",
        ])
        .arg(&cli)
        .output()
        .expect("run hexevo evolve");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut h = harness(&tmp.path().join("run"));
    h.step();
    h.state_mut().open_run(&cli).expect("open run");
    h.step();
    let s = h.state();
    let shown = s.shown.as_ref().expect("best.txt shown");
    assert!(shown.label.starts_with("best.txt"));
    assert_eq!(shown.trials.len(), 3);
    // Nothing was written into the browsed folder.
    assert!(!cli.join("view.png").exists());
    // A generation picked on the plot.
    h.state_mut().show_generation(0);
    assert_eq!(h.state().shown.as_ref().and_then(|s| s.generation), Some(0));
}

/// A design whose light cones reach far past the walls from the start: a UV sensor on the
/// front side looking forward and an IR sensor on the back side looking back, both at the
/// longest range, shown at the start of a trial from (40, 150) heading +x.
fn far_reaching_shown() -> Shown {
    let mut c = Chromosome::parse(&"0".repeat(hexevo::ga::BITS)).expect("bits");
    let mut d = c.decode();
    d.sensors[8] = SensorGene {
        enabled: true,
        angle_deg: 0,
        range_code: 31,
        gait: 0,
    };
    d.sensors[6] = SensorGene {
        enabled: true,
        angle_deg: 180,
        range_code: 31,
        gait: 0,
    };
    c = Chromosome::encode(&d);
    let cfg = ExperimentConfig::load(None).expect("config");
    let env = load_environment("open", &cfg).expect("env");
    let profile = cfg.noise_profile(&cfg.profile).expect("profile");
    let opts = TrialOptions {
        profile,
        jitter: false,
        start: Some(Pose {
            pos: glam::DVec2::new(40.0, 150.0),
            heading: 0.0,
        }),
        steps: Some(5),
    };
    let trials = hexevo::sim::trial::record_fresh(&cfg.world(), &env, &d, &opts, 1, 1);
    Shown {
        label: "hand-made".into(),
        generation: None,
        chromosome: c,
        design: d,
        fitness: None,
        trials: Arc::new(trials),
    }
}

/// Item 10: the studio's colony scene clips its sensor cones at the walls, as the figures
/// do (one clipping code path, `render::build::clip_to_walls`): rendered by the wgpu
/// renderer, nothing but the surround colour lies outside the walls, in both themes.
#[test]
fn studio_cones_are_clipped_at_the_walls() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let args = StudioArgs {
        env: Some("open".into()),
        seed: Some(1),
        out: Some(tmp.path().join("run")),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio");
    studio.shown = Some(far_reaching_shown());
    studio.replay.playing = false;
    let ctx = hexevo::render::GpuContext::headless()
        .expect("a GPU adapter (lavapipe: mesa-vulkan-drivers)");
    for dark in [true, false] {
        studio.dark = dark;
        let scene = studio.scene();
        assert!(
            !scene.robots.is_empty() && scene.robots[0].sensors.len() == 2,
            "the robot carries the two cones"
        );
        let surround = hexevo::render::theme::surround(dark);
        let mut off = hexevo::render::Offscreen::new(&ctx);
        off.clear = surround;
        let (w, h) = (900u32, 500u32);
        let img = off.render_scene(&scene, w, h).expect("render");
        let vp = hexevo::render::Viewport::full(w, h);
        let wall = scene.floor.as_ref().map_or(0.0, |f| f.wall_thickness);
        let inside = scene.colony.expand(wall + 1.5);
        let want = surround.to_rgba8();
        let mut outside = 0;
        let mut wrong = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let q = scene
                    .camera
                    .to_scene(glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5), &vp);
                if inside.contains(q) {
                    continue;
                }
                outside += 1;
                let p = img.get_pixel(x, y).0;
                if (0..3).any(|i| (p[i] as i32 - want[i] as i32).abs() > 3) {
                    wrong.push((x, y, p));
                }
            }
        }
        assert!(outside > 50_000, "the view shows the surround ({outside} px)");
        assert!(
            wrong.is_empty(),
            "dark={dark}: {} pixels outside the walls are not the surround colour {want:?}, e.g. {:?}",
            wrong.len(),
            &wrong[..wrong.len().min(5)]
        );
    }
}
