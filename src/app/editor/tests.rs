//! Unit tests of [`super`] (`editor.rs`).

use super::*;
use crate::experiment::load_environment;

fn editor() -> Editor {
    let cfg = ExperimentConfig::shipped();
    let env = load_environment("central-mountain", &cfg).unwrap();
    let mut e = Editor::new(&cfg, &env);
    e.active = true;
    e
}

#[test]
fn hit_test_finds_lights_blocks_and_the_start_area() {
    let e = editor();
    let c = &e.base.colony;
    let d = &e.draft;
    assert_eq!(
        hit_test(d, c, DVec2::new(150.0, 2.0), 0.0),
        Some(Item::IrLight)
    );
    assert_eq!(
        hit_test(d, c, DVec2::from(c.goal) - DVec2::new(14.0, 0.0), 0.0),
        Some(Item::Goal)
    );
    // Block 0 of central-mountain is at (150, 105); its square is 30 wide.
    assert_eq!(
        hit_test(d, c, DVec2::new(150.0 + 14.9, 105.0 - 14.9), 0.0),
        Some(Item::Block(0))
    );
    assert_eq!(hit_test(d, c, DVec2::new(150.0 + 15.5, 90.0), 0.0), None);
    assert_eq!(
        hit_test(d, c, DVec2::new(150.0 + 15.5, 90.0), 1.0),
        Some(Item::Block(0)),
        "the slack widens the target"
    );
    assert_eq!(hit_test(d, c, DVec2::new(40.0, 150.0), 0.0), None);
    assert_eq!(
        hit_test_with_start(d, c, 10.0, DVec2::new(49.0, 141.0), 0.0),
        Some(Item::Start)
    );
    assert_eq!(
        hit_test_with_start(d, c, 10.0, DVec2::new(60.0, 150.0), 0.0),
        None
    );
}

#[test]
fn hit_test_takes_the_block_drawn_last() {
    let mut e = editor();
    e.draft.blocks.push([160.0, 110.0]);
    let n = e.draft.blocks.len() - 1;
    assert_eq!(
        hit_test(&e.draft, &e.base.colony, DVec2::new(155.0, 108.0), 0.0),
        Some(Item::Block(n))
    );
}

#[test]
fn a_drag_moves_the_item_by_the_pointers_movement_and_is_one_undo_step() {
    let mut e = editor();
    // Grab block 3 (180, 135) off-centre: it keeps that offset.
    assert!(e.press(DVec2::new(185.0, 130.0), 0.0));
    assert!(e.drag_to(DVec2::new(190.0, 131.0)));
    assert!(e.drag_to(DVec2::new(205.25, 160.0)));
    e.release();
    assert_eq!(e.draft.blocks[3], [200.3, 165.0]);
    assert!(e.can_undo());
    assert!(e.undo());
    assert_eq!(e.draft.blocks[3], [180.0, 135.0]);
    assert!(!e.can_undo());
    assert!(e.redo());
    assert_eq!(e.draft.blocks[3], [200.3, 165.0]);
    // A press on nothing grabs nothing; a press without a move adds no undo step.
    assert!(!e.press(DVec2::new(10.0, 290.0), 0.0));
    assert!(e.press(DVec2::new(150.0, 105.0), 0.0));
    e.release();
    assert!(!e.can_redo());
    assert!(e.undo());
    assert!(!e.can_undo());
}

#[test]
fn the_check_is_the_environment_validator_and_names_the_block() {
    let mut e = editor();
    assert_eq!(e.check(), Ok(()));
    e.draft.blocks[0] = [45.0, 150.0];
    let m = e.check().unwrap_err();
    assert_eq!(
        m,
        e.environment()
            .validate(&e.base.colony, &e.base.robot)
            .unwrap_err()
            .to_string()
    );
    assert!(m.contains("blocks[0]") && m.contains("start"), "{m}");
    assert_eq!(e.invalid_item(), Some(Item::Block(0)));
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("x.toml");
    assert!(e.save(&p).unwrap_err().starts_with("not saved: blocks[0]"));
    assert!(!p.exists(), "nothing is written");
    e.draft.blocks[0] = [150.0, 105.0];
    e.draft.goal = [301.0, 150.0];
    assert!(e.check().unwrap_err().starts_with("goal = [301, 150]"));
    assert_eq!(e.invalid_item(), Some(Item::Goal));
    e.draft.goal = e.base.colony.goal;
    e.draft.name = "a b".into();
    assert!(e.check().unwrap_err().starts_with("name \"a b\""));
}

#[test]
fn the_difficulty_follows_the_draft_but_not_during_a_drag() {
    let mut e = editor();
    let lib = |e: &Editor| Difficulty::of(&e.environment(), &e.base.colony, &e.base.robot, 0, 0);
    let want = lib(&e);
    assert_eq!(*e.difficulty(), want);
    assert!(e.difficulty_is_current());
    let before = e.difficulty().clone();
    // Drag block 3 (180, 135) in front of the goal: nothing is recomputed until the
    // release, then the path must go round it.
    assert!(e.press(DVec2::new(180.0, 135.0), 0.0));
    assert!(e.drag_to(DVec2::new(230.0, 150.0)));
    assert_eq!(*e.difficulty(), before);
    assert!(!e.difficulty_is_current());
    e.release();
    let want = lib(&e);
    assert_eq!(*e.difficulty(), want);
    assert!(e.difficulty_is_current());
    assert_ne!(e.difficulty().path, before.path);
    assert!(e.undo());
    assert_eq!(*e.difficulty(), before);
}

#[test]
fn add_and_delete_blocks_up_to_64() {
    let mut e = editor();
    let n = e.draft.blocks.len();
    let i = e.add_block().unwrap();
    assert_eq!(i, n);
    assert_eq!(e.selected, Some(Item::Block(n)));
    assert_eq!(e.check(), Ok(()));
    assert!(e.delete_selected());
    assert_eq!(e.draft.blocks.len(), n);
    assert!(e.undo());
    assert_eq!(e.draft.blocks.len(), n + 1);
    while e.draft.blocks.len() < MAX_BLOCKS {
        e.add_block().unwrap();
    }
    assert_eq!(e.check(), Ok(()));
    let m = e.add_block().unwrap_err();
    assert!(m.contains("64"), "{m}");
    assert_eq!(e.draft.blocks.len(), MAX_BLOCKS);
}

#[test]
fn the_colony_views_actions_drag_as_the_editor_does() {
    // Block 0 of central-mountain is at (150, 105): a press grabs it, a drag moves it,
    // the release makes one undo step; `grabs` says so before the press is applied.
    let mut e = editor();
    let at = DVec2::new(150.0, 105.0);
    assert!(e.grabs(at, 1.0));
    assert!(!e.apply(EditorAction::Press(at, 1.0)));
    assert!(e.dragging());
    assert!(e.apply(EditorAction::DragTo(DVec2::new(160.0, 105.0))));
    assert!(!e.apply(EditorAction::Release));
    assert_eq!(e.draft.blocks[0], [160.0, 105.0]);
    assert!(e.undo());
    assert_eq!(
        e.draft.blocks[0],
        [150.0, 105.0],
        "one undo step for the drag"
    );
    // A placement moves the item and makes no undo step.
    assert!(e.apply(EditorAction::Move(Item::Goal, DVec2::new(200.0, 40.0))));
    assert_eq!(e.draft.goal, [200.0, 40.0]);
    assert!(e.can_redo() && !e.can_undo());
}

#[test]
fn a_rename_action_renames_the_default_save_field() {
    let mut e = editor();
    assert_eq!(e.path, "central-mountain-edited.toml");
    e.apply(EditorAction::Rename("steep".into()));
    assert_eq!(
        (e.draft.name.as_str(), e.path.as_str()),
        ("steep", "steep.toml")
    );
    e.apply(EditorAction::SetPath("mine.toml".into()));
    e.apply(EditorAction::Rename("flat".into()));
    assert_eq!(e.path, "mine.toml", "a typed field is kept");
}
