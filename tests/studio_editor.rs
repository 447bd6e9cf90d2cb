//! The world editor (issue 10 item 2.1) driven headlessly with egui_kittest: drag a block
//! and the goal in the colony view and save (the file moves them by the drag in world
//! units, and `hexevo envs show` and `hexevo evolve` read it); add, delete, undo and redo
//! with the buttons and the shortcuts; an invalid placement shows the validator's message
//! and nothing is saved; "Start a run in it" evolves in the edited world, as the CLI does
//! in the saved file; and image snapshots of the editor in both themes (wgpu on lavapipe,
//! `UPDATE_GOLDEN=1` rewrites them).

use std::path::Path;

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use glam::Vec2;
mod common;

use common::cli::hexevo_output;
use common::studio::{all_texts, has_text, step_until};

use hexevo::app::action::EditorAction;
use hexevo::app::editor::Item;
use hexevo::app::view::{to_scene, to_screen};
use hexevo::app::worker::RunState;
use hexevo::app::{Action, Studio};
use hexevo::experiment::config::environment_toml;
use hexevo::experiment::{load_environment, ExperimentConfig};

fn studio(out: &Path) -> Studio {
    common::studio::studio_at(out)
}

fn harness(out: &Path) -> Harness<'static, Studio> {
    Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), studio(out))
}

/// Opens the editor with its button.
fn open_editor(h: &mut Harness<'static, Studio>) {
    h.step();
    h.get_by_label("Edit this world").click();
    h.step();
    h.step();
    assert!(h.state().editor().active, "the editor is open");
}

/// Where scene point `p` is on screen in the last frame.
fn screen_of(h: &Harness<'static, Studio>, p: Vec2) -> egui::Pos2 {
    let g = h.state().view_geometry().expect("the view was drawn");
    to_screen(&g.camera, g.view, p)
}

/// Drags with the mouse from `from` to `to` (screen points) in several moves, and returns
/// the drag in world units, from the view's camera.
fn drag(h: &mut Harness<'static, Studio>, from: egui::Pos2, to: egui::Pos2) -> Vec2 {
    let g = h.state().view_geometry().expect("the view was drawn");
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    for k in 1..=4 {
        h.hover_at(from + (to - from) * (k as f32 / 4.0));
        h.step();
    }
    h.drop_at(to);
    h.step();
    h.step();
    to_scene(&g.camera, g.view, to) - to_scene(&g.camera, g.view, from)
}

/// Drags block 3 of `env` (central-mountain), grabbed off-centre, 40 points right and 25
/// down; returns how far it moved in world units.
fn drag_block_3(h: &mut Harness<'static, Studio>, env: &hexevo::sim::Environment) -> Vec2 {
    let [bx, by] = env.blocks[3];
    let from = screen_of(h, Vec2::new(bx as f32 + 4.0, by as f32 - 3.0));
    let d = drag(h, from, from + egui::vec2(40.0, 25.0));
    assert!(d.length() > 10.0, "the drag is {d:?} world units");
    d
}

#[test]
fn editor_drag_a_block_and_the_goal_then_save() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    open_editor(&mut h);
    let cfg = ExperimentConfig::shipped();
    let before = load_environment("central-mountain", &cfg).unwrap();
    let [bx, by] = before.blocks[3];
    let d = drag_block_3(&mut h, &before);
    assert!(!h.state().editor().dragging(), "the drop ends the drag");
    // The goal, 20 points up.
    let g0 = cfg.colony.goal;
    let from = screen_of(&h, Vec2::new(g0[0] as f32, g0[1] as f32));
    let dg = drag(&mut h, from, from + egui::vec2(-6.0, -20.0));
    assert!(has_text(&h, "valid: the start area"), "{:?}", all_texts(&h));

    let file = tmp.path().join("edited.toml");
    h.state_mut().apply(
        hexevo::app::Action::Editor(hexevo::app::action::EditorAction::SetPath(
            file.display().to_string(),
        )),
        None,
    );
    h.get_by_label("Save").click();
    h.step();
    let text = std::fs::read_to_string(&file).expect("saved");
    let saved = load_environment(file.to_str().unwrap(), &cfg).expect("the file loads");
    let near = |got: f64, want: f64| (got - want).abs() <= 0.051;
    assert!(
        near(saved.blocks[3][0], bx + d.x as f64) && near(saved.blocks[3][1], by + d.y as f64),
        "block 3 at {:?}, expected ({bx}, {by}) + {d:?}",
        saved.blocks[3]
    );
    for (i, (a, b)) in saved.blocks.iter().zip(&before.blocks).enumerate() {
        if i != 3 {
            assert_eq!(a, b, "block {i} did not move");
        }
    }
    let goal = saved.goal.expect("the file names the goal");
    assert!(
        near(goal[0], g0[0] + dg.x as f64) && near(goal[1], g0[1] + dg.y as f64),
        "goal at {goal:?}, expected {g0:?} + {dg:?}"
    );
    assert_eq!(saved.ir_light, Some(cfg.colony.ir_light));
    assert_eq!(saved.start, Some(cfg.robot.start));

    // `hexevo envs show FILE` prints the file as it is, then its difficulty as comment
    // lines; `hexevo evolve --env FILE` runs in it and its run folder records the edited
    // world.
    let show = hexevo_output(&["envs", "show", file.to_str().unwrap()]);
    assert!(
        show.status.success(),
        "{}",
        String::from_utf8_lossy(&show.stderr)
    );
    let shown = String::from_utf8_lossy(&show.stdout);
    let rest = shown
        .strip_prefix(text.as_str())
        .expect("envs show starts with the file");
    assert!(
        rest.starts_with("# difficulty") && rest.lines().all(|l| l.starts_with('#')),
        "{rest}"
    );
    let run = tmp.path().join("cli-run");
    common::run::evolve(
        &run,
        &[
            "--env",
            file.to_str().unwrap(),
            "--seed",
            "1",
            "--generations",
            "1",
        ],
    );
    let inputs = hexevo::experiment::RunDir::open(&run)
        .and_then(|d| d.inputs())
        .expect("run folder");
    assert_eq!(inputs.env, saved);
    assert_eq!(
        inputs.config.colony.goal, goal,
        "config.toml records the goal"
    );
    assert_eq!(
        std::fs::read_to_string(run.join("environment.toml")).unwrap(),
        text
    );
}

#[test]
fn editor_add_delete_undo_redo() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    open_editor(&mut h);
    let n = h.state().editor().draft.blocks.len();
    let world_blocks = |h: &Harness<'static, Studio>| h.state().env().blocks.len();
    h.get_by_label("Add block").click();
    h.step();
    h.step();
    assert_eq!(h.state().editor().draft.blocks.len(), n + 1);
    assert_eq!(world_blocks(&h), n + 1, "the view shows the added block");
    assert_eq!(h.state().editor().selected, Some(Item::Block(n)));
    assert_eq!(
        h.state().editor().check(),
        Ok(()),
        "it is placed where it is valid"
    );
    let added = h.state().editor().draft.blocks[n];
    h.get_by_label("Delete block").click();
    h.step();
    h.step();
    assert_eq!(h.state().editor().draft.blocks.len(), n);
    assert_eq!(world_blocks(&h), n);
    // Ctrl+Z restores the deleted block, Ctrl+Shift+Z deletes it again, the Undo button
    // restores it once more.
    let ctrl = egui::Modifiers::COMMAND | egui::Modifiers::CTRL;
    h.key_press_modifiers(ctrl, egui::Key::Z);
    h.step();
    h.step();
    assert_eq!(h.state().editor().draft.blocks.len(), n + 1);
    assert_eq!(h.state().editor().draft.blocks[n], added);
    assert_eq!(world_blocks(&h), n + 1);
    h.key_press_modifiers(ctrl | egui::Modifiers::SHIFT, egui::Key::Z);
    h.step();
    h.step();
    assert_eq!(h.state().editor().draft.blocks.len(), n);
    h.get_by_label("Undo").click();
    h.step();
    h.step();
    assert_eq!(h.state().editor().draft.blocks.len(), n + 1);
    h.get_by_label("Redo").click();
    h.step();
    assert_eq!(h.state().editor().draft.blocks.len(), n);
    // Undo back to the start: the draft is central-mountain again.
    while h.state().editor().can_undo() {
        h.get_by_label("Undo").click();
        h.step();
    }
    let cfg = ExperimentConfig::shipped();
    let original = load_environment("central-mountain", &cfg).unwrap();
    assert_eq!(h.state().editor().draft.blocks, original.blocks);
    // Done shows the run's world again.
    h.get_by_label("Done").click();
    h.step();
    assert!(!h.state().editor().active);
    assert_eq!(h.state().env(), &original);
}

#[test]
fn editor_invalid_placement_shows_the_message_and_is_not_saved() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    open_editor(&mut h);
    let file = tmp.path().join("bad.toml");
    h.state_mut().apply(
        hexevo::app::Action::Editor(hexevo::app::action::EditorAction::SetPath(
            file.display().to_string(),
        )),
        None,
    );
    // Block 1 (120, 135) dragged onto the start area (40, 150).
    let from = screen_of(&h, Vec2::new(120.0, 135.0));
    let to = screen_of(&h, Vec2::new(55.0, 150.0));
    drag(&mut h, from, to);
    let want = h
        .state()
        .editor()
        .environment()
        .validate(
            &ExperimentConfig::shipped().colony,
            &ExperimentConfig::shipped().robot,
        )
        .expect_err("block 1 now blocks the start")
        .to_string();
    assert!(want.starts_with("blocks[1]"), "{want}");
    assert!(
        has_text(&h, &format!("invalid: {want}")),
        "the panel shows the validator's message: {:?}",
        all_texts(&h)
    );
    assert_eq!(h.state().editor().invalid_item(), Some(Item::Block(1)));
    h.get_by_label("Save").click();
    h.step();
    h.get_by_label("Start a run in it").click();
    h.step();
    assert!(!file.exists(), "the disabled buttons saved nothing");
    // The action itself refuses too (a panel cannot bypass the check).
    h.state_mut().apply(Action::SaveWorld(file.clone()), None);
    h.state_mut().apply(Action::RunInEditedWorld, None);
    assert!(!file.exists(), "nothing is written");
    assert_eq!(
        h.state().editor().message.as_deref(),
        Some(format!("not saved: {want}").as_str())
    );
    assert!(h.state().editor().active, "no run was started");
    h.step();
    // Undo puts the block back, and the message goes.
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::CTRL,
        egui::Key::Z,
    );
    h.step();
    h.step();
    assert_eq!(h.state().editor().check(), Ok(()));
    assert!(!has_text(&h, "invalid:"));
}

/// "Start a run in it": the live run evolves in the edited world, exactly as `hexevo
/// evolve --env FILE` does with the saved file, and its folder records that world.
#[test]
fn editor_start_a_run_in_it_equals_the_cli_in_the_saved_file() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("run");
    let mut s = studio(&out);
    let mut settings = s.plan().settings.clone();
    settings.population = 16;
    settings.generations = 2;
    s.apply(Action::EditSettings(Box::new(settings)), None);
    s.connect(|| {}).expect("worker");
    let mut h = Harness::builder()
        .with_size([1280.0, 800.0])
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), s);
    open_editor(&mut h);
    let from = screen_of(&h, Vec2::new(150.0, 105.0));
    drag(&mut h, from, from + egui::vec2(0.0, -30.0));
    let file = tmp.path().join("moved.toml");
    h.state_mut().apply(
        hexevo::app::Action::Editor(hexevo::app::action::EditorAction::SetPath(
            file.display().to_string(),
        )),
        None,
    );
    let edited = h.state().editor().environment();
    assert_ne!(edited.blocks[0], [150.0, 105.0], "block 0 moved");
    h.get_by_label("Start a run in it").click();
    h.step();
    step_until(&mut h, "the run to finish", |s| {
        s.live().state == RunState::Finished
    });
    assert!(!h.state().editor().active, "the view shows the run");
    assert_eq!(
        h.state().env(),
        &edited,
        "the world on show is the edited one"
    );
    assert_eq!(h.state().live().run_dir.as_deref(), Some(out.as_path()));
    assert_eq!(
        std::fs::read_to_string(out.join("environment.toml")).unwrap(),
        environment_toml(&edited)
    );
    let cli = tmp.path().join("cli");
    let config = tmp.path().join("small.toml");
    std::fs::write(&config, "[ga]\npopulation = 16\n").unwrap();
    common::run::evolve(
        &cli,
        &[
            "--env",
            file.to_str().unwrap(),
            "--config",
            config.to_str().unwrap(),
            "--seed",
            "1",
            "--generations",
            "2",
        ],
    );
    for f in ["generations.csv", "config.toml", "environment.toml"] {
        assert_eq!(
            std::fs::read_to_string(out.join(f)).unwrap(),
            std::fs::read_to_string(cli.join(f)).unwrap(),
            "{f}: the studio's run equals the CLI's in the saved file"
        );
    }
}

/// Image snapshots of the editor in both themes, drawn through the wgpu colony view
/// (lavapipe) as the window draws it: the jitter boxes, the handles, a selected block and
/// an invalid one with the panel's message.
#[test]
fn editor_snapshots_in_both_themes() {
    // A fixed run folder name (never created: nothing is started), so the panels' text is
    // the same on every machine.
    let mut s = studio(Path::new("runs/editor-snapshot"));
    s.apply(Action::EditWorld(true), None);
    // Block 1 too close to the start area (invalid), block 6 selected.
    s.apply(
        Action::Editor(EditorAction::Move(
            Item::Block(1),
            glam::DVec2::new(70.0, 135.0),
        )),
        None,
    );
    s.apply(
        Action::Editor(EditorAction::Select(Some(Item::Block(6)))),
        None,
    );
    s.apply(Action::WorldEdited, None);
    let mut h = common::studio::gpu_harness(s, [1280.0, 800.0]);
    let mut failures = Vec::new();
    for dark in [true, false] {
        h.state_mut()
            .apply(hexevo::app::Action::SetDark(dark), None);
        h.step();
        h.step();
        assert!(has_text(&h, "invalid: blocks[1]"), "{:?}", all_texts(&h));
        let img = h.render().expect("render");
        let name = format!("studio_editor_{}", if dark { "dark" } else { "light" });
        if let Err(e) = common::golden::check(&name, &img) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Issue 21 item 4: Done with unsaved edits asks (keep editing, discard, or save and
/// close); nothing is lost without an answer.
#[test]
fn editor_done_with_unsaved_edits_asks_first() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    open_editor(&mut h);
    let original = h.state().editor().draft.clone();
    let from = screen_of(&h, Vec2::new(150.0, 105.0));
    drag(&mut h, from, from + egui::vec2(0.0, -30.0));
    let edited = h.state().editor().draft.clone();
    assert_ne!(edited, original, "block 0 moved");
    h.get_by_label("Done").click();
    h.step();
    h.step();
    assert!(
        h.state().editor().active,
        "Done with unsaved edits does not close"
    );
    assert!(has_text(&h, "are not saved"), "{:?}", all_texts(&h));
    h.get_by_label("Keep editing").click();
    h.step();
    h.step();
    assert!(h.state().editor().active);
    assert_eq!(
        h.state().editor().draft,
        edited,
        "keep editing keeps the edits"
    );
    assert!(!has_text(&h, "are not saved"));
    // Save and close writes the edits, then closes.
    let file = tmp.path().join("kept.toml");
    h.state_mut().apply(
        hexevo::app::Action::Editor(hexevo::app::action::EditorAction::SetPath(
            file.display().to_string(),
        )),
        None,
    );
    h.get_by_label("Done").click();
    h.step();
    h.step();
    h.get_by_label("Save and close").click();
    h.step();
    h.step();
    assert!(!h.state().editor().active, "saved, then closed");
    let cfg = ExperimentConfig::shipped();
    let saved = load_environment(file.to_str().unwrap(), &cfg).expect("the file loads");
    assert_eq!(saved.blocks, edited.blocks);
    // Discard drops them, after asking.
    open_editor(&mut h);
    let from = screen_of(&h, Vec2::new(150.0, 105.0));
    drag(&mut h, from, from + egui::vec2(0.0, 30.0));
    assert!(h.state().editor().unsaved());
    h.get_by_label("Done").click();
    h.step();
    h.step();
    h.get_by_label("Discard edits").click();
    h.step();
    h.step();
    assert!(!h.state().editor().active);
    assert_eq!(
        h.state().env().blocks,
        original.blocks,
        "the run's world again"
    );
}

/// Issue 21 items 3 and 4: the save field follows the world the editor opens on (not the
/// last one edited), and Save never overwrites a file the session did not open or write
/// without asking: the case where the unedited world was saved over an edited one.
#[test]
fn editor_save_field_follows_the_world_and_overwriting_asks() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    open_editor(&mut h);
    assert_eq!(h.state().editor().path, "central-mountain-edited.toml");
    // Renaming the world renames the default file; a typed one is kept.
    h.state_mut().apply(
        hexevo::app::Action::Editor(hexevo::app::action::EditorAction::Rename("steep".into())),
        None,
    );
    assert_eq!(h.state().editor().path, "steep.toml");
    h.state_mut().apply(
        hexevo::app::Action::Editor(hexevo::app::action::EditorAction::Rename(
            "central-mountain".into(),
        )),
        None,
    );
    assert_eq!(h.state().editor().path, "central-mountain-edited.toml");
    // Edit, save to X, close.
    let from = screen_of(&h, Vec2::new(150.0, 105.0));
    drag(&mut h, from, from + egui::vec2(0.0, -30.0));
    let file = tmp.path().join("x.toml");
    h.state_mut().apply(
        hexevo::app::Action::Editor(hexevo::app::action::EditorAction::SetPath(
            file.display().to_string(),
        )),
        None,
    );
    h.get_by_label("Save").click();
    h.step();
    h.step();
    let edited_text = std::fs::read_to_string(&file).expect("saved");
    // Saving again in the same session does not ask.
    h.get_by_label("Save").click();
    h.step();
    assert!(!has_text(&h, "already exists"));
    h.get_by_label("Done").click();
    h.step();
    h.step();
    assert!(
        !h.state().editor().active,
        "saved edits close without a question"
    );

    // Another world: its own save name, not the last one.
    {
        let mut s = h.state().plan().settings.clone();
        s.env = "single-left-ridge".into();
        h.state_mut()
            .apply(hexevo::app::Action::EditSettings(Box::new(s)), None);
    }
    assert!(h.state_mut().apply_settings());
    open_editor(&mut h);
    assert_eq!(h.state().editor().path, "single-left-ridge-edited.toml");
    h.get_by_label("Done").click();
    h.step();
    // The original world reopened and saved to X: asked, and Cancel keeps the file.
    {
        let mut s = h.state().plan().settings.clone();
        s.env = "central-mountain".into();
        h.state_mut()
            .apply(hexevo::app::Action::EditSettings(Box::new(s)), None);
    }
    assert!(h.state_mut().apply_settings());
    open_editor(&mut h);
    assert_eq!(h.state().editor().path, "central-mountain-edited.toml");
    h.state_mut().apply(
        hexevo::app::Action::Editor(hexevo::app::action::EditorAction::SetPath(
            file.display().to_string(),
        )),
        None,
    );
    h.get_by_label("Save").click();
    h.step();
    h.step();
    assert!(has_text(&h, "already exists"), "{:?}", all_texts(&h));
    h.get_by_label("Cancel").click();
    h.step();
    h.step();
    assert_eq!(std::fs::read_to_string(&file).unwrap(), edited_text, "kept");
    h.get_by_label("Save").click();
    h.step();
    h.step();
    h.get_by_label("Overwrite").click();
    h.step();
    h.step();
    assert_ne!(
        std::fs::read_to_string(&file).unwrap(),
        edited_text,
        "overwritten on request"
    );
    h.get_by_label("Done").click();
    h.step();

    // A world read from a file opens with that file as its save field, and saving writes
    // the edits back without asking.
    {
        let mut s = h.state().plan().settings.clone();
        s.env = file.display().to_string();
        h.state_mut()
            .apply(hexevo::app::Action::EditSettings(Box::new(s)), None);
    }
    assert!(h.state_mut().apply_settings());
    open_editor(&mut h);
    assert_eq!(h.state().editor().path, file.display().to_string());
    let from = screen_of(&h, Vec2::new(150.0, 105.0));
    drag(&mut h, from, from + egui::vec2(0.0, 30.0));
    h.get_by_label("Save").click();
    h.step();
    h.step();
    assert!(!has_text(&h, "already exists"));
    let cfg = ExperimentConfig::shipped();
    let back = load_environment(file.to_str().unwrap(), &cfg).unwrap();
    assert_eq!(back.blocks, h.state().editor().draft.blocks);
}

/// In the page (issue 24 item 1) the editor's Save offers the world as a download of the
/// TOML the desktop would write (it loads back as the same world), and the page keeps going.
#[test]
fn editor_in_the_page_saves_the_world_as_a_download() {
    use hexevo::app::files::Mode;
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut h = harness(&tmp.path().join("run"));
    h.state_mut().set_file_mode(Mode::Downloads);
    open_editor(&mut h);
    let cfg = ExperimentConfig::shipped();
    let before = load_environment("central-mountain", &cfg).unwrap();
    drag_block_3(&mut h, &before);
    h.state_mut().apply(
        hexevo::app::Action::Editor(hexevo::app::action::EditorAction::SetPath(
            "class-world.toml".into(),
        )),
        None,
    );
    h.get_by_label("Save").click();
    h.step();
    assert_eq!(
        h.state().editor().message.as_deref(),
        Some("downloaded the world as class-world.toml")
    );
    let got = h.state_mut().files_mut().take_downloads();
    assert_eq!(got.len(), 1);
    assert_eq!(got[0].name, "class-world.toml");
    let text = String::from_utf8(got[0].bytes.clone()).unwrap();
    let file = tmp.path().join("class-world.toml");
    std::fs::write(&file, &text).unwrap();
    let saved = load_environment(file.to_str().unwrap(), &cfg).expect("the download loads");
    assert_eq!(
        saved,
        h.state().editor().environment(),
        "the download is the draft"
    );
    assert_ne!(saved.blocks[3], before.blocks[3], "with the dragged block");
    assert!(!Path::new("class-world.toml").exists(), "nothing written");
    h.step();
}
