//! What the studio remembers between sessions, kept apart from its transient state (the
//! run, the replay, an open lesson, presenter mode): eframe's storage, with its
//! `persistence` feature, saves this beside the window's size and position and egui's
//! memory (panel widths, open sections).

use serde::{Deserialize, Serialize};

/// eframe's storage key of [`Remembered`].
pub const STORAGE_KEY: &str = "hexevo-studio";

/// The studio's remembered state.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct Remembered {
    /// The run folder last opened in the run browser (put back in its folder field).
    pub last_folder: Option<String>,
    /// The theme last chosen (true: dark); the page starts in it unless its address names
    /// one.
    pub dark: Option<bool>,
}

/// The remembered state in `storage`, if any was saved (an unreadable value is ignored:
/// it is a convenience, never a reason not to start).
pub fn load(storage: &dyn eframe::Storage) -> Option<Remembered> {
    eframe::get_value(storage, STORAGE_KEY)
}

/// Saves `r` into `storage` (eframe writes it to disk).
pub fn save(storage: &mut dyn eframe::Storage, r: &Remembered) {
    eframe::set_value(storage, STORAGE_KEY, r);
}
