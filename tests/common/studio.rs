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

/// The studio on central-mountain seed 1, its live run going to `out` (no worker yet).
pub fn studio_at(out: &std::path::Path) -> Studio {
    let args = hexevo::app::StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(out.to_path_buf()),
        ..Default::default()
    };
    hexevo::app::studio_from_args(&args).expect("studio")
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

/// The studio in a harness that draws with wgpu as the window does (lavapipe where there
/// is no GPU), the colony view's renderer installed, `size` points.
pub fn gpu_harness(studio: Studio, size: [f32; 2]) -> Harness<'static, Studio> {
    let rs = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    hexevo::app::view::ColonyGpu::install(&rs);
    let renderer = egui_kittest::wgpu::WgpuTestRenderer::from_render_state(rs.clone());
    Harness::builder()
        .with_size(size)
        .renderer(renderer)
        .build_ui_state(move |ui, s: &mut Studio| s.ui(ui, Some(&rs)), studio)
}

/// The page's studio (saves are downloads, its run in memory) on central-mountain seed 1,
/// after one generation, paused, the replay held at its end and the cursor away: what the
/// page-mode goldens show. `out` only names the run (nothing is written).
pub fn page_studio_after_one_generation(out: &str, size: [f32; 2]) -> Harness<'static, Studio> {
    use hexevo::app::files::Mode;
    use hexevo::app::worker::{Command, RunState};
    use hexevo::app::{studio_from_args, Action, StudioArgs};
    let a = StudioArgs {
        env: Some("central-mountain".into()),
        seed: Some(1),
        out: Some(out.into()),
        ..Default::default()
    };
    let mut s = studio_from_args(&a).expect("studio");
    s.set_file_mode(Mode::Downloads);
    s.connect(|| {}).expect("worker");
    let mut h = gpu_harness(s, size);
    h.step();
    h.state_mut().apply(Action::Command(Command::Step), None);
    step_until(&mut h, "one generation", |s| {
        s.live().generations_done() == 1
            && s.live().state != RunState::Running
            && s.shown().is_some()
    });
    hold_at_end(&mut h);
    h.remove_cursor();
    h
}

/// Holds the replay at the last step of its trial, the whole path drawn, so that a
/// screenshot does not depend on when it was taken (`Seek(true)` also stops playing).
pub fn hold_at_end(h: &mut Harness<'static, Studio>) {
    h.state_mut().apply(
        hexevo::app::Action::Replay(hexevo::app::action::ReplayAction::Seek(true)),
        None,
    );
}

/// Renders the studio in the dark and the light theme and checks each against the golden
/// `{name}_dark` / `{name}_light` (`UPDATE_GOLDEN=1` rewrites them).
pub fn check_both_themes(h: &mut Harness<'static, Studio>, name: &str) {
    for dark in [true, false] {
        h.state_mut()
            .apply(hexevo::app::Action::SetDark(dark), None);
        for _ in 0..3 {
            h.step();
        }
        let img = h.render().expect("render");
        let golden = format!("{name}_{}", if dark { "dark" } else { "light" });
        if let Err(m) = super::golden::check(&golden, &img) {
            panic!("{m}");
        }
    }
}

/// Whether the harness's wgpu adapter draws on the CPU (lavapipe).
pub fn cpu_renderer() -> bool {
    let rs = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    rs.adapter.get_info().device_type == wgpu::DeviceType::Cpu
}
