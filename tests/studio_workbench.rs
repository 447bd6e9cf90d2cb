//! The studio's workbench driven headlessly with egui_kittest (issue 10: animations out,
//! compare, the GA made visible): each button runs its job on a background thread and
//! gives what the headless command gives (`hexevo render --animate`, `hexevo compare`,
//! `hexevo trace`). Without a window the jobs draw on a headless GPU (lavapipe in CI) and
//! fail, not skip, without one.

use std::path::{Path, PathBuf};

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use image::AnimationDecoder;

mod common;

use common::studio::step_until;

use hexevo::app::{studio_from_args, Studio, StudioArgs};
use hexevo::experiment::RunDir;
use hexevo::render::animation::AnimationKind;

fn harness(out: &Path) -> Harness<'static, Studio> {
    let args = StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(out.to_path_buf()),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio");
    studio.connect(|| {}).expect("worker");
    Harness::builder()
        .with_size([1400.0, 900.0])
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), studio)
}

/// A 5-generation CLI run of the small config, in `dir`.
fn cli_run(dir: &Path) -> PathBuf {
    common::run::small_run(dir, 5)
}

/// Every label and value in the accessibility tree, one a line.
fn texts(h: &Harness<'static, Studio>) -> String {
    let texts = std::cell::RefCell::new(Vec::new());
    let _ = h
        .query_all_by(|n| {
            if let Some(l) = n.label() {
                texts.borrow_mut().push(l.to_string());
            }
            if let Some(v) = n.value() {
                texts.borrow_mut().push(v.to_string());
            }
            false
        })
        .count();
    texts.into_inner().join("\n")
}

fn apng(path: &Path) -> Vec<image::RgbaImage> {
    let f = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let d = image::codecs::png::PngDecoder::new(f).unwrap();
    d.apng()
        .unwrap()
        .into_frames()
        .collect_frames()
        .unwrap()
        .into_iter()
        .map(|f| f.into_buffer())
        .collect()
}

/// Export animation: the replay the studio shows is the replay `hexevo render --animate`
/// writes for the same run (pixel for pixel, APNG), and the time-lapse has a frame per
/// generation.
#[test]
fn workbench_exports_the_replay_and_the_timelapse() {
    let tmp = tempfile::tempdir().unwrap();
    let run = cli_run(tmp.path());
    let mut h = harness(&tmp.path().join("live"));
    h.state_mut().open_run(&run).expect("open run");
    h.step();
    let studio_png = tmp.path().join("studio.png");
    {
        let mut f = h.state().bench().animation.clone();
        f.path = studio_png.display().to_string();
        f.frames = 8;
        f.size = 160;
        h.state_mut().apply(
            hexevo::app::Action::Bench(hexevo::app::action::BenchAction::SetAnimation(f)),
            None,
        );
    }
    h.get_by_label("Export animation").click();
    h.step();
    step_until(&mut h, "the replay export", |s| {
        s.bench().export_job.is_none()
    });
    let msg = h.state().message().map(str::to_string).unwrap_or_default();
    assert!(msg.starts_with("saved"), "{msg}");
    let cli_png = tmp.path().join("cli.png");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .args([
            "render",
            "--animate",
            "replay",
            "--frames",
            "8",
            "--size",
            "160",
        ])
        .args(["--theme", "dark", "--run"])
        .arg(&run)
        .arg("--out")
        .arg(&cli_png)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (a, b) = (apng(&studio_png), apng(&cli_png));
    assert_eq!(a.len(), 8);
    assert_eq!(a[0].dimensions(), (160, 160));
    assert!(
        a == b,
        "the studio's replay differs from `hexevo render --animate`"
    );

    h.get_by_label("Time-lapse").click();
    h.step();
    assert_eq!(h.state().bench().animation.kind, AnimationKind::Timelapse);
    let gif = tmp.path().join("tl.gif");
    let mut f = h.state().bench().animation.clone();
    f.path = gif.display().to_string();
    h.state_mut().apply(
        hexevo::app::Action::Bench(hexevo::app::action::BenchAction::SetAnimation(f)),
        None,
    );
    h.get_by_label("Export animation").click();
    h.step();
    step_until(&mut h, "the time-lapse export", |s| {
        s.bench().export_job.is_none()
    });
    let f = std::io::BufReader::new(std::fs::File::open(&gif).unwrap());
    let frames = image::codecs::gif::GifDecoder::new(f)
        .unwrap()
        .into_frames()
        .collect_frames()
        .unwrap();
    assert_eq!(frames.len(), 5, "one frame per generation");
}

/// Compare: every environment gives the specialisation matrix's row with its figure;
/// side by side gives both designs' rows; the UI lists them.
#[test]
fn workbench_compares_everywhere_and_side_by_side() {
    let tmp = tempfile::tempdir().unwrap();
    let run = cli_run(tmp.path());
    let mut h = harness(&tmp.path().join("live"));
    h.state_mut().open_run(&run).expect("open run");
    h.step();
    h.get_by_label("Compare").click();
    // A window is laid out on its first frame and shown from the next.
    h.step();
    h.step();
    h.step();
    assert!(h.state().bench().compare_open);
    // Issue 21 item 9: the window says what "shown" and "with" mean before anything runs.
    let t = texts(&h);
    assert!(
        t.contains("\"Shown\" is the design on show") && t.contains("named in \"with\""),
        "{t}"
    );
    h.get_by_label("Every environment").click();
    h.step();
    step_until(&mut h, "the comparison", |s| s.bench().compare.is_some());
    let c = h.state().bench().compare.clone().unwrap();
    let cfg = RunDir::open(&run).unwrap().inputs().unwrap().config;
    assert_eq!(c.rows.len(), cfg.paper_experiment.environments.len());
    let best = RunDir::open(&run).unwrap().best().unwrap();
    let envs = hexevo::experiment::compare::matrix_environments(&cfg).unwrap();
    let want = hexevo::experiment::compare::everywhere(&cfg, &envs, &best, 0).unwrap();
    for ((_, got), want) in c.rows.iter().zip(&want) {
        assert_eq!(got.env.name, want.env.name);
        assert_eq!(got.fresh, want.fresh, "{}", want.env.name);
    }
    let img = c.image.expect("the figure, drawn on the headless GPU");
    assert_eq!(img.dimensions(), (1500, 1100));
    h.step();
    let t = texts(&h);
    assert!(t.contains("single-left-ridge"), "{t}");

    // Side by side with a design given as bits.
    let other = common::designs::seeker().to_string();
    h.state_mut().apply(
        hexevo::app::Action::Bench(hexevo::app::action::BenchAction::SetCompareWith(other)),
        None,
    );
    h.step();
    h.get_by_label("Side by side").click();
    h.step();
    step_until(&mut h, "the side-by-side comparison", |s| {
        s.bench()
            .compare
            .as_ref()
            .is_some_and(|c| c.rows.len() == 2)
    });
    let c = h.state().bench().compare.clone().unwrap();
    assert_eq!(c.rows[0].1.env.name, "central-mountain");
    assert_eq!(c.rows[0].1.shown[0].blocks, c.rows[1].1.shown[0].blocks);
}

/// The generation view traces the run's own breeding: the elite it shows is generation
/// g-1's best of the run's `generations.csv`, and generation g's best is the elite or one
/// of the traced children, bit for bit.
#[test]
fn workbench_generation_view_traces_the_runs_breeding() {
    let tmp = tempfile::tempdir().unwrap();
    let run = cli_run(tmp.path());
    let rows = RunDir::open(&run).unwrap().curves().unwrap();
    let mut h = harness(&tmp.path().join("live"));
    h.state_mut().open_run(&run).expect("open run");
    h.state_mut()
        .apply(hexevo::app::Action::ShowGeneration(3), None);
    h.step();
    h.get_by_label("Generation view").click();
    h.step();
    h.step();
    h.step();
    h.get_by_label("Trace generation 3").click();
    h.step();
    step_until(&mut h, "the trace", |s| s.bench().trace.is_some());
    let t = h.state().bench().trace.clone().unwrap();
    assert_eq!(t.trace.generation, 3);
    assert_eq!(
        t.prev.population[t.trace.elite], rows[2].chromosome,
        "the elite"
    );
    let best3 = rows[3].chromosome;
    let bred: Vec<_> = t.trace.children.iter().map(|c| c.result).collect();
    assert!(
        best3 == rows[2].chromosome || bred.contains(&best3),
        "generation 3's best is not among the traced children"
    );
    h.step();
    let text = texts(&h);
    // Issue 21 item 8: the view says in plain words what happened to the child, with the
    // run's numbers.
    let c1 = &t.trace.children[0];
    let [a, b] = c1.parents;
    let from_a: usize = c1.cuts.iter().sum();
    for want in [
        "How the generation on show was bred from the one before".to_string(),
        format!("Its best, #{}", t.trace.elite),
        "is copied unchanged as #0 (the elite)".to_string(),
        "Selection: a roulette wheel on which each individual's slice is its share".to_string(),
        format!("on #{a} (fitness"),
        format!(
            "{from_a} of its 212 bits are #{a}'s, {} are #{b}'s",
            212 - from_a
        ),
        "Mutation: each bit then flips with a small chance".to_string(),
        "by fitness".to_string(),
        "fitness".to_string(),
    ] {
        assert!(text.contains(&want), "{want:?} not in {text}");
    }
    assert!(!text.contains("wheel total"), "no jargon: {text}");
    // The headless form says the same.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .args([
            "trace",
            "--generation",
            "3",
            "--child",
            "1",
            "--json",
            "--run",
        ])
        .arg(&run)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines[0]["elite"], t.trace.elite);
    let c1 = &t.trace.children[0];
    assert_eq!(lines[1]["parents"][0], c1.parents[0]);
    assert_eq!(lines[1]["parents"][1], c1.parents[1]);
    assert_eq!(lines[1]["chromosome"], c1.result.to_string());
}

/// The workbench's windows drawn by the wgpu renderer, as the window draws them, in both
/// themes: the generation view's grid, wheel and bit rows and the Compare figure are on
/// screen (many colours where they are). The frames are saved under Cargo's temporary
/// folder for a look (`workbench-dark.png`, `workbench-light.png`).
#[test]
fn workbench_windows_render_in_both_themes() {
    let tmp = tempfile::tempdir().unwrap();
    let run = cli_run(tmp.path());
    let args = StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(tmp.path().join("live")),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio");
    studio.open_run(&run).expect("open run");
    studio.apply(hexevo::app::Action::ShowGeneration(3), None);
    studio.apply(
        hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::SetPlaying(false)),
        None,
    );
    let mut h = common::studio::gpu_harness(studio, [1600.0, 1000.0]);
    h.step();
    h.state_mut().apply(
        hexevo::app::Action::Bench(hexevo::app::action::BenchAction::OpenGeneration(true)),
        None,
    );
    h.state_mut().apply(
        hexevo::app::Action::Bench(hexevo::app::action::BenchAction::OpenCompare(true)),
        None,
    );
    h.step();
    h.step();
    h.get_by_label("Trace generation 3").click();
    h.step();
    h.get_by_label("Every environment").click();
    h.step();
    step_until(&mut h, "trace and comparison", |s| {
        s.bench().trace.is_some() && s.bench().compare.is_some()
    });
    for dark in [true, false] {
        h.state_mut()
            .apply(hexevo::app::Action::SetDark(dark), None);
        for _ in 0..4 {
            h.step();
        }
        let img = h.render().expect("render");
        let name = if dark { "dark" } else { "light" };
        let path = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("workbench-{name}.png"));
        img.save(&path).unwrap();
        let mut colours = std::collections::HashSet::new();
        for p in img.pixels() {
            colours.insert(p.0);
        }
        assert!(
            colours.len() > 500,
            "{name}: only {} colours",
            colours.len()
        );
    }
}

/// Issue 21 item 1: at 1280 x 800, Side by side keeps its table and figure on screen: 212
/// pasted bits are named "chromosome" (not the string, which pushed success and fitness
/// off-screen), and with a run folder the window, figure included, stays inside the screen.
#[test]
fn workbench_side_by_side_fits_a_1280_by_800_window() {
    let tmp = tempfile::tempdir().unwrap();
    let run = cli_run(tmp.path());
    let args = StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(tmp.path().join("live")),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio");
    studio.connect(|| {}).expect("worker");
    let mut h = common::studio::gpu_harness(studio, [1280.0, 800.0]);
    h.state_mut().open_run(&run).expect("open run");
    h.step();
    h.get_by_label("Compare").click();
    h.step();
    h.step();
    h.step();
    let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 800.0));
    for with in [
        common::designs::seeker().to_string(),
        run.display().to_string(),
    ] {
        h.state_mut().apply(
            hexevo::app::Action::Bench(hexevo::app::action::BenchAction::ForgetComparison),
            None,
        );
        h.state_mut().apply(
            hexevo::app::Action::Bench(hexevo::app::action::BenchAction::SetCompareWith(
                with.clone(),
            )),
            None,
        );
        h.step();
        h.get_by_label("Side by side").click();
        h.step();
        step_until(&mut h, "the side-by-side comparison", |s| {
            s.bench()
                .compare
                .as_ref()
                .is_some_and(|c| c.rows.len() == 2)
        });
        for _ in 0..4 {
            h.step();
        }
        let c = h.state().bench().compare.clone().unwrap();
        assert!(c.image.is_some(), "the figure is drawn");
        let window = h
            .ctx
            .memory(|m| m.area_rect(hexevo::app::panels::compare::window_id()))
            .expect("the Compare window");
        assert!(
            screen.contains_rect(window),
            "{with:.20}: the window {window:?} is inside the screen"
        );
        // The figure is fitted inside the window, below the table.
        let fig = h
            .state()
            .bench()
            .compare_figure_rect
            .expect("the figure drawn");
        assert!(
            window.contains_rect(fig),
            "{with:.20}: the figure {fig:?} inside {window:?}"
        );
        for cell in ["mean fitness", "success"] {
            let r = h.get_by_label(cell).rect();
            assert!(
                window.contains_rect(r),
                "{with:.20}: {cell:?} at {r:?} is inside the window {window:?}"
            );
        }
        let name = &c.rows[1].0;
        assert!(name.len() < 100, "the second design's name: {name}");
        let fitness = format!("{:.1}", c.rows[1].1.fresh.mean_fitness);
        let mut seen = 0;
        for n in h.query_all_by_label(&fitness) {
            let r = n.rect();
            assert!(
                window.contains_rect(r),
                "{with:.20}: its fitness {r:?} is shown"
            );
            seen += 1;
        }
        assert!(
            seen > 0,
            "{with:.20}: the fitness {fitness} is in the table"
        );
        // Frames for a look, in both themes (Cargo's temporary folder).
        let kind = if with.len() == 212 { "bits" } else { "run" };
        for dark in [true, false] {
            h.state_mut()
                .apply(hexevo::app::Action::SetDark(dark), None);
            for _ in 0..3 {
                h.step();
            }
            let theme = if dark { "dark" } else { "light" };
            let path = Path::new(env!("CARGO_TARGET_TMPDIR"))
                .join(format!("side-by-side-{kind}-{theme}.png"));
            h.render().expect("render").save(&path).unwrap();
        }
        h.state_mut()
            .apply(hexevo::app::Action::SetDark(true), None);
    }
}

/// Issue 21 item 6: the top bar's buttons stay where they are when a run starts, runs and
/// finishes (the title does not come and go, Pause and Resume are one width, the progress
/// text comes last), and the bar stays one line at 1280 px.
#[test]
fn workbench_top_bar_buttons_do_not_move_when_a_run_starts() {
    let tmp = tempfile::tempdir().unwrap();
    let args = StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(tmp.path().join("live")),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio");
    let mut settings = studio.plan().settings.clone();
    settings.population = 16;
    settings.generations = 3;
    studio.apply(hexevo::app::Action::EditSettings(Box::new(settings)), None);
    assert!(studio.apply_settings());
    studio.connect(|| {}).expect("worker");
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), studio);
    h.step();
    h.step();
    let controls = ["Start", "Step", "Stop", "Reset", "Lessons", "?"];
    let rects = |h: &Harness<'static, Studio>| -> Vec<egui::Rect> {
        controls.iter().map(|c| h.get_by_label(c).rect()).collect()
    };
    let idle = rects(&h);
    assert!(
        h.query_by_label("hexevo studio").is_some(),
        "the title at 1280 px"
    );
    // Issue 21 item 15: before Start nothing says a generation is coming.
    let t = texts(&h);
    assert!(t.contains("press Start to evolve"), "{t}");
    assert!(!t.contains("Waiting for the first generation"), "{t}");
    h.get_by_label("Start").click();
    h.step();
    step_until(&mut h, "a generation done", |s| {
        !s.live().summaries.is_empty()
    });
    h.step();
    h.step();
    assert!(texts(&h).contains("successes"), "{}", texts(&h));
    assert_eq!(rects(&h), idle, "{controls:?} while running");
    step_until(&mut h, "the run to finish", |s| {
        s.live().state == hexevo::app::worker::RunState::Finished
    });
    h.step();
    h.step();
    assert_eq!(rects(&h), idle, "{controls:?} once finished");
    assert!(
        h.query_by_label("hexevo studio").is_some(),
        "the title stays"
    );
}

/// A page runs the workbench's jobs a step at a time within each frame (issue 21, "In the
/// page"): a comparison an environment a step, a trace a generation a step, each with a
/// progress line, and the same results as the whole job.
#[test]
fn jobs_in_steps_say_how_far_they_are_and_give_the_whole_jobs_result() {
    use std::sync::{Arc, Mutex};

    use hexevo::app::workbench::{compare_steps, trace_steps, CompareJob, CompareMode, Step};
    use hexevo::experiment::run::problem;
    use hexevo::ga::Snapshots;

    let tmp = tempfile::tempdir().unwrap();
    let run = cli_run(tmp.path());
    let rd = RunDir::open(&run).unwrap();
    let inputs = rd.inputs().unwrap();
    let best = rd.best().unwrap();
    let cfg = inputs.config.clone();
    let job = CompareJob {
        mode: CompareMode::Everywhere,
        config: cfg.clone(),
        env: inputs.env.clone(),
        chromosome: best,
        size: [600, 400],
    };
    let mut steps = compare_steps(job, || None);
    let mut lines = Vec::new();
    let result = loop {
        match steps() {
            Step::More(l) => lines.push(l),
            Step::Done(r) => break r.expect("compared"),
        }
    };
    let n = cfg.paper_experiment.environments.len();
    let want_lines: Vec<String> = (1..n)
        .map(|k| format!("comparing: {k} of {n} environments"))
        .collect();
    assert_eq!(lines, want_lines);
    let envs = hexevo::experiment::compare::matrix_environments(&cfg).unwrap();
    let want = hexevo::experiment::compare::everywhere(&cfg, &envs, &best, 0).unwrap();
    assert_eq!(result.rows.len(), n);
    for ((name, got), want) in result.rows.iter().zip(&want) {
        assert_eq!((name.as_str(), got.fresh), ("shown", want.fresh));
    }
    assert!(
        result.image.is_none() && result.note.is_some(),
        "no GPU given"
    );

    // A trace of generation 4 from nothing kept: generation 0, then 1, 2, 3 evolved again.
    let p = Arc::new(problem(&inputs).unwrap());
    let kept = Arc::new(Mutex::new(Snapshots::default()));
    let mut steps = trace_steps(p.clone(), kept.clone(), 4);
    let mut lines = Vec::new();
    let trace = loop {
        match steps() {
            Step::More(l) => lines.push(l),
            Step::Done(r) => break r.expect("traced"),
        }
    };
    assert_eq!(
        lines,
        (0..3)
            .map(|g| format!("tracing: generation {g} of 3 evolved again"))
            .collect::<Vec<_>>()
    );
    assert_eq!(Some(trace), p.trace_generation(4));
    // Generation 0 is refused in words.
    let mut zero = trace_steps(p, kept, 0);
    assert!(matches!(zero(), Step::Done(Err(e)) if e.to_string().contains("generation 0")));
}
