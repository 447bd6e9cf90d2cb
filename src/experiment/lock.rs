//! One writer per folder: an exclusive advisory lock on a lock file inside a run folder
//! (and, while it is being prepared, a sweep folder).
//!
//! Why a lock: a run folder is appended to (`generations.csv`) and rewritten (the
//! checkpoint, `config.toml` when a run is extended) by whoever evolves it. Two writers at
//! once — two terminals resuming the same run, a Slurm array resubmitted while its first
//! tasks still run, the studio continuing a run the CLI is extending — interleave their rows
//! and checkpoints, and each of them believes it finished. So every writer takes the
//! folder's lock before it writes anything, and a second writer is refused (it never waits
//! silently behind the first).
//!
//! Why an OS file lock (`flock`, through the `fs4` crate) and not a "pid file": the kernel
//! (or the NFS server) drops the lock when the holder's process ends, however it ends
//! (SIGKILL, a node crash once the server notices), so a killed run never leaves a stale
//! lock that someone must delete by hand. The lock file stays in the folder (it is never
//! deleted: deleting a locked file lets the next writer lock a new file of the same name
//! while the old holder still writes); it holds the holder's pid and host, only so that a
//! refusal can say who holds it.
//!
//! Readers (render, simulate, collect, the studio's browser) never take the lock: every
//! file but `generations.csv` is replaced atomically and every row is appended whole, and
//! [`super::run::RunDir::read`] checks what it reads.
//!
//! A browser page has no file system (its run lives in memory), so there the lock does not
//! exist: [`RunLock::acquire`] is an error.

use std::path::{Path, PathBuf};

use crate::error::Result;

/// The lock file's name inside a locked folder.
pub const LOCK_FILE: &str = ".hexevo.lock";

/// An exclusive lock on a folder, held until dropped (or until the process ends).
#[derive(Debug)]
pub struct RunLock {
    dir: PathBuf,
    file: std::fs::File,
}

impl RunLock {
    /// Takes the lock of folder `dir` (which must exist) without waiting. When another
    /// process (or another writer in this one) holds it: [`crate::error::Error::Busy`], one line naming
    /// the folder and the holder's pid.
    pub fn acquire(dir: &Path) -> Result<RunLock> {
        imp::acquire(dir, false)
    }

    /// Takes the lock of folder `dir`, waiting for its holder to release it. Only for
    /// short critical sections (preparing a sweep folder), never for a run.
    pub fn acquire_waiting(dir: &Path) -> Result<RunLock> {
        imp::acquire(dir, true)
    }

    /// The locked folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

/// The line a refused writer gets: `holder` is what the lock file says (pid and host).
fn busy_message(dir: &Path, holder: &str, this_host: &str) -> String {
    let mut words = holder.split_whitespace();
    let who = match (words.next(), words.next()) {
        (Some(pid), Some(host)) if host != this_host => format!("pid {pid} on {host}"),
        (Some(pid), _) => format!("pid {pid}"),
        (None, _) => "pid unknown".to_string(),
    };
    format!(
        "{} is being written by another hexevo process ({who}); wait for it or stop it",
        dir.display()
    )
}

/// This machine's host name (for the lock file), empty when unknown.
fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .unwrap_or_default()
}

mod imp {
    use std::fs::{File, OpenOptions};
    use std::io::{ErrorKind, Read, Seek, Write};
    use std::path::Path;
    use std::time::Duration;

    use super::{busy_message, host_name, RunLock, LOCK_FILE};
    use crate::error::{Error, Result};
    use crate::platform::{lock_file, LockRefused, HAS_FILE_SYSTEM};

    pub fn acquire(dir: &Path, wait: bool) -> Result<RunLock> {
        if !HAS_FILE_SYSTEM {
            return Err(Error::Io(format!(
                "{}: a browser page has no file system; its run is kept in memory",
                dir.display()
            )));
        }
        let path = dir.join(LOCK_FILE);
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| Error::io(&path, e))?;
        match lock_file(&file, wait) {
            Ok(()) => {}
            Err(LockRefused::WouldBlock) => {
                return Err(Error::Busy(busy_message(dir, &holder(&path), &host_name())))
            }
            Err(LockRefused::Error(e)) => return Err(unsupported(&path, e)),
        }
        let mut lock = RunLock {
            dir: dir.to_path_buf(),
            file,
        };
        let me = format!("{} {}\n", std::process::id(), host_name());
        let write = |f: &mut File| -> std::io::Result<()> {
            f.set_len(0)?;
            f.rewind()?;
            f.write_all(me.as_bytes())?;
            f.flush()
        };
        write(&mut lock.file).map_err(|e| Error::io(&path, e))?;
        Ok(lock)
    }

    /// What the lock file says about its holder. The holder writes it just after taking
    /// the lock, so a refused writer may read it a moment too early: it tries a few times.
    fn holder(path: &Path) -> String {
        for _ in 0..20 {
            let mut text = String::new();
            if let Ok(mut f) = File::open(path) {
                let _ = f.read_to_string(&mut text);
            }
            if text.ends_with('\n') {
                return text;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        String::new()
    }

    /// A lock the filesystem cannot take (an NFS mount without a lock service, a Lustre
    /// mount with `noflock`): one line saying so, rather than writing unprotected.
    fn unsupported(path: &Path, e: std::io::Error) -> Error {
        let unsupported =
            e.kind() == ErrorKind::Unsupported || matches!(e.raw_os_error(), Some(38 | 95)); // ENOSYS, EOPNOTSUPP (Linux)
        match e.raw_os_error() {
            _ if unsupported => Error::Io(format!(
                "{}: this filesystem does not support file locks ({e}); hexevo writes a run folder only under its lock: use a filesystem with locks (NFSv4, Lustre mounted with -o flock, a local disk)",
                path.display()
            )),
            Some(37) => Error::Io(format!(
                "{}: no lock available ({e}): the filesystem's lock service is not running (NFSv3 needs lockd/statd); hexevo writes a run folder only under its lock",
                path.display()
            )),
            _ => Error::Io(format!("{}: cannot lock: {e}", path.display())),
        }
    }

    impl Drop for RunLock {
        fn drop(&mut self) {
            // Empty while nobody writes; the OS releases the lock when the file closes.
            let _ = self.file.set_len(0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_is_refused_naming_the_folder_and_the_holder_until_the_first_is_dropped() {
        let tmp = tempfile::tempdir().unwrap();
        let first = RunLock::acquire(tmp.path()).unwrap();
        assert_eq!(first.dir(), tmp.path());
        let pid = std::process::id();
        assert_eq!(
            std::fs::read_to_string(tmp.path().join(LOCK_FILE))
                .unwrap()
                .split_whitespace()
                .next(),
            Some(pid.to_string().as_str())
        );
        // Another open file description conflicts even in the same process.
        let e = RunLock::acquire(tmp.path()).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert_eq!(
            e.to_string(),
            format!(
                "{} is being written by another hexevo process (pid {pid}); wait for it or stop it",
                tmp.path().display()
            )
        );
        drop(first);
        assert_eq!(
            std::fs::read_to_string(tmp.path().join(LOCK_FILE)).unwrap(),
            ""
        );
        let again = RunLock::acquire(tmp.path()).unwrap();
        drop(again);
        // A missing folder is named.
        let e = RunLock::acquire(&tmp.path().join("no/such")).unwrap_err();
        assert!(e.to_string().contains("no/such"), "{e}");
    }

    #[test]
    fn the_message_names_the_holders_host_when_it_is_another() {
        let d = Path::new("R");
        assert_eq!(
            busy_message(d, "12 node7\n", "login1"),
            "R is being written by another hexevo process (pid 12 on node7); wait for it or stop it"
        );
        assert!(busy_message(d, "12 login1\n", "login1").contains("(pid 12)"));
        assert!(busy_message(d, "", "login1").contains("(pid unknown)"));
    }
}
