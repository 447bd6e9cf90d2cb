//! The studio's panels driven headlessly with egui_kittest: start, pause, step, the
//! Experiment panel, the run browser, the export, the view's fit, legends and glyphs. Most
//! tests draw the colony with egui's painter; `studio_wgpu_view_*` draws it with the wgpu
//! colony view (lavapipe), as the window does.

use std::sync::Arc;
use std::time::Duration;

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
mod common;

use common::studio::{all_texts, has_text, step_until};

use hexevo::app::replay::Shown;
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

#[test]
fn studio_panels_step_start_pause() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("run");
    let mut h = harness(&out);
    h.step();
    assert_eq!(h.state().live().state, RunState::Idle);
    assert!(h.state().shown().is_none());

    h.get_by_label("Step").click();
    h.step();
    step_until(&mut h, "one generation", |s| {
        s.live().summaries.len() == 1 && s.live().state == RunState::Paused
    });
    // The view shows generation 0's best, with its recorded trials.
    let shown = h.state().shown().cloned().expect("a design is shown");
    assert_eq!(shown.generation, Some(0));
    assert_eq!(shown.trials.len(), 3);
    assert_eq!(h.state().live().run_dir.as_deref(), Some(out.as_path()));

    h.get_by_label("Resume").click();
    h.step();
    step_until(&mut h, "running", |s| s.live().state == RunState::Running);
    step_until(&mut h, "a second generation", |s| {
        s.live().summaries.len() >= 2
    });
    h.get_by_label("Pause").click();
    h.step();
    step_until(&mut h, "paused", |s| s.live().state == RunState::Paused);
    let n = h.state().live().summaries.len();
    std::thread::sleep(Duration::from_millis(500));
    h.step();
    assert_eq!(
        h.state().live().summaries.len(),
        n,
        "no generation after a pause"
    );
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
    step_until(&mut h, "a design", |s| s.shown().is_some());
    h.get_by_label("Stop").click();
    h.step();
    step_until(&mut h, "stopped", |s| s.live().state == RunState::Stopped);

    assert_eq!(h.state().selected_slot(), None);
    h.get_by_label("7").click();
    h.step();
    assert_eq!(h.state().selected_slot(), Some(7));
    // Selecting it again clears the selection.
    h.get_by_label("7").click();
    h.step();
    assert_eq!(h.state().selected_slot(), None);

    // The theme toggle.
    assert!(h.state().dark());
    h.get_by_label("Light theme").click();
    h.step();
    assert!(!h.state().dark());
}

#[test]
fn studio_panels_open_a_cli_run_read_only() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let cli = tmp.path().join("cli");
    common::run::evolve(
        &cli,
        &["--env", "open", "--seed", "3", "--generations", "2"],
    );
    let before = snapshot(&cli);
    let live = tmp.path().join("run");
    let mut h = harness(&live);
    h.step();
    h.state_mut().open_run(&cli).expect("open run");
    for _ in 0..5 {
        h.step();
    }
    h.step();
    let s = h.state();
    let shown = s.shown().expect("the final best shown");
    assert!(
        shown.label.starts_with("generation 1 best (best.txt)"),
        "{}",
        shown.label
    );
    assert_eq!(shown.trials.len(), 3);
    // A generation picked on the plot.
    h.state_mut()
        .apply(hexevo::app::Action::ShowGeneration(0), None);
    h.step();
    assert_eq!(h.state().shown().and_then(|s| s.generation), Some(0));
    // Nothing was written: not into the browsed folder (every file, byte for byte), and
    // the live run's folder was not even created.
    assert_eq!(
        snapshot(&cli),
        before,
        "browsing wrote into the browsed folder"
    );
    assert!(!live.exists(), "browsing created the live run's folder");
}

/// A design whose light cones reach far past the walls from the start: a UV sensor on the
/// front side looking forward and an IR sensor on the back side looking back, both at the
/// longest range, shown at the start of a trial from (40, 150) heading +x.
fn far_reaching_shown() -> Shown {
    far_reaching_shown_with(5)
}

fn far_reaching_shown_with(steps: u32) -> Shown {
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
        jitter: false,
        start: Some(Pose {
            pos: glam::DVec2::new(40.0, 150.0),
            heading: 0.0,
        }),
        steps: Some(steps),
        ..TrialOptions::training(profile)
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
    studio.apply(
        hexevo::app::Action::ShowDesign(Box::new(far_reaching_shown())),
        None,
    );
    studio.apply(
        hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::SetPlaying(false)),
        None,
    );
    let ctx = hexevo::render::GpuContext::headless()
        .expect("a GPU adapter (lavapipe: mesa-vulkan-drivers)");
    for (dark, (w, h), px_scale) in [
        (true, (900u32, 500u32), 1.0f32),
        (false, (900, 500), 1.0),
        (true, (771, 409), 1.5),
        (true, (500, 900), 2.0),
    ] {
        studio.apply(hexevo::app::Action::SetDark(dark), None);
        let scene = studio.scene();
        assert!(
            !scene.robots.is_empty() && scene.robots[0].sensors.len() == 2,
            "the robot carries the two cones"
        );
        let surround = hexevo::render::theme::surround(dark);
        let mut off = hexevo::render::Offscreen::new(&ctx);
        off.clear = surround;
        let vp = hexevo::render::Viewport::full(w, h).with_px_scale(px_scale);
        let img = off
            .render_layers(
                w,
                h,
                &[hexevo::render::Layer {
                    scene: &scene,
                    viewport: vp,
                }],
            )
            .expect("render");
        let inside = scene.colony.expand(scene.wall_thickness() + 1.5);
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
        assert!(
            outside > 40_000,
            "the view shows the surround ({outside} px)"
        );
        assert!(
            wrong.is_empty(),
            "dark={dark}: {} pixels outside the walls are not the surround colour {want:?}, e.g. {:?}",
            wrong.len(),
            &wrong[..wrong.len().min(5)]
        );
    }
}

fn harness_sized(
    out: &std::path::Path,
    env: &str,
    size: [f32; 2],
    ppp: f32,
) -> Harness<'static, Studio> {
    let args = StudioArgs {
        env: Some(env.into()),
        seed: Some(1),
        out: Some(out.to_path_buf()),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio");
    studio.connect(|| {}).expect("worker");
    Harness::builder()
        .with_size(size)
        .with_pixels_per_point(ppp)
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), studio)
}

/// Every file under `dir` with its length and a hash of its bytes (what "nothing was
/// written" compares).
fn snapshot(dir: &std::path::Path) -> Vec<(std::path::PathBuf, usize, u64)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read dir") {
            let p = e.expect("entry").path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let bytes = std::fs::read(&p).expect("read");
                // FNV-1a: enough to see a changed file.
                let hash = bytes.iter().fold(0xcbf29ce484222325u64, |h, &b| {
                    (h ^ b as u64).wrapping_mul(0x100000001b3)
                });
                out.push((p, bytes.len(), hash));
            }
        }
    }
    out.sort();
    out
}

/// Item 1: at the default camera the colony with its walls lies inside the view, centred,
/// filling it, at several window sizes, scale factors and UI zooms (Ctrl + on a 1280 x 800
/// window = fewer points at a higher pixels-per-point, as eframe does); the replay controls
/// stay on screen; the camera and the view stay put while a trial replays.
#[test]
fn studio_view_fits_the_colony_at_any_size_scale_and_zoom() {
    let tmp = tempfile::tempdir().expect("tempdir");
    // (window in physical pixels, scale factor, zoom)
    let cases = [
        ([1280.0, 800.0], 1.0, 1.0),
        ([1280.0, 800.0], 1.0, 1.5),
        ([1280.0, 800.0], 1.0, 2.0),
        ([1280.0, 800.0], 2.0, 1.0),
        ([800.0, 560.0], 1.0, 1.0),
        ([800.0, 560.0], 1.25, 1.2),
        ([1920.0, 1080.0], 1.5, 1.5),
        ([1000.0, 1000.0], 1.0, 1.0),
    ];
    for (k, (px, scale, zoom)) in cases.into_iter().enumerate() {
        let ppp: f32 = scale * zoom;
        let size = [px[0] / ppp, px[1] / ppp];
        let what = format!("{px:?} px at scale {scale}, zoom {zoom}");
        let mut h = harness_sized(&tmp.path().join(format!("run{k}")), "open", size, ppp);
        let mut shown = far_reaching_shown_steps("open", 120);
        shown.label = "hand-made".into();
        h.state_mut()
            .apply(hexevo::app::Action::ShowDesign(Box::new(shown)), None);
        h.state_mut().apply(
            hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::SetPlaying(true)),
            None,
        );
        h.step();
        h.step();
        let g = h.state().view_geometry().expect("the view was drawn");
        let window = egui::Rect::from_min_size(egui::Pos2::ZERO, size.into());
        let inside = |a: egui::Rect, b: egui::Rect| {
            a.min.x >= b.min.x - 0.5
                && a.min.y >= b.min.y - 0.5
                && a.max.x <= b.max.x + 0.5
                && a.max.y <= b.max.y + 0.5
        };
        assert!(
            inside(g.arena, g.view),
            "{what}: the arena {:?} is not inside the view {:?}",
            g.arena,
            g.view
        );
        assert!(
            inside(g.view, g.clip) && inside(g.view, window),
            "{what}: the view {:?} is not visible (clip {:?}, window {window:?})",
            g.view,
            g.clip
        );
        let off = g.arena.center() - g.view.center();
        assert!(
            off.length() < 1.0,
            "{what}: the arena is off centre by {off:?}"
        );
        let fill = (g.arena.width() / g.view.width()).max(g.arena.height() / g.view.height());
        assert!(fill > 0.95, "{what}: the arena fills {fill:.2} of the view");
        assert!(
            g.view.width().min(g.view.height()) > 0.15 * size[0].min(size[1]),
            "{what}: the view is only {:?} of a {size:?} window",
            g.view.size()
        );
        for control in ["Hold", " < ", " > "] {
            let r = h.get_by_label(control).rect();
            assert!(
                inside(r, window) && inside(r, g.clip.expand(2.0)) && r.width() > 5.0,
                "{what}: the replay control {control:?} at {r:?} is off screen"
            );
        }
        // While the trial replays the camera and the view stay put.
        let f0 = h.state().replay().frame;
        for _ in 0..8 {
            std::thread::sleep(Duration::from_millis(15));
            h.step();
            let now = h.state().view_geometry().expect("drawn");
            assert_eq!(now, g, "{what}: the view moved during replay");
        }
        assert!(
            h.state().replay().frame != f0,
            "{what}: the replay did not advance"
        );
    }
}

fn far_reaching_shown_steps(env: &str, steps: u32) -> Shown {
    let mut s = far_reaching_shown();
    let cfg = ExperimentConfig::load(None).expect("config");
    let env = load_environment(env, &cfg).expect("env");
    let profile = cfg.noise_profile(&cfg.profile).expect("profile");
    let opts = TrialOptions {
        jitter: false,
        steps: Some(steps),
        ..TrialOptions::training(profile)
    };
    s.trials = Arc::new(hexevo::sim::trial::record_fresh(
        &cfg.world(),
        &env,
        &s.design,
        &opts,
        1,
        2,
    ));
    s
}

/// Item 2: Save PNG renders the shown design through the figure path, the same function
/// and layout as `hexevo render --run DIR` (title, legend, the whole colony), whatever the
/// view's pan and zoom: for a browsed run it is that command's PNG, pixel for pixel.
#[test]
fn studio_save_png_is_the_render_run_figure() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let run = tmp.path().join("cli");
    common::run::evolve(
        &run,
        &["--env", "open", "--seed", "3", "--generations", "2"],
    );
    let reference = tmp.path().join("render.png");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .args(["render", "--width", "1024", "--height", "1024", "--run"])
        .arg(&run)
        .arg("--out")
        .arg(&reference)
        .output()
        .expect("run hexevo render");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut h = harness_sized(
        &tmp.path().join("live"),
        "central-mountain",
        [1280.0, 800.0],
        1.0,
    );
    h.state_mut().open_run(&run).expect("open run");
    // Pan and zoom the view: the export does not follow them.
    h.state_mut().apply(
        hexevo::app::Action::SetCamera(hexevo::app::view::ViewCamera {
            zoom: 3.0,
            center: Some(glam::Vec2::new(60.0, 40.0)),
        }),
        None,
    );
    h.state_mut().apply(
        hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::SetFrame(17.0)),
        None,
    );
    h.step();
    let ctx = hexevo::render::GpuContext::headless()
        .expect("a GPU adapter (lavapipe: mesa-vulkan-drivers)");
    let png = tmp.path().join("studio.png");
    hexevo::app::studio::export_figure_png(&ctx, h.state(), &png, 1024).expect("export");
    let a = image::open(&png).expect("studio png").to_rgba8();
    let b = image::open(&reference).expect("render png").to_rgba8();
    assert_eq!(a.dimensions(), (1024, 1024));
    assert_eq!(a.dimensions(), b.dimensions());
    let differ = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|i| (p[i] as i32 - q[i] as i32).abs() > 2))
        .count();
    assert_eq!(
        differ, 0,
        "Save PNG differs from `hexevo render --run` in {differ} pixels"
    );
    // And it is a figure: a title band of text above the colony.
    let title_ink = (0..1024)
        .flat_map(|x| (0..40).map(move |y| (x, y)))
        .filter(|&(x, y)| a.get_pixel(x, y).0[0] < 100)
        .count();
    assert!(
        title_ink > 200,
        "no title in the export ({title_ink} dark pixels)"
    );
}

/// Item 3: what the Experiment panel shows is what Start runs: pick another environment in
/// the panel, press Start, and the worker's run is in that environment.
#[test]
fn studio_start_runs_what_the_panel_shows() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("run");
    let mut h = harness_sized(&out, "central-mountain", [1280.0, 800.0], 1.0);
    h.step();
    h.get_by_role_and_label(egui::accesskit::Role::ComboBox, "Environment")
        .click();
    h.step();
    h.step();
    h.get_by_label("double-ridge").click();
    h.step();
    assert_eq!(h.state().plan().settings.env, "double-ridge");
    assert!(
        has_text(&h, "Start runs these settings"),
        "the panel says the edit is pending"
    );
    h.get_by_label("Start").click();
    h.step();
    step_until(&mut h, "the run to be prepared", |s| {
        s.live().run_dir.is_some()
    });
    h.get_by_label("Stop").click();
    h.step();
    let spec = h.state().spec().expect("spec");
    assert_eq!(spec.env.name, "double-ridge", "the worker's RunSpec");
    // The given --out is used (nothing had been written there yet) and holds the new env.
    assert_eq!(h.state().live().run_dir.as_deref(), Some(out.as_path()));
    let inputs = hexevo::experiment::RunDir::open(&out)
        .and_then(|d| d.inputs())
        .expect("run folder");
    assert_eq!(inputs.env.name, "double-ridge");
}

/// Item 4: unticking "follow the latest best" does not carry into the next run.
#[test]
fn studio_a_new_run_follows_its_latest_best() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness_sized(&tmp.path().join("run"), "open", [1280.0, 800.0], 1.0);
    h.step();
    h.get_by_label("Step").click();
    h.step();
    step_until(&mut h, "one generation", |s| s.shown().is_some());
    h.get_by_label("follow the latest best").click();
    h.step();
    assert!(!h.state().live().follow_live);
    h.get_by_label("Reset").click();
    h.step();
    step_until(&mut h, "the reset", |s| s.live().state == RunState::Idle);
    h.get_by_label("Step").click();
    h.step();
    step_until(&mut h, "the new run's first generation", |s| {
        s.live().summaries.len() == 1 && s.live().state == RunState::Paused
    });
    assert!(
        h.state().live().follow_live,
        "a new run follows its latest best"
    );
    let shown = h.state().shown().expect("the new run's best is shown");
    assert_eq!(shown.generation, Some(0));
}

/// Item 5: `studio --run DIR` shows the browsed run's settings and the browsed run in the
/// top bar; browsing writes nothing; Extend continues it in its folder, and the result is
/// the run `hexevo evolve` makes in one go.
#[test]
fn studio_browsing_shows_the_run_and_extends_it() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let run = tmp.path().join("cli");
    common::run::evolve(
        &run,
        &["--env", "double-ridge", "--seed", "3", "--generations", "2"],
    );
    let before = snapshot(&run);
    let args = StudioArgs {
        run: Some(run.clone()),
        out: Some(tmp.path().join("live")),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio --run");
    studio.connect(|| {}).expect("worker");
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), studio);
    h.step();
    // The Experiment panel: the browsed run's settings, not the defaults.
    assert_eq!(h.get_all_by_label("double-ridge").count(), 1);
    assert!(h.query_by_label("central-mountain").is_none());
    assert!(has_text(&h, "The browsed run's settings"));
    // The top bar: the browsed run.
    let bar = h.state().browse_bar_text();
    assert!(
        bar.contains("double-ridge, seed 3, 2 of 2 generations done"),
        "{bar}"
    );
    assert!(has_text(&h, &bar));
    assert!(
        h.query_by_label("Start").is_none(),
        "no live controls while browsing"
    );
    // Browse a little: pick a generation, play, open the browser's generation.
    h.state_mut()
        .apply(hexevo::app::Action::ShowGeneration(0), None);
    for _ in 0..5 {
        h.step();
    }
    assert_eq!(h.state().shown().and_then(|s| s.generation), Some(0));
    assert_eq!(
        snapshot(&run),
        before,
        "browsing wrote into the browsed folder"
    );

    // Extend to 4 generations.
    h.state_mut()
        .apply(hexevo::app::Action::SetExtendTo(4), None);
    h.step();
    h.get_by_label("Extend to 4").click();
    h.step();
    step_until(&mut h, "the extended run to finish", |s| {
        s.live().state == RunState::Finished
    });
    h.step();
    assert!(
        has_text(&h, "finished \u{b7} 4 of 4 generations done"),
        "{:?}",
        h.state().run().live_bar_text()
    );
    let fresh = tmp.path().join("fresh");
    common::run::evolve(
        &fresh,
        &["--env", "double-ridge", "--seed", "3", "--generations", "4"],
    );
    let a = std::fs::read_to_string(run.join("generations.csv")).expect("extended csv");
    let b = std::fs::read_to_string(fresh.join("generations.csv")).expect("fresh csv");
    assert_eq!(a, b, "extending 2 -> 4 equals evolving 4 at once");
    assert_eq!(
        std::fs::read(run.join("best.txt")).expect("best.txt"),
        std::fs::read(fresh.join("best.txt")).expect("best.txt")
    );
}

/// Item 6: every character the studio lays out (labels, values, the view's tooltips) is in
/// its fonts (the harness also panics on a missing glyph while laying out the hovered
/// robot's tooltip); the empty fitness plot has a fixed frame: generations 0..N-1 and
/// fitness 0..the maximum.
#[test]
fn studio_text_has_glyphs_and_the_plot_a_fixed_frame() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness_sized(
        &tmp.path().join("run"),
        "central-mountain",
        [1280.0, 800.0],
        1.0,
    );
    h.step();
    h.step();
    let check_plot = |b: [f64; 4], what: &str| {
        let (n, fmax) = (511.0, 15600.0);
        assert!(
            b[0] <= 0.0 && b[0] > -0.1 * n && b[1] >= n && b[1] < 1.1 * n,
            "{what}: x axis {:?}",
            &b[..2]
        );
        assert!(
            b[2] <= 0.0 && b[2] > -0.1 * fmax && b[3] >= fmax && b[3] < 1.1 * fmax,
            "{what}: y axis {:?}",
            &b[2..]
        );
    };
    check_plot(h.state().plot_bounds().expect("plot drawn"), "empty plot");
    h.get_by_label("Step").click();
    h.step();
    step_until(&mut h, "one generation", |s| s.live().summaries.len() == 1);
    h.step();
    check_plot(h.state().plot_bounds().expect("plot drawn"), "after a step");
    // Issue 21 item 10: the successes, a count, on their own axis: 0 to the population
    // (not drawn on the fitness axis), over the same generations.
    let c = h
        .state()
        .success_plot_bounds()
        .expect("the successes chart drawn");
    let pop = h
        .state()
        .live()
        .problem
        .as_ref()
        .expect("prepared")
        .ga
        .population as f64;
    let f = h.state().plot_bounds().unwrap();
    assert!(
        c[2] <= 0.0 && c[3] >= pop && c[3] < 1.1 * pop,
        "successes axis {:?} for a population of {pop}",
        &c[2..]
    );
    assert!(
        (c[0] - f[0]).abs() < 1e-6 && (c[1] - f[1]).abs() < 1e-6,
        "x axes {c:?} {f:?}"
    );
    assert!(has_text(&h, "successes"));
    // Issue 21 item 12: a block's tooltip says which centre is this trial's (jittered) and
    // which is the environment's.
    let scene = h.state().scene();
    let (b, _) = hexevo::render::colony::drawn_block(&scene.blocks[0]);
    let [nx, ny] = h.state().env().blocks[0];
    assert!(
        (f64::from(b.x) - nx).abs() > 0.05,
        "the trial shown is jittered"
    );
    let tip = h.state().hover_text(&scene, b).expect("a block's tooltip");
    assert!(
        tip.starts_with(&format!(
            "block 0 in this trial: centre ({:.1}, {:.1}) cm",
            b.x, b.y
        )) && tip.contains(&format!("the environment places it at ({nx:.1}, {ny:.1})")),
        "{tip}"
    );

    // A design at a step where a rule fired, the robot hovered.
    let mut shown = far_reaching_shown_steps("central-mountain", 40);
    shown.label = "hand-made".into();
    h.state_mut()
        .apply(hexevo::app::Action::ShowDesign(Box::new(shown)), None);
    h.state_mut().apply(
        hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::SetPlaying(false)),
        None,
    );
    h.state_mut().apply(
        hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::SetFrame(5.0)),
        None,
    );
    h.step();
    let scene = h.state().scene();
    let robot = scene.robots[0].pos();
    let tips: Vec<String> = [
        robot,
        glam::Vec2::new(150.0, 135.0),
        glam::Vec2::new(275.6, 150.0),
        glam::Vec2::new(150.0, 0.0),
    ]
    .iter()
    .filter_map(|&q| h.state().hover_text(&scene, q))
    .collect();
    assert_eq!(tips.len(), 4, "{tips:?}");
    assert!(tips[0].contains("fired"), "{}", tips[0]);
    assert!(
        tips[1].contains(", where the environment places it"),
        "jitter off: the nominal place, said so: {}",
        tips[1]
    );
    let g = h.state().view_geometry().expect("drawn");
    let at = hexevo::app::view::to_screen(&g.camera, g.view, robot);
    h.hover_at(at);
    for _ in 0..6 {
        h.step();
    }
    let font = egui::FontId::proportional(14.0);
    let mut texts = all_texts(&h);
    texts.extend(tips);
    texts.extend(
        hexevo::app::panels::genome::GENOME_COLUMNS
            .iter()
            .flat_map(|(a, b)| [a.to_string(), b.to_string()]),
    );
    texts.push(hexevo::app::panels::genome::GENOME_LEGEND.to_string());
    assert!(texts.len() > 100, "{} texts", texts.len());
    for t in &texts {
        for c in t.chars().filter(|c| !c.is_control()) {
            let ok = h.ctx.fonts_mut(|f| f.has_glyph(&font, c));
            assert!(
                ok,
                "{c:?} (U+{:04X}) in {t:?} is not in the fonts",
                c as u32
            );
        }
    }
}

/// Items 7 and 9: one generation convention (0..N-1, "k of N done") in the top bar, the
/// view's label, the status bar and the run browser, and the legends and units.
#[test]
fn studio_generation_strings_and_legends() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("run");
    let mut h = harness_sized(&out, "central-mountain", [1280.0, 800.0], 1.0);
    h.step();
    assert!(has_text(&h, "ready \u{b7} 0 of 512 generations done"));
    for k in 1..=2u32 {
        h.get_by_label("Step").click();
        h.step();
        step_until(&mut h, "a generation", |s| {
            s.live().summaries.len() == k as usize && s.live().state == RunState::Paused
        });
        h.step();
        let last = k - 1;
        assert!(
            has_text(&h, &format!("paused \u{b7} {k} of 512 generations done")),
            "top bar: {}",
            h.state().run().live_bar_text()
        );
        assert!(has_text(&h, &format!("generation {last} best (#")));
        assert!(has_text(
            &h,
            &format!("(saved every generation): {k} of 512 generations done")
        ));
        let csv = std::fs::read_to_string(out.join("generations.csv")).expect("csv");
        let row = csv.lines().nth(k as usize).expect("row k");
        assert!(
            row.starts_with(&format!("{last},")),
            "CSV row {k} is generation {last}: {row}"
        );
    }
    assert_eq!(
        hexevo::app::panels::run_browser::browser_text("open", 2, 512, false),
        "open: 2 of 512 generations done (generations 0 to 1), no best.txt yet"
    );
    // Legends and units.
    for want in [
        "start area",
        "UV light = goal",
        "IR light",
        "block",
        "tactile",
        "of 256 individuals",
        "angle (\u{b0})",
        "range (cm)",
        "robot frame",
        "0 = forward",
        "highlighted # = that sensor detects",
    ] {
        assert!(has_text(&h, want), "no {want:?} on screen");
    }
    let succ = h.state().run().successes_bar_text().expect("successes");
    let s = h
        .state()
        .live()
        .summaries
        .last()
        .expect("summary")
        .successes;
    assert!(
        succ.contains(&format!("successes {s} of 256 individuals")),
        "{succ}"
    );
}

/// Item 10: the population cloud is drawn only with the best of its own generation.
#[test]
fn studio_population_cloud_is_the_shown_generation() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness_sized(&tmp.path().join("run"), "open", [1280.0, 800.0], 1.0);
    h.step();
    h.get_by_label("Step").click();
    h.step();
    step_until(&mut h, "one generation", |s| s.live().summaries.len() == 1);
    h.get_by_label("population").click();
    h.step();
    h.get_by_label("Step").click();
    h.step();
    step_until(&mut h, "generation 1 and its cloud", |s| {
        s.live().summaries.len() == 2 && s.population_matches_shown()
    });
    let paths = |s: &Studio| s.scene().paths.len();
    assert_eq!(
        paths(h.state()),
        3 + 256,
        "generation 1's best with its cloud"
    );
    h.state_mut()
        .apply(hexevo::app::Action::ShowGeneration(0), None);
    h.step();
    assert!(!h.state().population_matches_shown());
    assert_eq!(
        paths(h.state()),
        3,
        "generation 0's best without generation 1's cloud"
    );
}

/// Issue 13 item 8: the colony view as the window draws it, through the wgpu paint
/// callback (lavapipe), not egui's fallback painter: the goal, the blocks and the robot are
/// in the view, in their theme colours, in both themes.
#[test]
fn studio_wgpu_view_draws_goal_blocks_and_robot() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let args = StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(tmp.path().join("run")),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio");
    let mut shown = far_reaching_shown_steps("central-mountain", 3);
    shown.label = "hand-made".into();
    studio.apply(hexevo::app::Action::ShowDesign(Box::new(shown)), None);
    studio.apply(
        hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::SetPlaying(false)),
        None,
    );
    let mut h = common::studio::gpu_harness(studio, [1280.0, 800.0]);
    for dark in [true, false] {
        h.state_mut()
            .apply(hexevo::app::Action::SetDark(dark), None);
        h.step();
        h.step();
        let img = h.render().expect("render");
        let g = h.state().view_geometry().expect("drawn");
        // Where things are, from the simulation (not from the scene under test): the blocks
        // of the trial shown (jitter off: the environment's nominal centres), the robot at
        // the replay frame.
        let shown = h.state().shown().cloned().expect("shown");
        let trial = &shown.trials[0];
        let blocks: Vec<glam::Vec2> = trial
            .blocks
            .iter()
            .map(|b| glam::Vec2::new(b.center.x as f32, b.center.y as f32))
            .collect();
        assert_eq!(blocks.len(), 8, "central-mountain has 8 blocks");
        let pose = trial.frames[0].pose;
        let robot = glam::Vec2::new(pose.pos.x as f32, pose.pos.y as f32);
        let st = hexevo::render::theme::style_for(dark);
        let near = |p: glam::Vec2, c: hexevo::render::Color, tol: i32, r: i32| {
            let s = hexevo::app::view::to_screen(&g.camera, g.view, p);
            let want = c.to_rgba8();
            let mut best = i32::MAX;
            for dy in -r..=r {
                for dx in -r..=r {
                    let x = (s.x as i32 + dx).clamp(0, img.width() as i32 - 1) as u32;
                    let y = (s.y as i32 + dy).clamp(0, img.height() as i32 - 1) as u32;
                    let q = img.get_pixel(x, y).0;
                    let d = (0..3)
                        .map(|i| (q[i] as i32 - want[i] as i32).abs())
                        .max()
                        .unwrap();
                    best = best.min(d);
                }
            }
            assert!(
                best <= tol,
                "dark={dark}: no {want:?} near {p:?} (closest differs by {best})"
            );
        };
        for &b in &blocks {
            near(b, st.block_fill, 12, 2);
        }
        near(glam::Vec2::new(275.6, 150.0), st.uv_light, 40, 3);
        near(glam::Vec2::new(150.0, 0.0), st.ir_light, 60, 4);
        near(robot, st.robot_fill, 16, 6);
        near(robot, st.robot_stroke, 40, 14);
        assert!(
            h.state().view_geometry().is_some(),
            "the colony view was laid out"
        );
    }
}

/// What a page's file picker hands the studio (text, no folder): a run's generations.csv
/// and best.json are browsed read-only as the folder would be; an environment TOML makes
/// a new run in it; bad text is a one-line error naming the file and leaves the studio as
/// it was.
#[test]
fn studio_opens_picked_run_files_and_environment_text() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let cli = tmp.path().join("cli");
    common::run::evolve(
        &cli,
        &[
            "--env",
            "central-mountain",
            "--seed",
            "1",
            "--generations",
            "2",
        ],
    );
    let read = |n: &str| std::fs::read_to_string(cli.join(n)).expect(n);
    let live = tmp.path().join("run");
    let mut h = harness(&live);
    h.step();

    h.state_mut()
        .open_run_text("generations.csv", &read("generations.csv"))
        .expect("open generations.csv");
    h.step();
    let b = h.state().browsing().expect("browsing the picked csv");
    assert_eq!(b.curves.len(), 2);
    let shown = h.state().shown().expect("its last best shown");
    assert_eq!(shown.generation, Some(1));
    assert_eq!(shown.chromosome, b.curves[1].chromosome);

    h.state_mut()
        .open_run_text("best.json", &read("best.json"))
        .expect("open best.json");
    h.step();
    let best = Chromosome::parse(read("best.txt").trim()).expect("best.txt");
    assert_eq!(h.state().shown().map(|s| s.chromosome), Some(best));

    for (name, text, says) in [
        (
            "best.json",
            "{\"sensors\": []}",
            "best.json: no \"chromosome\" field",
        ),
        ("best.json", "not json", "best.json: "),
        (
            "generations.csv",
            "generation,best\n0,1\n",
            "generations.csv:2: malformed row",
        ),
    ] {
        let e = h
            .state_mut()
            .open_run_text(name, text)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(says) && !e.contains('\n'), "{e}");
    }

    let mut toml = hexevo::experiment::config::environment_toml(
        &load_environment("double-ridge", &ExperimentConfig::shipped()).expect("env"),
    );
    toml = toml.replace("double-ridge", "my-ridge");
    h.state_mut()
        .use_environment_text("my-ridge.toml", &toml)
        .expect("environment text");
    h.step();
    assert_eq!(h.state().env().name, "my-ridge");
    assert_eq!(
        h.state().plan().applied.env_text.as_deref(),
        Some(toml.as_str())
    );
    let e = h
        .state_mut()
        .use_environment_text("bad.toml", "blocks = 3")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.toml") && !e.contains('\n'), "{e}");
    assert_eq!(
        h.state().env().name,
        "my-ridge",
        "a bad file changed nothing"
    );
    assert!(!live.exists(), "nothing was written");
}

/// A small screen (issue 24 item 8: at 1024 x 600 the genome inspector's angle and range
/// columns, the Experiment panel's fields and the chart legend were cut off for good): the
/// grids and the legend scroll sideways where they do not fit. The page's studio after one
/// generation at 1024 x 600 in both themes (`tests/golden/studio_small_{dark,light}.png`),
/// and on a tablet in portrait, 800 x 1100, where the design lab, legend and genome
/// inspector go below the view so that it keeps the width
/// (`tests/golden/studio_portrait_{dark,light}.png`).
#[test]
fn a_small_screen_in_both_themes() {
    for (size, name) in [
        ([1024.0, 600.0], "studio_small"),
        ([800.0, 1100.0], "studio_portrait"),
    ] {
        small_screen(size, name);
    }
}

fn small_screen(size: [f32; 2], golden: &str) {
    let mut h =
        common::studio::page_studio_after_one_generation("runs/studio-small-snapshot", size);
    // The cut-off columns are there to scroll to.
    assert!(has_text(&h, "range (cm)") && has_text(&h, "successes"));
    common::studio::check_both_themes(&mut h, golden);
}

/// Where the frames are drawn on the CPU (lavapipe here), a run evolving as fast as
/// possible throttles the studio's frames so the GA keeps the cores (issue 19 item 4); a
/// paced run, or one that is not running, draws as usual.
#[test]
fn frames_are_throttled_only_while_evolving_flat_out_on_a_cpu_renderer() {
    use hexevo::app::worker::{Command, Pace};
    use hexevo::app::Action;
    let dir = tempfile::tempdir().unwrap();
    let a = StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(dir.path().join("run")),
        ..Default::default()
    };
    let mut s = studio_from_args(&a).expect("studio");
    s.connect(|| {}).expect("worker");
    let cpu = common::studio::cpu_renderer();
    let mut h = common::studio::gpu_harness(s, [1280.0, 800.0]);
    h.step();
    assert!(!h.state().frames_throttled(), "nothing runs yet");
    h.state_mut().apply(Action::Command(Command::Start), None);
    step_until(&mut h, "running", |s| s.live().state == RunState::Running);
    assert_eq!(
        h.state().frames_throttled(),
        cpu,
        "flat out on a CPU renderer: {cpu}"
    );
    h.state_mut()
        .apply(Action::SetPace(Pace::PerSecond(5.0)), None);
    h.step();
    assert!(!h.state().frames_throttled(), "a paced run draws as usual");
    h.state_mut().apply(Action::Command(Command::Stop), None);
    step_until(&mut h, "stopped", |s| s.live().state != RunState::Running);
    h.step();
    assert!(
        !h.state().frames_throttled(),
        "a stopped run draws as usual"
    );
    // A workbench job (issue 21 item 17) throttles them too while it runs: its status line
    // says how long it took.
    step_until(&mut h, "a design on show", |s| s.shown().is_some());
    h.state_mut().apply(
        Action::Compare(hexevo::app::workbench::CompareMode::Everywhere),
        None,
    );
    assert!(h.state().bench().busy());
    assert_eq!(h.state().frames_throttled(), cpu, "a job on a CPU renderer");
    step_until(&mut h, "the comparison", |s| !s.bench().busy());
    let m = h.state().message().map(str::to_string).unwrap_or_default();
    assert!(
        m.starts_with("compared: 7 rows in ") && m.ends_with(" s"),
        "{m}"
    );
    assert!(!h.state().frames_throttled(), "the job ended");
}
