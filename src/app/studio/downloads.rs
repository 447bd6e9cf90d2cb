//! The page's Files window's actions as the studio applies them: each is queued in the
//! studio's [`Files`] (a download, a PNG to draw, a file to pick), which the platform
//! serves (`crate::web` offers the downloads and opens the picker).

use super::*;

impl Studio {
    /// [`Action::DownloadRunFile`]: the live run's file `name` queued as a download (the
    /// page offers it; a name that cannot be saved is said on the status line); nothing
    /// before the file or a best design exists.
    pub(super) fn download_run_file(&mut self, name: &str) {
        let Some(text) = panels::files::run_file_text(&self.live, name) else {
            return;
        };
        // Saved as the file's name: a download in the page.
        if let Err(e) = self.files.save(Path::new(name), text.as_bytes()) {
            self.message = Some(e.to_string());
        }
    }

    /// [`Action::DownloadViewPng`]: the shown design's figure queued to be drawn and
    /// downloaded as `view.png` (1024 px); nothing while no design is shown.
    pub(super) fn download_view_png(&mut self) {
        if let Some(fig) = self.export_figure() {
            self.files.request_png("view.png", fig, 1024);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::app::files::{Mode, Pick};
    use crate::app::launch::{studio, Launch};
    use crate::app::Action;

    /// The Files window's actions are queued in the studio's files for the platform: a
    /// pick as asked; nothing to download or draw before there is a best or a shown design.
    #[test]
    fn file_actions_queue_picks_and_nothing_before_a_design() {
        let mut s = studio(&Launch::default()).unwrap();
        s.set_file_mode(Mode::Downloads);
        s.apply(Action::PickFile(Pick::Run), None);
        s.apply(Action::PickFile(Pick::Environment), None);
        s.apply(Action::DownloadRunFile("best.json".into()), None);
        s.apply(Action::DownloadViewPng, None);
        let f = s.files_mut();
        assert_eq!(f.take_picks(), vec![Pick::Run, Pick::Environment]);
        assert!(f.take_downloads().is_empty(), "no best design yet");
        assert!(f.take_png_requests().is_empty(), "nothing shown yet");
        assert_eq!(
            (Pick::Run.accept(), Pick::Environment.accept()),
            (".csv,.json", ".toml")
        );
    }
}
