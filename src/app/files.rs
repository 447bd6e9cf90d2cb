//! Where the studio's saves go and where its loads come from: the one owner of "write a
//! file the user asked for" and "read a file the user named".
//!
//! On the desktop a save is an atomic write to the path in the panel's field, and a load
//! reads that path. A page has no file system (`std::fs` on `wasm32-unknown-unknown` fails,
//! and `write_atomic`'s process id panics), so there a save becomes a *download* of the same
//! bytes under the field's file name, and a load opens the browser's file picker. The studio
//! does not know which platform it is on: it holds a [`Files`] in one of two [`Mode`]s, and
//! the page drains the downloads and pick requests each frame (`crate::web`). Both modes
//! run natively too, so the tests drive the page's behaviour without a browser.

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::experiment::fsutil::write_atomic;

/// How the studio's files reach the user.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Mode {
    /// Saves are written to disk, loads read from disk (the desktop studio).
    #[default]
    Disk,
    /// Saves are offered as downloads, loads come from the file picker (the page).
    Downloads,
}

/// A file the page offers the user as a download.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Download {
    /// The file name the browser saves it under (the field's last path component).
    pub name: String,
    /// Its contents, exactly what the desktop would have written.
    pub bytes: Vec<u8>,
    /// Its MIME type.
    pub mime: &'static str,
}

impl Mode {
    /// The platform's: disk files where there is a file system (the desktop), downloads
    /// and the file picker where there is none (a page).
    pub fn of_platform() -> Mode {
        if super::platform::HAS_FILE_SYSTEM {
            Mode::Disk
        } else {
            Mode::Downloads
        }
    }
}

/// What a file picked in the page is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick {
    /// A design for the design lab (`best.json`, a chromosome file or a design TOML).
    Design,
    /// An environment file (`.toml`): a new run in it. (A run's file picked here is
    /// browsed, as with [`Pick::Run`]: the file's name says which it is.)
    Environment,
    /// A run's `generations.csv` or `best.json`: browsed read-only. (An environment file
    /// picked here starts a new run, as with [`Pick::Environment`].)
    Run,
}

impl Pick {
    /// The file picker's `accept` list for it.
    pub fn accept(self) -> &'static str {
        match self {
            Pick::Design => ".json,.txt,.toml",
            Pick::Environment => ".toml",
            Pick::Run => ".csv,.json",
        }
    }
}

/// A PNG the page draws on its GPU and then offers as a download (a page cannot wait for
/// the GPU's readback, so the drawing is the platform's, not the studio's).
#[derive(Clone, Debug, PartialEq)]
pub struct PngRequest {
    /// The file name it is offered under.
    pub name: String,
    /// The figure to draw.
    pub figure: crate::render::Figure,
    /// Its size in pixels (square).
    pub size: u32,
}

/// The studio's file access in its [`Mode`], with the page's outbox.
#[derive(Debug, Default)]
pub struct Files {
    mode: Mode,
    downloads: Vec<Download>,
    picks: Vec<Pick>,
    pngs: Vec<PngRequest>,
}

impl Files {
    /// File access in `mode`, with nothing queued.
    pub fn new(mode: Mode) -> Self {
        Self {
            mode,
            ..Self::default()
        }
    }

    /// The mode (the panels word their buttons by it: "Save" or "Download").
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Saves `bytes` as `path` and says where they went: written atomically to `path`
    /// (nothing half-written on failure), or queued as a download named by `path`'s file
    /// name. A path with no file name is an error naming it.
    pub fn save(&mut self, path: &Path, bytes: &[u8]) -> Result<Saved> {
        match self.mode {
            Mode::Disk => {
                write_atomic(path, bytes)?;
                Ok(Saved::Written(path.to_path_buf()))
            }
            Mode::Downloads => {
                let name = path
                    .file_name()
                    .and_then(|n| n.to_str())
                    .filter(|n| !n.is_empty())
                    .ok_or_else(|| {
                        crate::error::Error::input(format!(
                            "{}: expected a file name to download as",
                            path.display()
                        ))
                    })?
                    .to_string();
                let mime = match path.extension().and_then(|e| e.to_str()) {
                    Some(e) if e.eq_ignore_ascii_case("json") => "application/json",
                    Some(e) if e.eq_ignore_ascii_case("toml") => "application/toml",
                    _ => "text/plain",
                };
                self.downloads.push(Download {
                    name: name.clone(),
                    bytes: bytes.to_vec(),
                    mime,
                });
                Ok(Saved::Downloaded(name))
            }
        }
    }

    /// Asks for a file for `what`: `Some(text)` read from `path` on disk (an error names
    /// the path), or `None` with a pick queued for the page, which hands the picked file's
    /// text back to the studio when the user has chosen one.
    pub fn load(&mut self, path: &Path, what: Pick) -> Result<Option<String>> {
        match self.mode {
            Mode::Disk => std::fs::read_to_string(path).map(Some).map_err(|e| {
                crate::error::Error::input(format!("{}: cannot read: {e}", path.display()))
            }),
            Mode::Downloads => {
                self.picks.push(what);
                Ok(None)
            }
        }
    }

    /// Asks the platform's file picker for a file for `what` (the page's Files panel);
    /// the picked file's text comes back to the studio as an action.
    pub fn pick(&mut self, what: Pick) {
        self.picks.push(what);
    }

    /// Asks the platform to draw `figure` at `size` px and offer it as `name` (the page's
    /// Download view.png).
    pub fn request_png(&mut self, name: &str, figure: crate::render::Figure, size: u32) {
        self.pngs.push(PngRequest {
            name: name.to_string(),
            figure,
            size,
        });
    }

    /// The PNGs asked for since the last call, oldest first (the page draws them).
    pub fn take_png_requests(&mut self) -> Vec<PngRequest> {
        std::mem::take(&mut self.pngs)
    }

    /// The downloads queued since the last call, oldest first (the page offers them).
    pub fn take_downloads(&mut self) -> Vec<Download> {
        std::mem::take(&mut self.downloads)
    }

    /// The file picks asked for since the last call, oldest first.
    pub fn take_picks(&mut self) -> Vec<Pick> {
        std::mem::take(&mut self.picks)
    }
}

/// Where a save went.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Saved {
    /// Written to this file.
    Written(PathBuf),
    /// Offered as a download under this name.
    Downloaded(String),
}

impl Saved {
    /// "saved WHAT to PATH" or "downloaded WHAT as NAME", for the status line.
    pub fn describe(&self, what: &str) -> String {
        match self {
            Saved::Written(p) => format!("saved {what} to {}", p.display()),
            Saved::Downloaded(n) => format!("downloaded {what} as {n}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disk_mode_writes_the_file_and_queues_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("d.json");
        let mut f = Files::new(Mode::Disk);
        assert_eq!(f.save(&p, b"{}\n").unwrap(), Saved::Written(p.clone()));
        assert_eq!(std::fs::read(&p).unwrap(), b"{}\n");
        assert_eq!(f.load(&p, Pick::Design).unwrap().as_deref(), Some("{}\n"));
        assert!(f.take_downloads().is_empty() && f.take_picks().is_empty());
        let missing = f
            .load(&dir.path().join("none.json"), Pick::Design)
            .unwrap_err();
        assert!(
            missing.to_string().contains("none.json: cannot read"),
            "{missing}"
        );
    }

    #[test]
    fn download_mode_writes_nothing_and_queues_the_bytes_under_the_file_name() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("worlds").join("mine.toml");
        let mut f = Files::new(Mode::Downloads);
        let saved = f.save(&p, b"name = \"x\"\n").unwrap();
        assert_eq!(saved, Saved::Downloaded("mine.toml".into()));
        assert_eq!(
            saved.describe("the world"),
            "downloaded the world as mine.toml"
        );
        assert!(!p.exists() && !p.parent().unwrap().exists());
        let d = f.take_downloads();
        assert_eq!(d.len(), 1);
        assert_eq!(
            (d[0].name.as_str(), d[0].mime),
            ("mine.toml", "application/toml")
        );
        assert_eq!(d[0].bytes, b"name = \"x\"\n");
        assert!(f.take_downloads().is_empty(), "taken once");
        assert_eq!(f.load(&p, Pick::Design).unwrap(), None);
        assert_eq!(f.take_picks(), vec![Pick::Design]);
        assert!(f.save(Path::new(""), b"x").is_err(), "no file name");
    }
}
