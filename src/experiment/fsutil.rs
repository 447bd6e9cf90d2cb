//! Atomic file writes: a reader never sees a half-written file.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};

/// Writes `bytes` to `path` through a temporary file in the same folder, flushed to disk,
/// and a rename ([`write_atomic_with`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(
        path,
        |e| Error::io(path, e),
        |f| f.write_all(bytes).map_err(|e| Error::io(path, e)),
    )
}

/// [`write_atomic`] without the flush to disk before the rename, for the checkpoint alone:
/// it is rewritten every generation, and a `sync_all` each time made a 512-generation run
/// about a third slower on the CI machines (519 fsyncs; measured 5.2 s against 7.1 s wall
/// over 11 pairs). The rename still makes it whole or old against a kill at any instant;
/// only a power cut can lose it (the folder then says so when it is opened).
pub fn write_atomic_unsynced(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_impl(
        path,
        |e| Error::io(path, e),
        |f| f.write_all(bytes).map_err(|e| Error::io(path, e)),
        false,
    )
}

/// The one atomic writer, for every file that must never be seen half written (run
/// folders, images, animations): `fill` writes the contents into a temporary file
/// `.NAME.PID.tmp` in the same folder, which is flushed to disk (`sync_all`) and then
/// renamed over `path`, so a reader finds the old file or the new one whole, even after a
/// crash. On any failure the temporary file is removed and the old file stays. `io` makes
/// the caller's error of an I/O error; `fill` returns its own. The folder must exist.
pub fn write_atomic_with<E>(
    path: &Path,
    io: impl Fn(std::io::Error) -> E,
    fill: impl FnOnce(&mut std::fs::File) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    write_atomic_impl(path, io, fill, true)
}

/// [`write_atomic_with`], flushing to disk before the rename when `sync`.
fn write_atomic_impl<E>(
    path: &Path,
    io: impl Fn(std::io::Error) -> E,
    fill: impl FnOnce(&mut std::fs::File) -> std::result::Result<(), E>,
    sync: bool,
) -> std::result::Result<(), E> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(&io)?;
        fill(&mut f)?;
        if sync {
            f.sync_all().map_err(&io)?;
        }
        std::fs::rename(&tmp, path).map_err(&io)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Whether `name` is one of [`write_atomic_with`]'s temporary files (`.NAME.PID.tmp`).
fn is_atomic_temp(name: &str) -> bool {
    let Some(inner) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else {
        return false;
    };
    inner.rsplit_once('.').is_some_and(|(file, pid)| {
        !file.is_empty() && !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit())
    })
}

/// Removes the temporary files of [`write_atomic_with`] left in `dir` by a writer killed
/// between writing one and renaming it. Call it holding the folder's writer lock: only the
/// lock's holder writes there, so every such file is then a dead writer's. Returns how many
/// went.
pub fn remove_stale_temps(dir: &Path) -> Result<usize> {
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let mut removed = 0;
    for e in entries {
        let e = e.map_err(|e| Error::io(dir, e))?;
        if e.file_name().to_str().is_some_and(is_atomic_temp) {
            std::fs::remove_file(e.path()).map_err(|err| Error::io(&e.path(), err))?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// Checks that `dir` is absent or an empty folder (an `--out` target). A folder holding
/// only a writer's lock file ([`super::lock::LOCK_FILE`]: one that was being created when
/// it was killed, or that is being created now) counts as empty.
pub fn check_out_dir(dir: &Path) -> Result<()> {
    match std::fs::read_dir(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(_) if dir.is_file() => Err(Error::input(format!(
            "--out {}: is a file, expected an absent or empty folder",
            dir.display()
        ))),
        Err(e) => Err(Error::input(format!("--out {}: {e}", dir.display()))),
        Ok(mut it) => match it.find(|e| {
            e.as_ref()
                .map_or(true, |e| e.file_name() != super::lock::LOCK_FILE)
        }) {
            None => Ok(()),
            Some(_) => Err(Error::input(format!(
                "--out {}: folder is not empty, expected an absent or empty folder",
                dir.display()
            ))),
        },
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn stale_temporary_files_go_and_nothing_else() {
        let tmp = tempfile::tempdir().unwrap();
        for f in [
            ".config.toml.7539.tmp",
            ".best.json.12.tmp",
            "config.toml",
            ".hidden",
            ".x.tmp",
            ".a.b.tmp",
            "notes.1.tmp",
        ] {
            std::fs::write(tmp.path().join(f), "").unwrap();
        }
        assert_eq!(remove_stale_temps(tmp.path()).unwrap(), 2);
        let mut left: Vec<String> = std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(
            left,
            [
                ".a.b.tmp",
                ".hidden",
                ".x.tmp",
                "config.toml",
                "notes.1.tmp"
            ]
        );
    }

    use super::*;

    /// Names in `dir` other than `keep`.
    fn others(dir: &Path, keep: &str) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n != keep)
            .collect();
        v.sort();
        v
    }

    #[test]
    fn write_atomic_creates_and_replaces_leaving_no_temporary_file() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("a.csv");
        write_atomic(&p, b"one\n").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"one\n");
        // Replacing a longer file leaves exactly the new bytes (no tail of the old one).
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        write_atomic(&p, b"").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"");
        assert!(others(tmp.path(), "a.csv").is_empty());
    }

    /// The old file stays whole until the rename: an open handle to it keeps reading the old
    /// bytes, and the path never holds a partial file (the new one is a different inode).
    #[cfg(unix)]
    #[test]
    fn write_atomic_swaps_the_file_by_rename() {
        use std::io::Read;
        use std::os::unix::fs::MetadataExt;
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join("b.json");
        write_atomic(&p, b"old contents").unwrap();
        let ino = std::fs::metadata(&p).unwrap().ino();
        let mut held = std::fs::File::open(&p).unwrap();
        write_atomic(&p, b"new").unwrap();
        assert_ne!(
            std::fs::metadata(&p).unwrap().ino(),
            ino,
            "rewritten in place"
        );
        let mut old = String::new();
        held.read_to_string(&mut old).unwrap();
        assert_eq!(old, "old contents");
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
    }

    /// When the write cannot finish, the error names the file, the old contents stay and
    /// no temporary file is left behind.
    #[test]
    fn write_atomic_failure_names_the_file_and_keeps_the_old_one() {
        let tmp = tempfile::tempdir().unwrap();
        // The target is a non-empty folder: the rename fails after the temporary is written.
        let dir = tmp.path().join("c.toml");
        std::fs::create_dir(&dir).unwrap();
        std::fs::write(dir.join("inside"), b"x").unwrap();
        let e = write_atomic(&dir, b"data").unwrap_err().to_string();
        assert!(e.contains("c.toml"), "{e}");
        assert!(!e.contains('\n'), "{e}");
        assert_eq!(others(tmp.path(), "c.toml"), Vec::<String>::new());
        assert_eq!(std::fs::read(dir.join("inside")).unwrap(), b"x");
        // The folder does not exist.
        let missing = tmp.path().join("no/such/d.csv");
        let e = write_atomic(&missing, b"data").unwrap_err().to_string();
        assert!(e.contains("d.csv"), "{e}");
    }
}
