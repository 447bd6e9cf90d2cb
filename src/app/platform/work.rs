//! The interface of work done apart from the UI ([`Work`]), which both halves of the
//! platform run (a thread on the desktop, slices in a page).

use std::time::Duration;

/// A file the user picked, read into text: (file name, contents), put there once read.
pub type Picked = std::rc::Rc<std::cell::RefCell<Option<(String, String)>>>;

/// Work done apart from the UI by a [`Background`](super::Background): commands come in, and the work runs
/// when it wants time. On the desktop a thread loops: wait for a command (as long as
/// [`Work::wants_time`] allows), apply it, [`Work::work`] with no budget (one unit: a
/// generation, a job's step, a lab job). In a page the same loop runs in slices: the
/// commands sent so far, then work for the slice's budget.
pub trait Work: Send + 'static {
    /// What the UI sends it.
    type Command: Send + 'static;

    /// Called once where the work will run (its thread), before the first command; false
    /// ends it (it has said why, through its own events).
    fn start(&mut self) -> bool {
        true
    }

    /// Applies one command; false ends the work.
    fn handle(&mut self, c: Self::Command) -> bool;

    /// Works: one unit with no `budget` (a thread of its own), else units until `budget`
    /// is spent (a page's slice). `interrupted` says whether a command is waiting (work that
    /// a newer command supersedes may give up; on the desktop also true once nothing can
    /// send any more).
    fn work(&mut self, budget: Option<Duration>, interrupted: &mut dyn FnMut() -> bool);

    /// When it next wants time: now (zero), after a wait, or `None` until the next command.
    fn wants_time(&self) -> Option<Duration>;

    /// Whether the work has ended by itself (a job that gave its result): its thread
    /// returns. Default: never (it ends when a command says so, or nothing can send one).
    fn done(&self) -> bool {
        false
    }
}
