//! The page's half of [`super`] (wasm32): one thread, so work runs in slices on the event
//! loop (`setTimeout` turns) or in the frames that pump it; the GA may have a Web Worker
//! of its own; no file system, so saves are downloads and loads the file picker.

use std::cell::{Cell, RefCell};
use std::collections::VecDeque;
use std::rc::{Rc, Weak};
use std::sync::mpsc::Receiver;
use std::time::Duration;

use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};

use super::work::{Picked, Work};

/// A page has one thread.
pub const HAS_THREADS: bool = false;
/// Background work runs on the page's thread, between frames.
pub const RUNS_IN: &str = "page-thread";

struct Inner<W: Work> {
    work: RefCell<W>,
    queue: RefCell<VecDeque<W::Command>>,
    /// The slices' length, where the work schedules its own ([`Background::in_slices`]).
    slice: Cell<Option<Duration>>,
    scheduled: Cell<bool>,
    ended: Cell<bool>,
}

/// A [`Work`] living in the page's thread: commands are queued, and the work runs when
/// the owner pumps it ([`Background::pump`], a frame's few milliseconds) or, once
/// [`Background::in_slices`] is set, in slices of that length, each a `setTimeout` turn of
/// the event loop, for as long as it wants time ([`Background::kick`] starts them again
/// after a command). A slice that finds the work borrowed (a frame reading it) tries
/// again next turn; the slices hold only a weak reference, so dropping this ends them.
pub struct Background<W: Work> {
    inner: Rc<Inner<W>>,
}

impl<W: Work> Background<W> {
    /// The work in this thread (its [`Work::start`] is called now); `name` labels it.
    pub fn start(name: &str, work: W) -> std::io::Result<Self> {
        let _ = name;
        let mut work = work;
        let started = work.start();
        Ok(Self {
            inner: Rc::new(Inner {
                work: RefCell::new(work),
                queue: RefCell::default(),
                slice: Cell::new(None),
                scheduled: Cell::new(false),
                ended: Cell::new(!started),
            }),
        })
    }

    /// Nothing to wait for in a page: the same value.
    pub fn detached(self) -> Self {
        self
    }

    /// Runs the work in slices of `budget` on the event loop (after each [`Background::kick`]).
    pub fn in_slices(self, budget: Duration) -> Self {
        self.inner.slice.set(Some(budget));
        self
    }

    /// Queues a command (applied at the next pump or slice).
    pub fn send(&self, c: W::Command) {
        self.inner.queue.borrow_mut().push_back(c);
    }

    /// Schedules a slice now if the work runs in slices and none is scheduled.
    pub fn kick(&self) {
        if self.inner.slice.get().is_some() && !self.inner.scheduled.get() {
            schedule(Rc::downgrade(&self.inner), Duration::ZERO);
        }
    }

    /// Applies the commands queued and works for up to `budget` (one unit with none);
    /// returns the wait before the work wants time again, or `None` until the next
    /// command (`Some(0)` also when the work was borrowed).
    pub fn pump(&self, budget: Option<Duration>) -> Option<Duration> {
        pump(&self.inner, budget)
    }

    /// `f` of the work, unless a slice holds it.
    pub fn with_work<R>(&self, f: impl FnOnce(&W) -> R) -> Option<R> {
        self.inner.work.try_borrow().ok().map(|w| f(&w))
    }
}

fn pump<W: Work>(inner: &Inner<W>, budget: Option<Duration>) -> Option<Duration> {
    let Ok(mut w) = inner.work.try_borrow_mut() else {
        return Some(Duration::ZERO);
    };
    if inner.ended.get() {
        return None;
    }
    loop {
        let Some(c) = inner.queue.borrow_mut().pop_front() else {
            break;
        };
        if !w.handle(c) {
            inner.ended.set(true);
            return None;
        }
    }
    w.work(budget, &mut || !inner.queue.borrow().is_empty());
    if w.done() {
        inner.ended.set(true);
        return None;
    }
    w.wants_time()
}

fn schedule<W: Work>(this: Weak<Inner<W>>, after: Duration) {
    let Some(strong) = this.upgrade() else { return };
    strong.scheduled.set(true);
    let slice = Closure::once_into_js(move || {
        let Some(l) = this.upgrade() else { return };
        l.scheduled.set(false);
        if let Some(wait) = pump(&l, l.slice.get()) {
            schedule(this, wait);
        }
    });
    let ms = i32::try_from(after.as_millis()).unwrap_or(i32::MAX);
    if !set_timeout(&slice, ms) {
        strong.scheduled.set(false);
    }
}

/// `setTimeout(cb, ms)` on whichever global this runs under (the page's window or a
/// worker's scope: both have it); false where it could not be called.
fn set_timeout(cb: &JsValue, ms: i32) -> bool {
    let global = js_sys::global();
    js_sys::Reflect::get(&global, &JsValue::from_str("setTimeout"))
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        .is_some_and(|f| f.call2(&global, cb, &JsValue::from(ms)).is_ok())
}

/// The next value if one is there: a page cannot wait (tests and headless drivers pump
/// the work first).
pub fn wait_for<T>(rx: &Receiver<T>, _timeout: Duration) -> Option<T> {
    rx.try_recv().ok()
}

/// A Web Worker of the page's (`script` beside the page, a module): messages are strings
/// (JSON), the ones received kept until taken. Terminated when dropped.
pub struct WebWorker {
    worker: web_sys::Worker,
    inbox: Rc<RefCell<VecDeque<String>>>,
    heard: Rc<Cell<bool>>,
    _on_message: Closure<dyn FnMut(web_sys::MessageEvent)>,
}

impl WebWorker {
    /// Starts `script` as a module worker; `wake` is called on every message (the page's
    /// repaint). Fails where the browser has no module workers.
    pub fn start(script: &str, wake: impl Fn() + 'static) -> Result<Self, String> {
        let opts = web_sys::WorkerOptions::new();
        opts.set_type(web_sys::WorkerType::Module);
        let worker = web_sys::Worker::new_with_options(script, &opts)
            .map_err(|e| format!("cannot start the page's GA worker: {e:?}"))?;
        let inbox: Rc<RefCell<VecDeque<String>>> = Rc::default();
        let heard = Rc::new(Cell::new(false));
        let (i, h) = (inbox.clone(), heard.clone());
        let on_message =
            Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
                if let Some(text) = e.data().as_string() {
                    i.borrow_mut().push_back(text);
                    h.set(true);
                }
                wake();
            });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        Ok(Self {
            worker,
            inbox,
            heard,
            _on_message: on_message,
        })
    }

    /// Whether the worker has spoken (it listens once it has: messages posted before are
    /// lost).
    pub fn heard(&self) -> bool {
        self.heard.get()
    }

    /// Posts a message.
    pub fn post(&self, text: &str) {
        let _ = self.worker.post_message(&JsValue::from_str(text));
    }

    /// The messages received since the last call, oldest first.
    pub fn take_messages(&self) -> Vec<String> {
        self.inbox.borrow_mut().drain(..).collect()
    }
}

impl Drop for WebWorker {
    fn drop(&mut self) {
        self.worker.terminate();
    }
}

/// A Web Worker's side: its messages from the page and to it.
pub mod scope {
    use wasm_bindgen::closure::Closure;
    use wasm_bindgen::{JsCast, JsValue};

    /// Calls `on_message` with each (string) message the page posts.
    pub fn listen(mut on_message: impl FnMut(String) + 'static) {
        let on_message =
            Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
                if let Some(text) = e.data().as_string() {
                    on_message(text);
                }
            });
        let global: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
        global.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        on_message.forget();
    }

    /// Posts `text` to the page.
    pub fn post(text: &str) {
        let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
        let _ = scope.post_message(&JsValue::from_str(text));
    }
}

fn document() -> web_sys::Document {
    web_sys::window()
        .and_then(|w| w.document())
        .expect("a page has a document")
}

/// Offers `bytes` to the user as a download named `name`.
pub fn download(name: &str, bytes: &[u8], mime: &str) -> Result<(), String> {
    let fail = |e: wasm_bindgen::JsValue| format!("{name}: download failed ({e:?})");
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts).map_err(fail)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(fail)?;
    let a = document()
        .create_element("a")
        .map_err(fail)?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| format!("{name}: no <a>"))?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url).map_err(fail)
}

/// Opens the browser's file picker for `accept` (e.g. ".toml") and puts the picked file's
/// name and text into `inbox` once read.
pub fn pick_file(accept: &str, inbox: Picked) {
    let Ok(input) = document()
        .create_element("input")
        .map(|e| e.unchecked_into::<web_sys::HtmlInputElement>())
    else {
        return;
    };
    input.set_type("file");
    input.set_accept(accept);
    let picked = input.clone();
    let on_change = Closure::once_into_js(move || {
        let Some(file) = picked.files().and_then(|l| l.get(0)) else {
            return;
        };
        let name = file.name();
        wasm_bindgen_futures::spawn_local(async move {
            let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
            if let Some(text) = text.ok().and_then(|t| t.as_string()) {
                *inbox.borrow_mut() = Some((name, text));
            }
        });
    });
    input.set_onchange(Some(on_change.unchecked_ref()));
    input.click();
}
