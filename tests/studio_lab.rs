//! The design lab (issue 10, item 2.2), driven headlessly with egui_kittest, and
//! `hexevo evolve --from`: toggling a sensor flips its bit and the fresh trials are
//! recomputed on the lab's worker (the numbers `hexevo evaluate` gives); "Evolve from this
//! design" puts the design at index 0 of generation 0 and records it in the run folder;
//! Save / Load round-trips in both formats; the CLI does the same from a file or a run
//! folder, and a resumed run equals an uninterrupted one; snapshots in both themes.

use std::path::Path;

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
mod common;

use common::cli::hexevo_output;
use common::studio::step_until;

use hexevo::app::action::LabAction;
use hexevo::app::lab::LabEdit;
use hexevo::app::{studio_from_args, Action, Automation, Studio, StudioArgs};
use hexevo::experiment::design_file::encode_text;
use hexevo::experiment::{ExperimentConfig, RunDir};
use hexevo::ga::Chromosome;

/// The design of `hexevo encode --help`: a front UV sensor that walks straight to the goal,
/// otherwise turn right; switched off here (the lab switches it on).
const HOMING_OFF: &str = r#"
default_gait = "right-7"
[[sensors]]
slot = 8
angle_deg = 0
range = 434
gait = "straight"
enabled = false
"#;

fn homing(on: bool) -> Chromosome {
    let cfg = ExperimentConfig::load(None).expect("config");
    let mut c = encode_text(HOMING_OFF, "homing", &cfg).expect("design");
    c.set_bit(8, on);
    c
}

fn studio(out: &Path, env: &str, automation: Automation) -> Studio {
    let args = StudioArgs {
        env: Some(env.into()),
        seed: Some(1),
        out: Some(out.to_path_buf()),
        ..Default::default()
    };
    let mut studio = studio_from_args(&args).expect("studio");
    studio.set_automation(automation);
    studio.connect(|| {}).expect("worker");
    studio
}

fn harness(out: &Path, env: &str) -> Harness<'static, Studio> {
    Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(
            |ui, s: &mut Studio| s.ui(ui, None),
            studio(out, env, Automation::default()),
        )
}

/// `hexevo evaluate --chromosome C --env ENV --trials N --json`.
fn cli_evaluation(c: &Chromosome, env: &str, trials: u32) -> serde_json::Value {
    let bits = c.to_string();
    let n = trials.to_string();
    let out = hexevo_output(&[
        "evaluate",
        "--chromosome",
        &bits,
        "--env",
        env,
        "--trials",
        &n,
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("json")
}

fn open_lab(h: &mut Harness<'static, Studio>) {
    h.step();
    h.get_by_label("Open the design lab").click();
    h.step();
    assert!(h.state().lab().open, "the lab opened");
}

#[test]
fn lab_toggle_a_sensor_flips_its_bit_and_the_worker_recomputes_the_success_rate() {
    let tmp = tempfile::tempdir().expect("tempdir");
    // The open colony: a homing UV sensor reaches the goal there.
    let mut h = harness(&tmp.path().join("run"), "open");
    open_lab(&mut h);
    h.state_mut().apply(
        hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetDesign(homing(false))),
        None,
    );
    h.step();
    step_until(&mut h, "the first result", |s| s.lab().is_current());
    let before = h.state().lab().result.clone().expect("result");
    assert_eq!(before.evaluation.trials, 30, "30 fresh trials by default");
    assert_eq!(before.chromosome, homing(false));
    // The view shows the lab's design in its fresh trials.
    let shown = h.state().shown().cloned().expect("shown");
    assert_eq!(shown.chromosome, homing(false));
    assert_eq!(shown.trials.len(), 30);

    h.get_by_label("uv#8").click_accesskit();
    h.step();
    // The bit flips at once, on the UI thread, through the codec.
    let c = h.state().lab().chromosome;
    assert!(c.bit(8), "enable bit of uv#8 set");
    assert_eq!(c, homing(true), "only that bit changed");
    assert!(!h.state().lab().is_current(), "recomputation pending");
    step_until(&mut h, "the recomputed result", |s| s.lab().is_current());
    let after = h.state().lab().result.clone().expect("result");
    assert!(after.id > before.id);
    assert_eq!(after.chromosome, homing(true));
    // The same fresh trials as `hexevo evaluate`: its numbers, before and after.
    for (r, c) in [(&before, homing(false)), (&after, homing(true))] {
        let cli = cli_evaluation(&c, "open", 30);
        assert_eq!(
            r.evaluation.successes as u64,
            cli["successes"].as_u64().unwrap()
        );
        assert_eq!(
            r.evaluation.mean_fitness,
            cli["mean_fitness"].as_f64().unwrap()
        );
    }
    assert!(
        after.evaluation.success_rate > before.evaluation.success_rate,
        "a homing UV sensor switched on reaches the goal more often ({} -> {})",
        before.evaluation.success_rate,
        after.evaluation.success_rate
    );
    assert_eq!(h.state().shown().unwrap().chromosome, homing(true));
    // The panel says so.
    let text = format!("success {} of 30 fresh trials", after.evaluation.successes);
    assert!(
        h.query_by_label_contains(&text).is_some(),
        "status line {text:?}"
    );
}

#[test]
fn lab_a_newer_edit_supersedes_a_pending_computation() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"), "central-mountain");
    open_lab(&mut h);
    // Several edits in successive frames, faster than the trials run: only the last
    // design's result is ever shown.
    for a in [10u16, 20, 30, 40] {
        h.state_mut()
            .apply(Action::Lab(LabAction::SetDesign(homing(true))), None);
        h.state_mut()
            .apply(Action::Lab(LabAction::Edit(LabEdit::Angle(8, a))), None);
        h.step();
    }
    step_until(&mut h, "the result", |s| s.lab().is_current());
    let r = h.state().lab().result.clone().unwrap();
    assert_eq!(r.chromosome.decode().sensors[8].angle_deg, 40);
    assert_eq!(h.state().shown().unwrap().chromosome, r.chromosome);
}

#[test]
fn lab_evolve_from_design_holds_it_at_index_0_of_generation_0() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("run");
    let s = studio(
        &out,
        "central-mountain",
        Automation {
            exit_after: Some(1),
            screenshot: None,
        },
    );
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), s);
    open_lab(&mut h);
    let design = homing(true);
    h.state_mut().apply(
        hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetDesign(design)),
        None,
    );
    h.step();
    h.get_by_label("Evolve from this design").click_accesskit();
    h.step();
    assert!(
        !h.state().lab().open,
        "the lab closes so the view follows the run"
    );
    step_until(&mut h, "generation 0", |s| s.live().summaries.len() == 1);
    // Read the run folder: config.toml records the rule, the checkpoint holds generation
    // 0 with the design at index 0.
    let dir = RunDir::open(&out).expect("run folder");
    let inputs = dir.inputs().expect("inputs");
    assert_eq!(inputs.config.ga.initial_design, Some(design));
    let toml = std::fs::read_to_string(out.join("config.toml")).unwrap();
    assert!(
        toml.contains(&format!("initial_design = \"{design}\"")),
        "{toml}"
    );
    let ck = dir.checkpoint().unwrap().expect("checkpoint");
    assert_eq!(ck.generation, 0);
    assert_eq!(ck.population[0], design);
    // The others are the random individuals of the plain run (seed 1).
    let mut plain = inputs.clone();
    plain.config.ga.initial_design = None;
    let p = hexevo::experiment::run::problem(&plain).expect("problem");
    let random = p.initial_population();
    assert_ne!(random[0], design);
    assert_eq!(ck.population[1..], random[1..]);

    // The view follows the new run; reopening the lab keeps it aside, "Take the shown
    // design" copies it, and closing the lab shows it again.
    step_until(&mut h, "generation 0's best shown", |s| {
        s.shown().and_then(|s| s.generation) == Some(0)
    });
    let best = h.state().shown().cloned().unwrap().chromosome;
    h.get_by_label("Open the design lab").click();
    h.step();
    step_until(&mut h, "the lab's result", |s| s.lab().is_current());
    assert_eq!(h.state().shown().unwrap().generation, None);
    h.get_by_label("Take the shown design").click_accesskit();
    h.step();
    assert_eq!(h.state().lab().chromosome, best);
    h.get_by_label("Close the design lab").click();
    h.step();
    assert!(!h.state().lab().open);
    assert_eq!(h.state().shown().unwrap().generation, Some(0));
}

#[test]
fn lab_save_and_load_round_trip_in_both_formats() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"), "central-mountain");
    open_lab(&mut h);
    // A chromosome with a raw angle gene of 360..511, which a loaded best.txt may hold.
    let mut c = homing(true);
    c.set_angle_code(3, 400);
    LabEdit::Gait(5, 9).apply(&mut c);
    let cfg = ExperimentConfig::load(None).unwrap();
    for name in ["design.json", "design.txt"] {
        let p = tmp.path().join(name);
        h.state_mut().apply(
            hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetDesign(c)),
            None,
        );
        h.state_mut().apply(Action::SaveDesign(p.clone()), None);
        assert_eq!(
            h.state().message(),
            Some(format!("saved the design to {}", p.display()).as_str())
        );
        h.state_mut().apply(
            hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetDesign(
                Chromosome::default(),
            )),
            None,
        );
        h.state_mut().apply(Action::LoadDesign(p.clone()), None);
        assert_eq!(h.state().lab().chromosome, c, "{name} round trip");
        // Formats the CLI reads: best.json through `encode`, the bits as a chromosome.
        let text = std::fs::read_to_string(&p).unwrap();
        if name.ends_with(".json") {
            assert_eq!(encode_text(&text, name, &cfg).unwrap(), c);
            let out = hexevo_output(&["encode", p.to_str().unwrap()]);
            assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), c.to_string());
        } else {
            assert_eq!(text, format!("{c}\n"));
        }
    }
    // A bad file: one line naming it, the design unchanged.
    let bad = tmp.path().join("bad.txt");
    std::fs::write(&bad, "0101\n").unwrap();
    h.state_mut().apply(Action::LoadDesign(bad.clone()), None);
    let m = h.state().message().map(str::to_string).unwrap();
    assert!(m.contains("bad.txt") && m.contains("212"), "{m}");
    assert_eq!(h.state().lab().chromosome, c);
    // Loading a run's best.json (written by `evolve`).
    let run = tmp.path().join("cli");
    common::run::evolve(
        &run,
        &["--env", "open", "--seed", "2", "--generations", "1"],
    );
    let best = RunDir::open(&run).unwrap().curves().unwrap()[0].chromosome;
    h.state_mut()
        .apply(Action::LoadDesign(run.join("best.json")), None);
    assert_eq!(h.state().lab().chromosome, best);
}

/// `hexevo evolve ARGS --out DIR` with the small config, asserting success.
fn evolve_small(out: &Path, args: &[&str]) {
    let small = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/small.toml");
    let mut all = vec!["--config", small.to_str().unwrap()];
    all.extend_from_slice(args);
    common::run::evolve(out, &all);
}

#[test]
fn cli_evolve_from_a_design_file_or_run_folder() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let design = homing(true);
    let json = tmp.path().join("design.json");
    let cfg = ExperimentConfig::load(None).unwrap();
    std::fs::write(
        &json,
        hexevo::experiment::design_file::design_json(&design, &cfg, None),
    )
    .unwrap();
    let txt = tmp.path().join("design.txt");
    std::fs::write(&txt, format!("{design}\n")).unwrap();
    let plain = tmp.path().join("plain");
    evolve_small(
        &plain,
        &[
            "--env",
            "central-mountain",
            "--seed",
            "4",
            "--generations",
            "1",
        ],
    );
    let plain_toml = std::fs::read_to_string(plain.join("config.toml")).unwrap();
    assert!(
        !plain_toml.contains("initial_design"),
        "absent, it is not written: existing run folders keep their config"
    );
    let random = RunDir::open(&plain).unwrap().checkpoint().unwrap().unwrap();
    for (name, from) in [("json", json.clone()), ("txt", txt.clone())] {
        let out = tmp.path().join(name);
        let from = from.to_str().unwrap();
        evolve_small(
            &out,
            &[
                "--env",
                "central-mountain",
                "--seed",
                "4",
                "--generations",
                "1",
                "--from",
                from,
            ],
        );
        let dir = RunDir::open(&out).unwrap();
        assert_eq!(dir.inputs().unwrap().config.ga.initial_design, Some(design));
        let ck = dir.checkpoint().unwrap().unwrap();
        assert_eq!(ck.population[0], design, "--from {name}");
        assert_eq!(ck.population[1..], random.population[1..]);
    }
    // A run folder: its final best.
    let from_run = tmp.path().join("from-run");
    evolve_small(
        &from_run,
        &[
            "--env",
            "open",
            "--seed",
            "1",
            "--generations",
            "1",
            "--from",
            plain.to_str().unwrap(),
        ],
    );
    let best = RunDir::open(&plain).unwrap().curves().unwrap()[0].chromosome;
    let ck = RunDir::open(&from_run)
        .unwrap()
        .checkpoint()
        .unwrap()
        .unwrap();
    assert_eq!(ck.population[0], best);
    // Bad input: one line naming the file, exit 2, no run folder.
    let bad = tmp.path().join("bad.json");
    std::fs::write(&bad, "{\"default_gait\": \"nope\"}").unwrap();
    let not = tmp.path().join("not-made");
    let out = hexevo_output(&[
        "evolve",
        "--env",
        "open",
        "--from",
        bad.to_str().unwrap(),
        "--out",
        not.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.json") && err.contains("nope"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(!not.exists(), "nothing half-written");
    // --from with --resume is refused.
    let out = hexevo_output(&[
        "evolve",
        "--resume",
        plain.to_str().unwrap(),
        "--from",
        from_run.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn cli_a_resumed_run_from_a_design_equals_an_uninterrupted_one() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let txt = tmp.path().join("design.txt");
    std::fs::write(&txt, format!("{}\n", homing(true))).unwrap();
    let from = txt.to_str().unwrap();
    let whole = tmp.path().join("whole");
    let parts = tmp.path().join("parts");
    let base = ["--env", "central-mountain", "--seed", "9", "--from", from];
    evolve_small(&whole, &[&base[..], &["--generations", "5"]].concat());
    evolve_small(&parts, &[&base[..], &["--generations", "2"]].concat());
    let out = hexevo_output(&[
        "evolve",
        "--resume",
        parts.to_str().unwrap(),
        "--generations",
        "5",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["generations.csv", "best.txt", "best.json"] {
        assert_eq!(
            std::fs::read(whole.join(f)).unwrap(),
            std::fs::read(parts.join(f)).unwrap(),
            "{f}"
        );
    }
    // The resumed run's config still records the design.
    let dir = RunDir::open(&parts).unwrap();
    assert_eq!(
        dir.inputs().unwrap().config.ga.initial_design,
        Some(homing(true))
    );
}

/// Snapshots of the studio with the lab open (the colony view through the wgpu paint
/// callback on lavapipe, as the window draws it), in both themes: `tests/golden/
/// studio_lab_{dark,light}.png` (`UPDATE_GOLDEN=1` rewrites them).
#[test]
fn lab_snapshots_in_both_themes() {
    let args = StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        // A fixed name (shown in the panels; never created: nothing is started).
        out: Some("runs/studio-lab-snapshot".into()),
        ..Default::default()
    };
    let mut s = studio_from_args(&args).expect("studio");
    let mut c = homing(true);
    for e in [
        LabEdit::Enable(0, true),
        LabEdit::Angle(0, 330),
        LabEdit::Enable(5, true),
        LabEdit::Angle(5, 90),
        LabEdit::Range(5, 12),
        LabEdit::Enable(11, true),
        LabEdit::Angle(11, 300),
        LabEdit::Range(11, 20),
    ] {
        e.apply(&mut c);
    }
    s.apply(Action::Lab(LabAction::SetDesign(c)), None);
    let mut h = common::studio::gpu_harness(s, [1280.0, 800.0]);
    open_lab(&mut h);
    step_until(&mut h, "the result", |s| {
        s.lab().is_current() && s.shown().is_some()
    });
    h.state_mut().apply(
        hexevo::app::Action::Lab(hexevo::app::action::LabAction::Pick(Some(8))),
        None,
    );
    common::studio::hold_at_end(&mut h);
    h.remove_cursor();
    common::studio::check_both_themes(&mut h, "studio_lab");
}

#[test]
fn lab_drag_a_cone_tip_and_a_knob_on_the_robot() {
    use hexevo::app::panels::lab::{handles, RobotCanvas};
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"), "open");
    open_lab(&mut h);
    let mut c = homing(true);
    LabEdit::Enable(5, true).apply(&mut c);
    LabEdit::Angle(5, 90).apply(&mut c);
    LabEdit::Range(5, 5).apply(&mut c);
    h.state_mut().apply(
        hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetDesign(c)),
        None,
    );
    h.step();
    h.step();
    let world = h.state().world().clone();
    let rect = h.state().lab().canvas_rect.expect("canvas drawn");
    let step = world.sensors.range_step;
    let cv = RobotCanvas::new(rect, world.robot.base_size, step * 31.0);
    let drag = |h: &mut Harness<'static, Studio>, from: egui::Pos2, to: egui::Pos2| {
        h.drag_at(from);
        h.step();
        h.hover_at(from + (to - from) * 0.5);
        h.step();
        h.hover_at(to);
        h.step();
        h.drop_at(to);
        h.step();
    };
    // uv#8's cone tip (434 cm, forward) dragged back to 10.4 steps from its mount: the
    // range snaps to 10 steps (140 cm).
    let hs = handles(&cv, &world, &c.decode(), 8);
    let to = hs.mount + RobotCanvas::dir(0.0) * (10.4 * step as f32 * cv.range_scale);
    drag(&mut h, hs.tip.unwrap(), to);
    let d = h.state().lab().chromosome.decode();
    assert_eq!(d.sensors[8].range_code, 10, "snapped to 140 cm");
    assert_eq!(
        d.sensors[8].angle_deg, 0,
        "the tip moves along the sensor's axis"
    );
    // ir#5's knob (pointing right) turned to point backwards.
    let hs = handles(&cv, &world, &d, 5);
    let to = hs.mount + RobotCanvas::dir(180.0) * 40.0;
    drag(&mut h, hs.knob, to);
    let d2 = h.state().lab().chromosome.decode();
    assert_eq!(d2.sensors[5].angle_deg, 180);
    assert_eq!(
        d2.sensors[8], d.sensors[8],
        "only the dragged sensor changed"
    );
    // The bits are the codec's, and the worker recomputes for the dragged design.
    let mut want = d;
    want.sensors[5].angle_deg = 180;
    assert_eq!(h.state().lab().chromosome.decode(), want);
    step_until(&mut h, "the recomputed result", |s| s.lab().is_current());
    assert_eq!(
        h.state().lab().result.as_ref().unwrap().chromosome,
        h.state().lab().chromosome
    );
}

/// Issue 21 item 2: the lab opens on the design on show (here the feeler lesson's, so "switch
/// that feeler off" is one click in its table), with "Take the shown design" at its top,
/// above the robot; reopened on the same design it keeps its own edits.
#[test]
fn lab_opens_on_the_shown_design_and_keeps_its_edits() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"), "central-mountain");
    h.state_mut()
        .open_lesson("feeler-at-ridge")
        .expect("lesson");
    let design = hexevo::experiment::lessons::lesson("feeler-at-ridge")
        .expect("lesson")
        .design;
    open_lab(&mut h);
    h.step();
    assert_eq!(
        h.state().lab().chromosome,
        design,
        "the lab opens on the design on show"
    );
    let take = h.get_by_label("Take the shown design").rect();
    let canvas = h.state().lab().canvas_rect.expect("the robot drawn");
    assert!(
        take.max.y <= canvas.min.y,
        "{take:?} above the robot {canvas:?}"
    );
    let mut d = design.decode();
    d.sensors[1].enabled = false;
    let edited = Chromosome::encode(&d);
    h.state_mut().apply(
        hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetDesign(edited)),
        None,
    );
    h.get_by_label("Close the design lab").click();
    h.step();
    h.step();
    assert!(!h.state().lab().open);
    h.get_by_label("Open the design lab").click();
    h.step();
    assert_eq!(h.state().lab().chromosome, edited, "the edits are kept");
}

/// In the page (issue 24 item 1) Save design is a download of the same bytes the desktop
/// writes, never a file write (which panicked there), and Load design opens the file picker;
/// the picked file's text loads as the file would. Driven natively: the studio in the
/// page's file mode, its outbox read as the page reads it.
#[test]
fn lab_in_the_page_saves_as_a_download_and_loads_from_the_picker() {
    use hexevo::app::files::{Mode, Pick};
    let tmp = tempfile::tempdir().expect("tempdir");
    // Tall enough that the whole lab is laid out on screen.
    let mut h = Harness::builder()
        .with_size([1280.0, 2400.0])
        .build_ui_state(
            |ui, s: &mut Studio| s.ui(ui, None),
            studio(
                &tmp.path().join("run"),
                "central-mountain",
                Automation::default(),
            ),
        );
    h.state_mut().set_file_mode(Mode::Downloads);
    open_lab(&mut h);
    let c = homing(true);
    let cfg = ExperimentConfig::load(None).unwrap();
    h.state_mut().apply(
        hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetDesign(c)),
        None,
    );
    h.state_mut().apply(
        hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetPath(
            "designs/mine.json".into(),
        )),
        None,
    );
    h.step();
    // The page's words on the button; the action it pushes is applied directly (a click
    // can miss while the lab's result moves the row).
    let _ = h.get_by_label("Download design");
    h.state_mut()
        .apply(Action::SaveDesign("designs/mine.json".into()), None);
    h.step();
    assert_eq!(
        h.state().message(),
        Some("downloaded the design as mine.json")
    );
    let d = h.state_mut().files_mut().take_downloads();
    assert_eq!(d.len(), 1, "one download");
    assert_eq!(
        (d[0].name.as_str(), d[0].mime),
        ("mine.json", "application/json")
    );
    let text = String::from_utf8(d[0].bytes.clone()).unwrap();
    assert_eq!(
        text,
        hexevo::experiment::design_file::design_json(&c, &cfg, None)
    );
    assert_eq!(
        encode_text(&text, "mine.json", &cfg).unwrap(),
        c,
        "parses back"
    );
    assert!(!tmp.path().join("designs").exists(), "nothing written");
    // Load: the picker, then the picked text.
    h.state_mut().apply(
        hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetDesign(
            Chromosome::default(),
        )),
        None,
    );
    h.state_mut().apply(
        hexevo::app::Action::Lab(hexevo::app::action::LabAction::SetPath(String::new())),
        None,
    );
    h.step();
    let _ = h.get_by_label("Load design…");
    h.state_mut().apply(Action::LoadDesign("".into()), None);
    h.step();
    assert_eq!(h.state_mut().files_mut().take_picks(), vec![Pick::Design]);
    assert_eq!(h.state().message(), Some("choose the design file to load"));
    h.state_mut().load_design_text("mine.json", &text).unwrap();
    assert_eq!(h.state().lab().chromosome, c);
    let e = h.state_mut().load_design_text("x.txt", "0101").unwrap_err();
    assert!(e.to_string().contains("x.txt"), "{e}");
    // The studio keeps running: a frame after all this draws.
    h.step();
}

/// A run's `generations.csv` opened alone (the page's picker; issue 24 item 5) is shown in
/// the applied world and says so, and it cannot be continued (the file holds neither its
/// world nor a checkpoint): Continue is refused in words, nothing restarts from generation 0.
#[test]
fn a_run_file_opened_alone_says_its_world_is_unknown_and_cannot_be_continued() {
    use hexevo::app::studio::CANNOT_CONTINUE_A_FILE;
    let tmp = tempfile::tempdir().expect("tempdir");
    let run = tmp.path().join("cli");
    common::run::evolve(
        &run,
        &["--env", "open", "--seed", "2", "--generations", "3"],
    );
    let csv = std::fs::read_to_string(run.join("generations.csv")).unwrap();
    let mut h = harness(&tmp.path().join("run"), "double-ridge");
    h.step();
    h.state_mut().apply(
        Action::OpenRunText {
            name: "generations.csv".into(),
            text: csv,
        },
        None,
    );
    h.step();
    let b = h.state().browsing().expect("browsing");
    assert!(b.from_file && b.curves.len() == 3);
    assert!(
        common::studio::has_text(&h, "its world is not in the file: shown in double-ridge"),
        "{:?}",
        common::studio::all_texts(&h)
    );
    h.state_mut().apply(Action::ContinueBrowsed(None), None);
    h.step();
    assert_eq!(h.state().message(), Some(CANNOT_CONTINUE_A_FILE));
    assert!(h.state().browsing().is_some(), "still browsing the file");
    assert_eq!(h.state().live().generations_done(), 0, "nothing restarted");
}
