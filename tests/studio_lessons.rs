//! The studio's lessons, presenter mode, keyboard shortcuts, tooltips and remembered
//! state, driven headlessly with egui_kittest; image snapshots of the main panels in both
//! themes (`tests/golden/studio_*.png`, `UPDATE_GOLDEN=1` rewrites them).

use std::collections::HashMap;
use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT, Queryable};
use egui_kittest::Harness;
mod common;

use common::studio::has_text;

use hexevo::app::lessons::{PRESENTER_FONT_SCALE, PRESENTER_REPLAY_SPEED};
use hexevo::app::remembered::{self, Remembered};
use hexevo::app::worker::RunState;
use hexevo::app::{studio_from_args, Studio, StudioArgs};
use hexevo::experiment::lessons::lesson;
use hexevo::experiment::{load_environment, ExperimentConfig};

fn args(out: &std::path::Path) -> StudioArgs {
    StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(out.to_path_buf()),
        ..Default::default()
    }
}

fn harness_of(studio: Studio) -> Harness<'static, Studio> {
    Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), studio)
}

fn harness(out: &std::path::Path) -> Harness<'static, Studio> {
    let mut studio = studio_from_args(&args(out)).expect("studio");
    studio.connect(|| {}).expect("worker");
    harness_of(studio)
}

/// The Lessons menu opens a lesson: the world (environment and noise profile) becomes the
/// lesson's, the design shown is the lesson's, and its text is on screen.
#[test]
fn studio_lesson_menu_sets_world_design_and_text() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    h.step();
    assert_eq!(h.state().env().name, "central-mountain");
    for name in ["double-ridge-evolved", "reality-gap"] {
        let l = lesson(name).expect("lesson");
        h.get_by_label("Lessons").click();
        h.step();
        h.step();
        h.get_by_label(&l.title).click();
        h.step();
        h.step();
        let s = h.state();
        let cfg = ExperimentConfig::load(None).expect("config");
        let env = load_environment(&l.env, &cfg).expect("env");
        assert_eq!(s.env(), &env, "{name}: the world on show is the lesson's");
        assert_eq!(s.plan().applied.env, l.env, "{name}: the next run is in it");
        let profile = l.profile.clone().unwrap_or(cfg.profile.clone());
        assert_eq!(s.plan().applied.profile, profile);
        let shown = s.shown().expect("a design is shown");
        assert_eq!(shown.chromosome, l.design, "{name}: the lesson's design");
        assert_eq!(shown.trials.len() as u32, cfg.trial.trials);
        // The trials are in the lesson's world and profile (reality-gap: 200 steps).
        let steps = cfg.noise_profile(&profile).expect("profile").steps as usize;
        assert!(shown.trials.iter().all(|t| t.frames.len() <= steps + 1));
        assert_eq!(shown.trials[0].blocks.len(), env.blocks.len());
        assert_eq!(
            s.lessons().open.as_ref().map(|l| l.name.as_str()),
            Some(name)
        );
        assert!(has_text(&h, &l.title), "{name}: the title is shown");
        assert!(has_text(&h, &l.try_[0]), "{name}: what to try is shown");
        assert!(has_text(&h, &l.watch[0]), "{name}: what to watch is shown");
    }
    // Start evolves in the lesson's world.
    h.get_by_label("Step").click();
    h.step();
    let t0 = Instant::now();
    while h.state().live().summaries.is_empty() {
        assert!(t0.elapsed() < Duration::from_secs(120), "no generation");
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    let p = h.state().live().problem.clone().expect("prepared");
    assert_eq!(p.env.name, "central-mountain");
    assert_eq!(h.state().live().config.profile, "reality-gap");
    // Closing the lesson keeps the world.
    h.get_by_label("Close").click();
    h.step();
    h.step();
    assert!(h.state().lessons().open.is_none());
    assert_eq!(h.state().env().name, "central-mountain");
    let gap = lesson("reality-gap").expect("lesson");
    assert!(!has_text(&h, &gap.try_[0]), "the lesson's text is gone");
}

/// `--lesson NAME` opens it at start; a bad name is a clear error before any window.
#[test]
fn studio_lesson_flag_opens_it_and_a_bad_name_is_an_error() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut a = args(&tmp.path().join("run"));
    a.lesson = Some("feeler-at-ridge".into());
    let s = studio_from_args(&a).expect("studio");
    assert_eq!(s.env().name, "single-left-ridge");
    assert_eq!(
        s.shown().map(|d| d.chromosome),
        Some(lesson("feeler-at-ridge").expect("lesson").design)
    );
    assert!(!s.lessons().presenter);
    a.presenter = true;
    let s = studio_from_args(&a).expect("studio");
    assert!(
        s.lessons().presenter,
        "--presenter starts in presenter mode"
    );
    assert_eq!(s.replay().speed, PRESENTER_REPLAY_SPEED, "in slow motion");
    a.lesson = Some("no-such-lesson".into());
    let e = studio_from_args(&a).err().expect("an error").to_string();
    assert!(
        e.contains("unknown lesson \"no-such-lesson\"") && e.contains("uv-homing"),
        "{e}"
    );
}

/// Space plays and holds the replay, the arrows step it, Home and End jump, `?` opens the
/// shortcuts window and Esc closes it, P is presenter mode: large text, slow motion,
/// the side panels hidden; a text field keeps its keys.
#[test]
fn studio_shortcuts_play_step_help_and_presenter() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    h.step();
    h.state_mut().open_lesson("uv-homing").expect("lesson");
    h.step();
    assert!(h.state().replay().playing, "a lesson's replay plays");
    h.key_press(egui::Key::Space);
    h.step();
    assert!(!h.state().replay().playing, "Space holds it");
    let f0 = h.state().replay().frame.floor();
    h.key_press(egui::Key::Space);
    h.step();
    assert!(h.state().replay().playing, "Space plays it again");
    h.key_press(egui::Key::Space);
    h.step();
    h.key_press(egui::Key::Home);
    h.step();
    assert_eq!(h.state().replay().frame, 0.0);
    for _ in 0..3 {
        h.key_press(egui::Key::ArrowRight);
        h.step();
    }
    assert_eq!(h.state().replay().frame, 3.0, "Right steps forward");
    assert!(!h.state().replay().playing);
    h.key_press(egui::Key::ArrowLeft);
    h.step();
    assert_eq!(h.state().replay().frame, 2.0, "Left steps back");
    // Issue 21 item 5: every press counts, also when a frame holds several (10 presses
    // 20 ms apart arrive in one or two frames of a busy window).
    for _ in 0..10 {
        h.key_press(egui::Key::ArrowRight);
    }
    h.step();
    assert_eq!(
        h.state().replay().frame,
        12.0,
        "ten presses in one frame, ten steps"
    );
    for _ in 0..4 {
        h.key_press(egui::Key::ArrowLeft);
    }
    h.key_press(egui::Key::ArrowRight);
    h.step();
    assert_eq!(h.state().replay().frame, 9.0, "four back and one forward");
    h.key_press(egui::Key::Space);
    h.key_press(egui::Key::Space);
    h.step();
    assert!(
        !h.state().replay().playing,
        "Space twice in a frame plays and holds"
    );
    h.key_press(egui::Key::End);
    h.step();
    let last = h.state().shown().expect("shown").trials[0].frames.len() - 1;
    assert_eq!(h.state().replay().frame, last as f32);
    h.key_press(egui::Key::ArrowRight);
    h.step();
    assert_eq!(h.state().replay().frame, last as f32, "clamped at the end");
    assert!(f0 >= 0.0);

    // `?` lists the shortcuts; Esc closes the list.
    assert!(!has_text(&h, "replay one step back"));
    h.key_press(egui::Key::Questionmark);
    h.step();
    h.step();
    assert!(h.state().lessons().shortcuts_open);
    for t in [
        "Space",
        "play / hold the replay",
        "replay one step back",
        "Ctrl +",
        "Ctrl Z",
        "Ctrl Shift Z",
        "undo the last edit of the world",
    ] {
        assert!(has_text(&h, t), "the shortcuts window lists {t:?}");
    }
    h.key_press(egui::Key::Escape);
    h.step();
    h.step();
    assert!(!h.state().lessons().shortcuts_open);
    assert!(!has_text(&h, "replay one step back"));

    // P: presenter mode.
    let speed = h.state().replay().speed;
    assert!(has_text(&h, "Experiment"));
    let size = |h: &Harness<'static, Studio>| {
        h.ctx
            .global_style()
            .text_styles
            .get(&egui::TextStyle::Body)
            .expect("body")
            .size
    };
    let body = size(&h);
    h.key_press(egui::Key::P);
    h.step();
    h.step();
    assert!(h.state().lessons().presenter);
    assert_eq!(h.state().replay().speed, PRESENTER_REPLAY_SPEED);
    assert!(!has_text(&h, "Experiment"), "the side panels are hidden");
    assert!(!has_text(&h, "Colony view legend"));
    assert!(has_text(&h, "One UV sensor homing"), "the lesson stays");
    assert!(
        (size(&h) - body * PRESENTER_FONT_SCALE).abs() < 1e-3,
        "large text"
    );
    h.key_press(egui::Key::Escape);
    h.step();
    h.step();
    assert!(!h.state().lessons().presenter, "Esc leaves presenter mode");
    assert_eq!(h.state().replay().speed, speed, "the speed is given back");
    assert!((size(&h) - body).abs() < 1e-3);
    assert!(has_text(&h, "Experiment"));

    // A text field keeps its keys: Space typed into the seed field does not hold the replay.
    h.key_press(egui::Key::Space);
    h.step();
    let playing = h.state().replay().playing;
    h.get_by_label("or TOML file").click();
    h.step();
    h.key_press(egui::Key::Space);
    h.step();
    assert_eq!(
        h.state().replay().playing,
        playing,
        "Space went to the text field"
    );
}

/// The roles of the controls a user operates.
const CONTROLS: [Role; 8] = [
    Role::Button,
    Role::CheckBox,
    Role::Slider,
    Role::SpinButton,
    Role::ComboBox,
    Role::TextInput,
    Role::RadioButton,
    Role::Switch,
];

/// The controls on screen with no hover text: (role, name).
fn controls_without_tooltip(h: &Harness<'static, Studio>) -> Vec<String> {
    let mut bad = Vec::new();
    let mut n = 0;
    for node in h.root().children_recursive() {
        let a = node.accesskit_node();
        if !CONTROLS.contains(&a.role()) {
            continue;
        }
        n += 1;
        if a.description().is_none_or(|d| d.trim().is_empty()) {
            bad.push(format!(
                "{:?} {:?}",
                a.role(),
                a.label().unwrap_or_default()
            ));
        }
    }
    assert!(
        n > 5,
        "only {n} controls found: the walk is not seeing the UI"
    );
    bad
}

/// Every button, checkbox, slider, drag value, combo box and text field has hover text,
/// in every state of the studio: idle, with a design shown, browsing a run, a lesson open,
/// the Lessons menu open, presenter mode.
#[test]
fn studio_every_control_has_a_tooltip() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let cli = tmp.path().join("cli");
    common::run::evolve(
        &cli,
        &["--env", "open", "--seed", "3", "--generations", "2"],
    );
    let mut h = harness(&tmp.path().join("run"));
    let check = |h: &mut Harness<'static, Studio>, state: &str| {
        h.step();
        h.step();
        let bad = controls_without_tooltip(h);
        assert!(
            bad.is_empty(),
            "{state}: controls without hover text: {bad:?}"
        );
    };
    check(&mut h, "idle");
    // An edited setting shows Apply and Revert.
    {
        let mut s = h.state().plan().settings.clone();
        s.seed = 2;
        h.state_mut()
            .apply(hexevo::app::Action::EditSettings(Box::new(s)), None);
    }
    check(&mut h, "edited settings");
    {
        let mut s = h.state().plan().settings.clone();
        s.seed = 1;
        h.state_mut()
            .apply(hexevo::app::Action::EditSettings(Box::new(s)), None);
    }
    h.get_by_label("Step").click();
    h.step();
    let t0 = Instant::now();
    while !(h.state().live().state == RunState::Paused && h.state().shown().is_some()) {
        assert!(t0.elapsed() < Duration::from_secs(120), "no generation");
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    check(&mut h, "a generation shown");
    h.state_mut().apply(
        hexevo::app::Action::SetPace(hexevo::app::worker::Pace::PerSecond(2.0)),
        None,
    );
    check(&mut h, "a pace rate");
    h.state_mut().open_run(&cli).expect("open");
    check(&mut h, "browsing");
    h.state_mut().apply(hexevo::app::Action::BackToLive, None);
    h.state_mut().open_lesson("uv-homing").expect("lesson");
    check(&mut h, "a lesson");
    h.get_by_label("Lessons").click();
    check(&mut h, "the Lessons menu");
    h.key_press(egui::Key::Escape);
    h.key_press(egui::Key::Questionmark);
    check(&mut h, "the shortcuts window");
    h.state_mut()
        .apply(hexevo::app::Action::SetPresenter(true), None);
    check(&mut h, "presenter mode");
}

/// A `Storage` in memory, as eframe's file storage is on disk (same `ron` values).
#[derive(Default)]
struct MemStorage(HashMap<String, String>);

impl eframe::Storage for MemStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_string(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

/// The last folder opened is remembered through eframe's storage and put back in the run
/// browser by the next session; transient state (the lesson, presenter mode, the run) is not
/// saved; a given `--run` wins over the remembered folder.
#[test]
fn studio_remembers_the_last_folder() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let cli = tmp.path().join("cli");
    common::run::evolve(
        &cli,
        &["--env", "open", "--seed", "3", "--generations", "1"],
    );
    let mut a = studio_from_args(&args(&tmp.path().join("a"))).expect("studio");
    a.open_run(&cli).expect("open");
    a.open_lesson("uv-homing").expect("lesson");
    a.set_presenter(true);
    let mut storage = MemStorage::default();
    remembered::save(&mut storage, a.remembered());
    let text = storage
        .0
        .get(remembered::STORAGE_KEY)
        .expect("saved")
        .clone();
    assert!(text.contains(&cli.display().to_string()), "{text}");
    assert!(
        !text.contains("uv-homing") && !text.contains("presenter"),
        "{text}"
    );

    let mut b = studio_from_args(&args(&tmp.path().join("b"))).expect("studio");
    assert_ne!(b.browser().path, cli.display().to_string());
    let r = remembered::load(&storage).expect("loads");
    assert_eq!(&r, a.remembered());
    b.restore(r.clone());
    assert_eq!(b.browser().path, cli.display().to_string());
    assert!(b.lessons().open.is_none() && !b.lessons().presenter);
    // The restored folder opens from the browser's field.
    let mut h = harness_of(b);
    h.step();
    h.get_by_label("Open").click();
    h.step();
    assert!(h.state().browsing().is_some(), "{:?}", h.state().message());

    // A folder opened in this session (`--run`) wins over the remembered one, and is what
    // this session remembers.
    let other = tmp.path().join("other");
    common::run::evolve(
        &other,
        &["--env", "open", "--seed", "4", "--generations", "1"],
    );
    let mut c_args = args(&tmp.path().join("c"));
    c_args.run = Some(other.clone());
    let mut c = studio_from_args(&c_args).expect("studio");
    c.restore(r);
    assert_eq!(c.browser().path, other.display().to_string());
    assert_eq!(
        c.remembered().last_folder,
        Some(other.display().to_string())
    );

    // An unreadable value is ignored, not a failure.
    let mut junk = MemStorage::default();
    junk.0.insert(remembered::STORAGE_KEY.into(), "(((".into());
    assert_eq!(remembered::load(&junk), None);
    let _ = Remembered::default();
}

/// The main panels as the window draws them (the colony through the wgpu paint callback,
/// lavapipe), with a lesson open, in both themes, and presenter mode: compared with
/// `tests/golden/studio_lesson_{dark,light}.png` and `studio_presenter_dark.png`.
#[test]
fn studio_snapshots_of_the_main_panels_in_both_themes() {
    // A fixed folder name (never created: no worker runs), so the status bar's text is
    // the same on every machine.
    let mut a = args(std::path::Path::new("runs/snapshot"));
    a.lesson = Some("feeler-at-ridge".into());
    let mut studio = studio_from_args(&a).expect("studio");
    studio.apply(
        hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::Seek(true)),
        None,
    );
    let mut h = common::studio::gpu_harness(studio, [1280.0, 800.0]);
    let mut failures = Vec::new();
    for (name, dark, presenter) in [
        ("studio_lesson_dark", true, false),
        ("studio_lesson_light", false, false),
        ("studio_presenter_dark", true, true),
    ] {
        h.state_mut()
            .apply(hexevo::app::Action::SetDark(dark), None);
        h.state_mut()
            .apply(hexevo::app::Action::SetPresenter(presenter), None);
        h.state_mut().apply(
            hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::Seek(true)),
            None,
        );
        for _ in 0..3 {
            h.step();
        }
        let img = h.render().expect("render");
        if let Err(e) = common::golden::check(name, &img) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Issue 21 items 7 and 13: a lesson opens on the trial its text is about (the feeler
/// lesson's trial 1 gets past the ridge to the goal; its trial 0 does not), and a sensor
/// slot selected before does not stay highlighted in the next lesson's design.
#[test]
fn studio_lesson_opens_on_its_trial_and_clears_the_selected_slot() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut s = studio_from_args(&args(&tmp.path().join("run"))).expect("studio");
    s.open_lesson("feeler-at-ridge").expect("lesson");
    let l = lesson("feeler-at-ridge").expect("lesson");
    assert_eq!(l.trial, 1);
    assert_eq!(
        s.replay().trial,
        1,
        "the replay opens on the lesson's trial"
    );
    let shown = s.shown().expect("shown");
    assert!(
        shown.trials[1].outcome.reached_at.is_some(),
        "trial 1 reaches the goal, as the text says"
    );
    assert!(
        shown.trials[0].outcome.reached_at.is_none(),
        "trial 0 misses (the reason the lesson names trial 1)"
    );
    s.apply(hexevo::app::Action::SelectSlot(Some(1)), None);
    assert_eq!(s.selected_slot(), Some(1));
    s.open_lesson("uv-homing").expect("lesson");
    assert_eq!(
        s.selected_slot(),
        None,
        "no slot highlighted in the new design"
    );
    assert_eq!(s.replay().trial, 0, "uv-homing names no trial: trial 0");
}

/// A lesson started while a run evolves asks first (issue 24 item 4): "Keep the run"
/// leaves the run as it was, "Start the lesson" opens it. In the page (downloads mode) it
/// asks once the run has any generation, running or not, and the page's picked files
/// (an environment, a run's file) ask the same; with no generation nothing is asked.
#[test]
fn starting_a_lesson_during_a_run_asks_before_leaving_it() {
    use hexevo::app::files::Mode;
    use hexevo::app::worker::Command;
    use hexevo::app::Action;
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    h.step();
    let l = lesson("feeler-at-ridge").expect("lesson");
    // Nothing evolved: no question.
    assert!(h
        .state()
        .discard_question(&Action::OpenLesson(l.name.clone()))
        .is_none());
    h.state_mut().apply(Action::Command(Command::Start), None);
    common::studio::step_until(&mut h, "a generation", |s| s.live().generations_done() >= 1);
    h.state_mut()
        .apply(Action::OpenLesson(l.name.clone()), None);
    h.step();
    h.step();
    let q = h.state().pending_discard().expect("asked").text.clone();
    assert!(
        q.starts_with("Starting the lesson stops the run evolving (generation "),
        "{q}"
    );
    assert!(has_text(&h, "Leave the run?"), "the question is on screen");
    assert!(h.state().lessons().open.is_none(), "not opened yet");
    h.get_by_label("Keep the run").click();
    h.run();
    assert!(h.state().pending_discard().is_none());
    assert!(
        h.state().lessons().open.is_none(),
        "kept the run, no lesson"
    );
    assert_eq!(h.state().env().name, "central-mountain");
    h.state_mut()
        .apply(Action::OpenLesson(l.name.clone()), None);
    h.step();
    h.step();
    h.get_by_label("Start the lesson").click();
    h.run();
    assert!(h.state().lessons().open.is_some(), "the lesson opened");
    assert_eq!(h.state().env().name, l.env);

    // The page: a run with a generation, paused, still asks; so do picked files.
    let mut studio = studio_from_args(&args(&tmp.path().join("page"))).expect("studio");
    studio.set_file_mode(Mode::Downloads);
    studio.connect(|| {}).expect("worker");
    let mut h = harness_of(studio);
    h.step();
    h.state_mut().apply(Action::Command(Command::Step), None);
    common::studio::step_until(&mut h, "one generation", |s| {
        s.live().generations_done() >= 1 && s.live().state != RunState::Running
    });
    for a in [
        Action::OpenLesson(l.name.clone()),
        Action::OpenEnvironmentText {
            name: "w.toml".into(),
            text: String::new(),
        },
        Action::OpenRunText {
            name: "generations.csv".into(),
            text: String::new(),
        },
    ] {
        let q = h.state().discard_question(&a).expect("the page asks").text;
        assert!(
            q.contains("ends the run in this page") && q.contains("downloaded"),
            "{q}"
        );
    }
}

/// The question before a run is left behind, in the page after one generation, drawn in
/// both themes (`tests/golden/studio_discard_{dark,light}.png`).
#[test]
fn the_discard_question_in_both_themes() {
    use hexevo::app::Action;
    let mut h = common::studio::page_studio_after_one_generation(
        "runs/studio-discard-snapshot",
        [1280.0, 800.0],
    );
    h.state_mut()
        .apply(Action::OpenLesson("feeler-at-ridge".into()), None);
    common::studio::check_both_themes(&mut h, "studio_discard");
}

/// Stale text (issue 24 item 9): closing a lesson clears the status line that named it, and
/// once the world is edited the replay line no longer quotes the trial's outcome from the
/// world before the edit ("goal at step N"), it says the trials were recorded before it.
#[test]
fn closing_a_lesson_and_editing_the_world_leave_no_stale_text() {
    use hexevo::app::Action;
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    h.step();
    let l = lesson("uv-homing").expect("lesson");
    h.state_mut()
        .apply(Action::OpenLesson(l.name.clone()), None);
    h.step();
    assert_eq!(
        h.state().message(),
        Some(format!("lesson: {}", l.title).as_str())
    );
    h.state_mut().apply(Action::CloseLesson, None);
    h.step();
    assert_eq!(h.state().message(), None, "the lesson's line is gone");
    assert!(h.state().shown().is_some(), "its design stays on show");
    let outcome =
        |h: &Harness<'static, Studio>| has_text(h, "goal at step") || has_text(h, "missed (");
    h.step();
    assert!(outcome(&h), "the replay line quotes the trial's outcome");
    h.state_mut().apply(Action::EditWorld(true), None);
    h.step();
    assert!(outcome(&h), "opening the editor changes nothing yet");
    let goal = h.state().editor().draft.goal;
    h.state_mut().apply(
        Action::Editor(hexevo::app::action::EditorAction::Move(
            hexevo::app::editor::Item::Goal,
            glam::DVec2::new(goal[0], goal[1] - 30.0),
        )),
        None,
    );
    h.state_mut().apply(Action::WorldEdited, None);
    h.step();
    h.step();
    assert!(!outcome(&h), "no outcome from the world before the edit");
    assert!(has_text(&h, "recorded before the edit"));
}

/// The theme chosen is remembered (issue 24 item 9: the page forgot it on a reload): the
/// toggle records it, and it survives eframe's storage round trip.
#[test]
fn the_chosen_theme_is_remembered() {
    use hexevo::app::Action;
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    h.step();
    assert!(h.state().dark());
    assert_eq!(h.state().remembered().dark, None, "nothing chosen yet");
    h.state_mut().apply(Action::ToggleTheme, None);
    assert_eq!(h.state().remembered().dark, Some(false));
    let text = serde_json::to_string(&h.state().remembered()).unwrap();
    let back: Remembered = serde_json::from_str(&text).unwrap();
    assert_eq!(back.dark, Some(false));
    // A value saved before the theme was remembered still loads.
    let old: Remembered = serde_json::from_str(r#"{"last_folder":"runs/x"}"#).unwrap();
    assert_eq!(
        (old.last_folder.as_deref(), old.dark),
        (Some("runs/x"), None)
    );
}
