//! The desktop's half of [`super`]: work on threads of its own, a file system, no Web
//! Workers and no downloads (its saves are files).

use std::sync::mpsc::{channel, Receiver, RecvTimeoutError, Sender, TryRecvError};
use std::thread::JoinHandle;
use std::time::Duration;

use super::work::{Picked, Work};

/// The desktop has threads.
pub const HAS_THREADS: bool = true;
/// Background work runs on a thread.
pub const RUNS_IN: &str = "thread";

/// A [`Work`] on a thread of its own, fed commands over a channel. Dropping it closes the
/// channel and (unless [`Background::detached`]) waits for the thread, which ends at its
/// next look at the channel.
pub struct Background<W: Work> {
    commands: Option<Sender<W::Command>>,
    thread: Option<JoinHandle<()>>,
}

impl<W: Work> Background<W> {
    /// Starts `work` on a thread named `name` (it calls [`Work::start`] there first).
    pub fn start(name: &str, work: W) -> std::io::Result<Self> {
        let (tx, rx) = channel();
        let thread = std::thread::Builder::new()
            .name(name.into())
            .spawn(move || run(work, &rx))?;
        Ok(Self {
            commands: Some(tx),
            thread: Some(thread),
        })
    }

    /// Not waited for when dropped: the thread finishes its unit of work on its own (a
    /// job whose result nobody takes any more).
    pub fn detached(mut self) -> Self {
        self.thread = None;
        self
    }

    /// Where the work runs in slices between a page's frames, their length; the thread
    /// needs none.
    pub fn in_slices(self, _budget: Duration) -> Self {
        self
    }

    /// Sends a command (ignored once the work has ended).
    pub fn send(&self, c: W::Command) {
        if let Some(tx) = &self.commands {
            let _ = tx.send(c);
        }
    }

    /// Has a page schedule its slices; the thread runs by itself.
    pub fn kick(&self) {}

    /// Has a page work for up to `budget` now; the thread runs by itself (`None`).
    pub fn pump(&self, _budget: Option<Duration>) -> Option<Duration> {
        None
    }

    /// `f` of the work where it lives in the caller's thread (a page); `None` here.
    pub fn with_work<R>(&self, _f: impl FnOnce(&W) -> R) -> Option<R> {
        None
    }
}

impl<W: Work> Drop for Background<W> {
    fn drop(&mut self) {
        self.commands = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The thread's loop: wait for a command as long as the work allows, apply it, work.
fn run<W: Work>(mut w: W, commands: &Receiver<W::Command>) {
    if !w.start() {
        return;
    }
    // A command taken while the work asked whether it was interrupted.
    let mut waiting: Option<W::Command> = None;
    loop {
        let next = match waiting.take() {
            Some(c) => Some(c),
            None => match w.wants_time() {
                None => match commands.recv() {
                    Ok(c) => Some(c),
                    Err(_) => return,
                },
                Some(wait) if wait.is_zero() => match commands.try_recv() {
                    Ok(c) => Some(c),
                    Err(TryRecvError::Empty) => None,
                    Err(TryRecvError::Disconnected) => return,
                },
                Some(wait) => match commands.recv_timeout(wait) {
                    Ok(c) => Some(c),
                    Err(RecvTimeoutError::Timeout) => None,
                    Err(RecvTimeoutError::Disconnected) => return,
                },
            },
        };
        if let Some(c) = next {
            if !w.handle(c) {
                return;
            }
        }
        w.work(None, &mut || {
            if waiting.is_some() {
                return true;
            }
            match commands.try_recv() {
                Ok(c) => {
                    waiting = Some(c);
                    true
                }
                Err(TryRecvError::Empty) => false,
                Err(TryRecvError::Disconnected) => true,
            }
        });
        if w.done() {
            return;
        }
    }
}

/// Waits up to `timeout` for the next value (tests and headless drivers).
pub fn wait_for<T>(rx: &Receiver<T>, timeout: Duration) -> Option<T> {
    rx.recv_timeout(timeout).ok()
}

/// A page's Web Worker; the desktop has threads instead, so it has none:
/// [`WebWorker::start`] always fails and no value of this type exists.
pub struct WebWorker {
    never: std::convert::Infallible,
}

impl WebWorker {
    /// Fails: the desktop runs its work on threads ([`Background`]).
    pub fn start(_script: &str, _wake: impl Fn() + 'static) -> Result<Self, String> {
        Err("the desktop has no Web Workers: it runs the work on a thread".into())
    }

    /// Whether the worker has spoken (it listens once it has).
    pub fn heard(&self) -> bool {
        match self.never {}
    }

    /// Posts a message.
    pub fn post(&self, _text: &str) {
        match self.never {}
    }

    /// The messages received since the last call.
    pub fn take_messages(&self) -> Vec<String> {
        match self.never {}
    }
}

/// A Web Worker's side of the page (the desktop has none: nothing arrives, nothing goes).
pub mod scope {
    /// Calls `on_message` with each message the page posts (none on the desktop).
    pub fn listen(_on_message: impl FnMut(String) + 'static) {}

    /// Posts `text` to the page (nowhere on the desktop).
    pub fn post(_text: &str) {}
}

/// Offers `bytes` as a download: the desktop saves to disk instead, so this is an error.
pub fn download(name: &str, _bytes: &[u8], _mime: &str) -> Result<(), String> {
    Err(format!(
        "{name}: the desktop writes files to disk; it offers no downloads"
    ))
}

/// Opens a page's file picker; the desktop reads the paths it is given, so nothing is
/// picked (and `inbox` stays empty).
pub fn pick_file(_accept: &str, _inbox: Picked) {}
