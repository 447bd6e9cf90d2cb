//! The studio's UI tests' shared steps: waiting on the worker, reading the screen.

use std::time::{Duration, Instant};

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use hexevo::app::Studio;

/// Steps the UI until `done` (the studio drains the worker's events each frame), or
/// panics after three minutes naming `what` it waited for.
pub fn step_until(h: &mut Harness<'static, Studio>, what: &str, done: impl Fn(&Studio) -> bool) {
    let t0 = Instant::now();
    while !done(h.state()) {
        assert!(
            t0.elapsed() < Duration::from_secs(180),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
}

/// Every label and value in the accessibility tree.
pub fn all_texts(h: &Harness<'static, Studio>) -> Vec<String> {
    let texts = std::cell::RefCell::new(Vec::new());
    let _ = h
        .query_all_by(|n| {
            if let Some(l) = n.label() {
                texts.borrow_mut().push(l.to_string());
            }
            if let Some(v) = n.value() {
                texts.borrow_mut().push(v.to_string());
            }
            false
        })
        .count();
    texts.into_inner()
}

/// Whether any label or value on screen contains `want`.
pub fn has_text(h: &Harness<'static, Studio>, want: &str) -> bool {
    all_texts(h).iter().any(|t| t.contains(want))
}
