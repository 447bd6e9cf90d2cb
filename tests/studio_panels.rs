//! The studio's panels driven headlessly with egui_kittest (no window, no GPU: the colony
//! view falls back to egui's painter): start, pause, step, selecting a sensor row.

use std::time::{Duration, Instant};

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use hexevo::app::worker::RunState;
use hexevo::app::{studio_from_args, Studio, StudioArgs};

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

/// The Save PNG path (the same offscreen renderer as `hexevo render`) on the headless
/// adapter: the studio's current view, after a step, as a 1024 x 1024 PNG.
#[test]
fn studio_export_writes_the_view_as_png() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    h.get_by_label("Step").click();
    step_until(&mut h, "one generation", |s| !s.summaries.is_empty());
    let ctx = hexevo::render::GpuContext::headless()
        .expect("a GPU adapter (lavapipe: mesa-vulkan-drivers)");
    let png = tmp.path().join("view.png");
    hexevo::app::studio::export_scene_png(&ctx, &h.state().scene(), &png, 1024).expect("export");
    let img = image::open(&png).expect("png").to_rgba8();
    assert_eq!(img.dimensions(), (1024, 1024));
    let first = *img.get_pixel(0, 0);
    assert!(
        img.pixels().filter(|p| **p != first).count() > 10_000,
        "the export is blank"
    );
}
