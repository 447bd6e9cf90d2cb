//! The world editor's state: a draft of the environment on show (its blocks, the lights and
//! the start area), the selection, the drag in progress and the undo history, with the pure
//! hit-testing and drag maths of the colony view in world units.
//!
//! The draft is checked by [`Environment::validate`], the validator `hexevo envs` and every
//! `--env` use, and saved by [`environment_toml`], the format they read; the panel
//! ([`crate::app::panels::editor`]) shows the check's message and refuses to save or run a
//! draft that fails it.

use std::path::{Path, PathBuf};

use glam::DVec2;

use crate::experiment::config::{environment_toml, ExperimentConfig};
use crate::experiment::fsutil::write_atomic;
use crate::render::build::EditItem;
use crate::sim::difficulty::Difficulty;
use crate::sim::env::{EnvError, MAX_BLOCKS};
use crate::sim::params::ColonyParams;
use crate::sim::{Environment, World};

/// What the colony view's editor can select and drag.
pub type Item = EditItem;

/// Radius of a light's handle in colony units (the IR light's; the goal's is at least its
/// goal circle).
pub const HANDLE_RADIUS: f64 = 8.0;

/// Positions are kept to a tenth of a unit: far below the +/-10 jitter, and the saved
/// files stay readable.
fn round_tenth(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

/// The environment being edited: everything an environment file of the editor holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Draft {
    /// Its name (the saved file's `name`, and the run folder's).
    pub name: String,
    /// Nominal block centres.
    pub blocks: Vec<[f64; 2]>,
    /// The UV light, the goal.
    pub goal: [f64; 2],
    /// The IR light.
    pub ir_light: [f64; 2],
    /// The start area's centre.
    pub start: [f64; 2],
}

impl Draft {
    /// The draft of `env` in the world of `config` (the lights and start area the world
    /// uses: the environment's own where it gives them, else the configuration's).
    pub fn of(config: &ExperimentConfig, env: &Environment) -> Self {
        let c = config.in_environment(env);
        Self {
            name: env.name.clone(),
            blocks: env.blocks.clone(),
            goal: c.colony.goal,
            ir_light: c.colony.ir_light,
            start: c.robot.start,
        }
    }

    /// The draft as an environment. It always names its lights and start area, so the
    /// saved file is the world drawn, whatever `--config` a command is given.
    pub fn environment(&self) -> Environment {
        Environment {
            name: self.name.clone(),
            blocks: self.blocks.clone(),
            goal: Some(self.goal),
            ir_light: Some(self.ir_light),
            start: Some(self.start),
        }
    }

    /// Where `item` is.
    pub fn pos(&self, item: Item) -> Option<DVec2> {
        let p = match item {
            Item::Block(i) => *self.blocks.get(i)?,
            Item::Goal => self.goal,
            Item::IrLight => self.ir_light,
            Item::Start => self.start,
        };
        Some(DVec2::from(p))
    }

    /// Moves `item` to `p` (rounded to a tenth of a unit). Returns whether it moved.
    pub fn set_pos(&mut self, item: Item, p: DVec2) -> bool {
        let q = [round_tenth(p.x), round_tenth(p.y)];
        let slot = match item {
            Item::Block(i) => match self.blocks.get_mut(i) {
                Some(b) => b,
                None => return false,
            },
            Item::Goal => &mut self.goal,
            Item::IrLight => &mut self.ir_light,
            Item::Start => &mut self.start,
        };
        let moved = *slot != q;
        *slot = q;
        moved
    }
}

/// The item under scene point `p` (colony units), `tol` units of slack around each (a few
/// screen points at the view's zoom). Lights first (they are small), then the blocks from
/// the last drawn, then the start area.
pub fn hit_test(draft: &Draft, colony: &ColonyParams, p: DVec2, tol: f64) -> Option<Item> {
    let near = |c: [f64; 2], r: f64| (p - DVec2::from(c)).length() <= r + tol;
    if near(draft.ir_light, HANDLE_RADIUS) {
        return Some(Item::IrLight);
    }
    if near(draft.goal, colony.goal_radius.max(HANDLE_RADIUS)) {
        return Some(Item::Goal);
    }
    let h = colony.block_size * 0.5 + tol;
    if let Some(i) = draft
        .blocks
        .iter()
        .rposition(|&[x, y]| (p.x - x).abs() <= h && (p.y - y).abs() <= h)
    {
        return Some(Item::Block(i));
    }
    None
}

/// [`hit_test`], with the start area (`+/- spread` around its centre, at least a handle's
/// radius) below everything else.
pub fn hit_test_with_start(
    draft: &Draft,
    colony: &ColonyParams,
    spread: f64,
    p: DVec2,
    tol: f64,
) -> Option<Item> {
    hit_test(draft, colony, p, tol).or_else(|| {
        let s = spread.max(HANDLE_RADIUS) + tol;
        let d = (p - DVec2::from(draft.start)).abs();
        (d.x <= s && d.y <= s).then_some(Item::Start)
    })
}

/// Where a dragged item goes: the pointer plus the offset it was grabbed at, so the item
/// moves by exactly the pointer's movement in world units.
pub fn drag_target(pointer: DVec2, grab_offset: DVec2) -> DVec2 {
    pointer + grab_offset
}

/// The item a validation error is about, to mark it in the view.
pub fn item_of_error(e: &EnvError) -> Option<Item> {
    match e {
        EnvError::NotFinite(i) => Some(Item::Block(*i)),
        EnvError::Outside { index, .. }
        | EnvError::BlocksStart { index, .. }
        | EnvError::BlocksGoal { index, .. } => Some(Item::Block(*index)),
        EnvError::PointOutside { field, .. } => Some(match *field {
            "goal" => Item::Goal,
            "ir_light" => Item::IrLight,
            _ => Item::Start,
        }),
        EnvError::TooMany(_) => None,
    }
}

/// The default save field for a world opened as `opened` and now named `name`:
/// `NAME-edited.toml` while the name is the opened one, else `NAME.toml`.
fn default_path(opened: &str, name: &str) -> String {
    if name == opened {
        format!("{name}-edited.toml")
    } else {
        format!("{name}.toml")
    }
}

#[derive(Clone, Debug)]
struct Drag {
    item: Item,
    offset: DVec2,
    before: Draft,
}

/// A question the editor's panel asks before it goes on (the editor never loses edits or
/// overwrites a file without one).
#[derive(Clone, Debug, PartialEq)]
pub enum Question {
    /// Done was pressed with edits not yet saved: save them, discard them or keep editing.
    UnsavedOnClose,
    /// The save field names a file that exists and that this editor session neither opened
    /// nor wrote: overwrite it, then do `then`?
    Overwrite(PathBuf, AfterSave),
}

/// What follows a save the panel asked about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AfterSave {
    /// Keep editing.
    Stay,
    /// Close the editor.
    Close,
    /// Start a run in the saved world.
    Run,
}

/// A change of the world editor asked for by a panel other than the editor's own (the
/// colony view's pointer) or by a test: [`Editor::apply`] does it.
#[derive(Clone, Debug, PartialEq)]
pub enum EditorAction {
    /// A press at this world point grabs (and selects) what is there, within `tol` units.
    Press(DVec2, f64),
    /// A click at this world point selects what is there (or nothing), within `tol` units.
    SelectAt(DVec2, f64),
    /// The pointer of a drag is at this world point.
    DragTo(DVec2),
    /// The drag ends (one undo step for the whole drag).
    Release,
    /// Place an item at a world point, without an undo step (a placement by a tool or a
    /// test, not an edit of the user's: a drag is one).
    Move(Item, DVec2),
    /// Select this item (or nothing), as a click on it does.
    Select(Option<Item>),
    /// Rename the world (the save field follows a default name, as typing the name does).
    Rename(String),
    /// Set the save field.
    SetPath(String),
}

/// The world editor: the draft, its configuration, the selection, the drag and the history.
#[derive(Clone, Debug)]
pub struct Editor {
    /// Whether the editor is open: the colony view shows the draft, and dragging in it
    /// moves what is under the pointer instead of the camera.
    pub active: bool,
    /// The configuration the draft's world is built on (the world on show's when opened).
    pub base: ExperimentConfig,
    /// What is being edited.
    pub draft: Draft,
    /// The selected item (Delete removes a selected block).
    pub selected: Option<Item>,
    /// The save field: where Save and "Start a run in it" write the environment.
    pub path: String,
    /// The last save's (or refusal's) message.
    pub message: Option<String>,
    /// The question the panel is asking, if any (see [`Question`]).
    pub question: Option<Question>,
    /// The draft as opened or last saved: any other draft has unsaved edits.
    clean: Draft,
    /// The draft as opened: the world the shown design's trials were recorded in.
    opened: Draft,
    /// The file this session may write without asking: the one it was opened from, or
    /// the last one it saved to (reset when the editor is opened again).
    own_file: Option<PathBuf>,
    /// The world's name when opened (the default save field is made from the name).
    opened_name: String,
    drag: Option<Drag>,
    undo: Vec<Draft>,
    redo: Vec<Draft>,
    /// The difficulty of the draft it was computed for (see [`Editor::difficulty`]).
    difficulty: Option<(Draft, Difficulty)>,
}

impl Editor {
    /// A closed editor holding `env` in the world of `config`.
    pub fn new(config: &ExperimentConfig, env: &Environment) -> Self {
        let draft = Draft::of(config, env);
        Self {
            active: false,
            base: config.clone(),
            clean: draft.clone(),
            opened: draft.clone(),
            draft,
            selected: None,
            path: default_path(&env.name, &env.name),
            message: None,
            question: None,
            own_file: None,
            opened_name: env.name.clone(),
            drag: None,
            undo: Vec::new(),
            redo: Vec::new(),
            difficulty: None,
        }
    }

    /// Opens the editor on `env` in the world of `config` (a fresh history). The save field
    /// follows the world: `source`, the environment file the world on show was read from,
    /// where there is one (saving writes the edits back to it), else `NAME-edited.toml`
    /// after the world's name. Any other file that exists is only overwritten after the
    /// panel has asked ([`Editor::needs_overwrite_ok`]).
    pub fn open(&mut self, config: &ExperimentConfig, env: &Environment, source: Option<&Path>) {
        *self = Self {
            active: true,
            ..Self::new(config, env)
        };
        if let Some(p) = source {
            self.path = p.display().to_string();
            self.own_file = Some(p.to_path_buf());
        }
    }

    /// The name field changed from `old`: a save field that was still the default made
    /// from `old` follows the new name (a field typed by hand is kept).
    pub fn renamed(&mut self, old: &str) {
        if self.path == default_path(&self.opened_name, old) {
            self.path = default_path(&self.opened_name, &self.draft.name);
        }
    }

    /// Whether the open editor's draft differs from the world it was opened on (the shown
    /// design's trials were recorded there, so their outcome is not this world's).
    pub fn changed_since_open(&self) -> bool {
        self.active && self.draft != self.opened
    }

    /// Whether the draft differs from the world as opened or last saved.
    pub fn unsaved(&self) -> bool {
        self.draft != self.clean
    }

    /// Whether saving to `path` would overwrite a file this session did not open or write
    /// (the panel then asks first).
    pub fn needs_overwrite_ok(&self, path: &Path) -> bool {
        path.exists() && self.own_file.as_deref() != Some(path)
    }

    /// Records a successful save of the draft to `path`: the draft is clean, and `path` may
    /// be written again without asking.
    pub fn saved_to(&mut self, path: &Path) {
        self.clean = self.draft.clone();
        self.own_file = Some(path.to_path_buf());
        self.question = None;
    }

    /// Closes the editor (edits not saved are dropped: the panel asks first).
    pub fn close(&mut self) {
        self.active = false;
        self.question = None;
        self.drag = None;
    }

    /// The draft as an environment.
    pub fn environment(&self) -> Environment {
        self.draft.environment()
    }

    /// The configuration of the draft's world (its lights and start area applied).
    pub fn config(&self) -> ExperimentConfig {
        self.base.in_environment(&self.environment())
    }

    /// The draft's world.
    pub fn world(&self) -> World {
        self.config().world()
    }

    /// The draft checked as `hexevo envs` checks a file: a usable name, then
    /// [`Environment::validate`] (the one validator).
    pub fn check(&self) -> Result<(), String> {
        self.check_env().map_err(|(m, _)| m)
    }

    /// The check's message and the item it is about.
    fn check_env(&self) -> Result<(), (String, Option<Item>)> {
        let n = self.draft.name.trim();
        if n.is_empty()
            || !n
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            return Err((
                format!(
                    "name {n:?}: expected letters, digits, '-' or '_' (it names the run folder)"
                ),
                None,
            ));
        }
        self.environment()
            .validate(&self.base.colony, &self.base.robot)
            .map_err(|e| (e.to_string(), item_of_error(&e)))
    }

    /// The item the check fails on, if any (marked in the view).
    pub fn invalid_item(&self) -> Option<Item> {
        self.check_env().err().and_then(|(_, i)| i)
    }

    /// The draft's difficulty over its nominal blocks: `hexevo envs difficulty`'s shortest
    /// path, detour ratio and clearance ([`Difficulty::of`] with no jittered draws, about a
    /// millisecond for 8 blocks: `cargo bench --bench difficulty`). It is computed on the
    /// UI thread only when the draft has changed and no drag is in progress, so a drag
    /// costs nothing per frame and shows the last value until the release.
    pub fn difficulty(&mut self) -> &Difficulty {
        let stale = self
            .difficulty
            .as_ref()
            .is_none_or(|(d, _)| *d != self.draft);
        if stale && (self.drag.is_none() || self.difficulty.is_none()) {
            let d = Difficulty::of(
                &self.environment(),
                &self.base.colony,
                &self.base.robot,
                0,
                self.base.evaluation.seed,
            );
            self.difficulty = Some((self.draft.clone(), d));
        }
        &self.difficulty.as_ref().expect("computed above").1
    }

    /// Whether [`Editor::difficulty`] is the current draft's (false during a drag).
    pub fn difficulty_is_current(&self) -> bool {
        self.difficulty
            .as_ref()
            .is_some_and(|(d, _)| *d == self.draft)
    }

    /// Whether a drag of an item is in progress.
    pub fn dragging(&self) -> bool {
        self.drag.is_some()
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is an undone edit to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    fn commit(&mut self, before: Draft) {
        if before != self.draft {
            self.undo.push(before);
            self.redo.clear();
        }
    }

    /// Selects what is at `p` (or nothing).
    pub fn select_at(&mut self, p: DVec2, tol: f64) {
        self.selected = self.pick(p, tol);
    }

    fn pick(&self, p: DVec2, tol: f64) -> Option<Item> {
        hit_test_with_start(
            &self.draft,
            &self.base.colony,
            self.base.robot.start_spread,
            p,
            tol,
        )
    }

    /// Does `a`; returns whether the draft changed (the world on show is then the new
    /// draft's).
    pub fn apply(&mut self, a: EditorAction) -> bool {
        match a {
            EditorAction::Press(p, tol) => {
                self.press(p, tol);
                false
            }
            EditorAction::SelectAt(p, tol) => {
                self.select_at(p, tol);
                false
            }
            EditorAction::DragTo(p) => self.drag_to(p),
            EditorAction::Release => {
                self.release();
                false
            }
            EditorAction::Move(item, p) => self.draft.set_pos(item, p),
            EditorAction::Select(item) => {
                self.selected = item;
                false
            }
            EditorAction::Rename(name) => {
                let old = std::mem::replace(&mut self.draft.name, name);
                self.renamed(&old);
                false
            }
            EditorAction::SetPath(p) => {
                self.path = p;
                false
            }
        }
    }

    /// Whether a press at `p` would grab an item ([`Editor::press`]), read-only: the colony
    /// view knows in the frame of the press that it does not pan.
    pub fn grabs(&self, p: DVec2, tol: f64) -> bool {
        self.pick(p, tol).and_then(|i| self.draft.pos(i)).is_some()
    }

    /// A press at `p` grabs (and selects) what is there. Returns whether something was
    /// grabbed (the view then does not pan).
    pub fn press(&mut self, p: DVec2, tol: f64) -> bool {
        self.selected = self.pick(p, tol);
        self.drag = self.selected.and_then(|item| {
            Some(Drag {
                item,
                offset: self.draft.pos(item)? - p,
                before: self.draft.clone(),
            })
        });
        self.drag.is_some()
    }

    /// The pointer of a drag is at `p`. Returns whether the draft changed.
    pub fn drag_to(&mut self, p: DVec2) -> bool {
        match &self.drag {
            Some(d) => {
                let (item, to) = (d.item, drag_target(p, d.offset));
                self.draft.set_pos(item, to)
            }
            None => false,
        }
    }

    /// Ends a drag: one undo step for the whole drag.
    pub fn release(&mut self) {
        if let Some(d) = self.drag.take() {
            self.commit(d.before);
        }
    }

    /// Adds a block at the free place nearest the colony's centre (on a grid of block
    /// sides) that keeps the draft valid, and selects it.
    pub fn add_block(&mut self) -> Result<usize, String> {
        let n = self.draft.blocks.len();
        if n >= MAX_BLOCKS {
            return Err(format!(
                "already {MAX_BLOCKS} blocks, the most an environment may hold: delete one first"
            ));
        }
        let c = &self.base.colony;
        let side = c.block_size;
        let h = side * 0.5;
        let steps = ((c.size - side) / side).floor().max(0.0) as usize;
        let mid = DVec2::splat(c.size * 0.5);
        let mut spots: Vec<DVec2> = (0..=steps)
            .flat_map(|j| (0..=steps).map(move |i| (i, j)))
            .map(|(i, j)| DVec2::new(h + i as f64 * side, h + j as f64 * side))
            .collect();
        spots.sort_by(|a, b| {
            let (da, db) = ((*a - mid).length_squared(), (*b - mid).length_squared());
            da.total_cmp(&db)
                .then(a.y.total_cmp(&b.y))
                .then(a.x.total_cmp(&b.x))
        });
        let free = |s: DVec2, blocks: &[[f64; 2]]| {
            blocks
                .iter()
                .all(|b| (b[0] - s.x).abs() >= side || (b[1] - s.y).abs() >= side)
        };
        for s in spots {
            if !free(s, &self.draft.blocks) {
                continue;
            }
            let mut env = self.environment();
            env.blocks.push([s.x, s.y]);
            if env.validate(&self.base.colony, &self.base.robot).is_ok() {
                let before = self.draft.clone();
                self.draft.blocks.push([round_tenth(s.x), round_tenth(s.y)]);
                self.commit(before);
                self.selected = Some(Item::Block(n));
                return Ok(n);
            }
        }
        Err("no free place keeps the start area and the goal clear: move a block first".into())
    }

    /// Deletes the selected block. Returns whether one was deleted.
    pub fn delete_selected(&mut self) -> bool {
        let Some(Item::Block(i)) = self.selected else {
            return false;
        };
        if i >= self.draft.blocks.len() {
            return false;
        }
        let before = self.draft.clone();
        self.draft.blocks.remove(i);
        self.commit(before);
        self.selected = None;
        true
    }

    /// Undoes the last edit. Returns whether there was one.
    pub fn undo(&mut self) -> bool {
        match self.undo.pop() {
            Some(d) => {
                self.redo.push(std::mem::replace(&mut self.draft, d));
                self.fix_selection();
                true
            }
            None => false,
        }
    }

    /// Redoes the last undone edit. Returns whether there was one.
    pub fn redo(&mut self) -> bool {
        match self.redo.pop() {
            Some(d) => {
                self.undo.push(std::mem::replace(&mut self.draft, d));
                self.fix_selection();
                true
            }
            None => false,
        }
    }

    fn fix_selection(&mut self) {
        if let Some(Item::Block(i)) = self.selected {
            if i >= self.draft.blocks.len() {
                self.selected = None;
            }
        }
    }

    /// The save field as a path: a `.toml` file (so every `--env` reads it as a file).
    pub fn save_path(&self) -> Result<PathBuf, String> {
        let p = self.path.trim();
        if !p.ends_with(".toml") {
            return Err(format!(
                "save as {p:?}: expected a file name ending in .toml"
            ));
        }
        Ok(PathBuf::from(p))
    }

    /// The draft as an environment file's text, if it passes the check; else the check's
    /// message (the studio saves the text through its [`crate::app::files::Files`]).
    pub fn file_text(&self) -> Result<String, String> {
        self.check().map_err(|m| format!("not saved: {m}"))?;
        Ok(environment_toml(&self.environment()))
    }

    /// Writes the draft to `path` (atomically) as an environment file, if it passes the
    /// check; else nothing is written and the check's message is returned.
    pub fn save(&self, path: &Path) -> Result<(), String> {
        write_atomic(path, self.file_text()?.as_bytes()).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests;
