//! Atomic file writes: a reader never sees a half-written file.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.flush()?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::io(path, e)
    })
}

/// Checks that `dir` is absent or an empty folder (an `--out` target).
pub fn check_out_dir(dir: &Path) -> Result<()> {
    match std::fs::read_dir(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(_) if dir.is_file() => Err(Error::input(format!(
            "--out {}: is a file, expected an absent or empty folder",
            dir.display()
        ))),
        Err(e) => Err(Error::input(format!("--out {}: {e}", dir.display()))),
        Ok(mut it) => match it.next() {
            None => Ok(()),
            Some(_) => Err(Error::input(format!(
                "--out {}: folder is not empty, expected an absent or empty folder",
                dir.display()
            ))),
        },
    }
}
