//! Golden-image tests for `hexevo::render`: render fixed scenes offscreen and compare them
//! with reference PNGs in `tests/golden/`.
//!
//! * Tolerance: mean absolute error per channel and the 99th-percentile per-pixel error
//!   (max over RGBA) must stay under thresholds loose enough for GPU-vs-lavapipe
//!   rasterisation differences but tight enough to catch a missing block or robot.
//! * On failure `<name>.actual.png` and `<name>.diff.png` are written to
//!   `target/golden-failures/` and the message gives paths and metrics.
//! * `UPDATE_GOLDEN=1 cargo test --test render_golden` rewrites the references.
//! * Without a GPU adapter these tests FAIL with the NoAdapter message (never skip).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

use hexevo::render::{self, demo, GpuContext, Offscreen};
use image::RgbaImage;

/// Mean absolute error per channel, in 0..=255 units.
const MAX_MEAN_ABS: f64 = 1.0;
/// 99th percentile of the per-pixel max-channel error, in 0..=255 units.
const MAX_P99: u8 = 40;
/// A pixel is "bad" when its max-channel error exceeds this...
const BAD_ERROR: u8 = 64;
/// ...and at most this fraction of pixels may be bad (a missing 30 cm block is ~1%).
const MAX_BAD_FRACTION: f64 = 0.0025;

fn gpu() -> &'static Mutex<Offscreen> {
    static OFF: OnceLock<Mutex<Offscreen>> = OnceLock::new();
    OFF.get_or_init(|| {
        let ctx = match GpuContext::headless() {
            Ok(c) => c,
            Err(e) => panic!("{e}"),
        };
        eprintln!("render_golden: adapter {}", ctx.info);
        Mutex::new(Offscreen::new(&ctx))
    })
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn failure_dir() -> PathBuf {
    // CARGO_TARGET_TMPDIR = <target>/tmp
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .unwrap_or(Path::new("target"))
        .join("golden-failures")
}

#[derive(Debug)]
struct Metrics {
    mean_abs: f64,
    p99: u8,
    max: u8,
    bad_fraction: f64,
}

fn compare(actual: &RgbaImage, expected: &RgbaImage) -> (Metrics, RgbaImage) {
    assert_eq!(actual.dimensions(), expected.dimensions());
    let mut sum = 0u64;
    let mut hist = [0u64; 256];
    let mut diff = RgbaImage::new(actual.width(), actual.height());
    for ((a, e), d) in actual
        .pixels()
        .zip(expected.pixels())
        .zip(diff.pixels_mut())
    {
        let mut m = 0u8;
        for c in 0..4 {
            let v = a.0[c].abs_diff(e.0[c]);
            sum += v as u64;
            m = m.max(v);
        }
        hist[m as usize] += 1;
        // Faded reference with the error in red.
        let g = (e.0[0] as u16 + e.0[1] as u16 + e.0[2] as u16) / 3;
        let g = (g / 4 + 160) as u8;
        *d = if m > 8 {
            image::Rgba([255, 255 - m, 255 - m, 255])
        } else {
            image::Rgba([g, g, g, 255])
        };
    }
    let n = (actual.width() * actual.height()) as u64;
    let mut acc = 0u64;
    let mut p99 = 0u8;
    for (v, count) in hist.iter().enumerate() {
        acc += count;
        if acc * 100 >= n * 99 {
            p99 = v as u8;
            break;
        }
    }
    let max = hist.iter().rposition(|&c| c > 0).unwrap_or(0) as u8;
    let bad: u64 = hist[BAD_ERROR as usize + 1..].iter().sum();
    (
        Metrics {
            mean_abs: sum as f64 / (n * 4) as f64,
            p99,
            max,
            bad_fraction: bad as f64 / n as f64,
        },
        diff,
    )
}

fn metrics_ok(m: &Metrics) -> bool {
    m.mean_abs <= MAX_MEAN_ABS && m.p99 <= MAX_P99 && m.bad_fraction <= MAX_BAD_FRACTION
}

/// Compare with `tests/golden/<name>.png`; Err(message) on mismatch.
fn check_golden(name: &str, actual: &RgbaImage) -> Result<Metrics, String> {
    let reference = golden_dir().join(format!("{name}.png"));
    if std::env::var_os("UPDATE_GOLDEN").is_some_and(|v| v != "0") {
        render::save_png_atomic(actual, &reference).map_err(|e| e.to_string())?;
        eprintln!("updated {}", reference.display());
        return Ok(Metrics {
            mean_abs: 0.0,
            p99: 0,
            max: 0,
            bad_fraction: 0.0,
        });
    }
    let expected = image::open(&reference)
        .map_err(|e| {
            format!(
                "cannot read reference {}: {e} (run with UPDATE_GOLDEN=1 to create it)",
                reference.display()
            )
        })?
        .to_rgba8();
    if expected.dimensions() != actual.dimensions() {
        return Err(format!(
            "{name}: size {:?} differs from reference {:?}",
            actual.dimensions(),
            expected.dimensions()
        ));
    }
    let (m, diff) = compare(actual, &expected);
    if metrics_ok(&m) {
        return Ok(m);
    }
    let dir = failure_dir();
    let a = dir.join(format!("{name}.actual.png"));
    let d = dir.join(format!("{name}.diff.png"));
    render::save_png_atomic(actual, &a).map_err(|e| e.to_string())?;
    render::save_png_atomic(&diff, &d).map_err(|e| e.to_string())?;
    Err(format!(
        "{name}: image differs from {}: mean abs error {:.3} (limit {MAX_MEAN_ABS}), p99 error {} (limit {MAX_P99}), pixels off by more than {BAD_ERROR}: {:.3}% (limit {:.3}%), max {}; wrote {} and {}",
        reference.display(),
        m.mean_abs,
        m.p99,
        m.bad_fraction * 100.0,
        MAX_BAD_FRACTION * 100.0,
        m.max,
        a.display(),
        d.display()
    ))
}

fn render_scene(scene: &render::Scene, w: u32, h: u32) -> RgbaImage {
    let mut off = gpu().lock().unwrap_or_else(|e| e.into_inner());
    off.render_scene(scene, w, h).expect("render scene")
}

#[test]
fn golden_colony_scene() {
    let img = render_scene(&demo::demo_scene(), 384, 384);
    if let Err(msg) = check_golden("colony_scene", &img) {
        panic!("{msg}");
    }
}

#[test]
fn golden_figure_two_panels() {
    let fig = demo::demo_figure();
    let img = {
        let mut off = gpu().lock().unwrap_or_else(|e| e.into_inner());
        off.render_figure(&fig, 512, 300).expect("render figure")
    };
    if let Err(msg) = check_golden("figure_two_panels", &img) {
        panic!("{msg}");
    }
}

/// The comparison must be able to fail: a scene with one block removed, or a robot moved,
/// has to be rejected against the reference.
#[test]
fn golden_detects_altered_scene() {
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        return;
    }
    let reference = image::open(golden_dir().join("colony_scene.png"))
        .expect("reference colony_scene.png (run with UPDATE_GOLDEN=1 first)")
        .to_rgba8();

    let mut missing_block = demo::demo_scene();
    missing_block.blocks.remove(3);
    let img = render_scene(&missing_block, 384, 384);
    let (m, _) = compare(&img, &reference);
    eprintln!("missing block: {m:?}");
    assert!(
        !metrics_ok(&m),
        "a scene missing a block passed the golden comparison: {m:?}"
    );

    let mut moved = demo::demo_scene();
    if let Some(r) = moved.robots.last_mut() {
        r.pose.heading_deg += 90.0;
    }
    let img = render_scene(&moved, 384, 384);
    let (m, _) = compare(&img, &reference);
    eprintln!("robot turned: {m:?}");
    assert!(
        !metrics_ok(&m),
        "a scene with the robot turned passed the golden comparison: {m:?}"
    );

    // And the unaltered scene passes against its own reference.
    let img = render_scene(&demo::demo_scene(), 384, 384);
    let (m, _) = compare(&img, &reference);
    assert!(metrics_ok(&m), "unaltered scene failed: {m:?}");
}

/// Readback returns exactly width x height even when rows need padding (width*4 % 256 != 0).
#[test]
fn odd_size_readback() {
    let mut s = render::Scene::colony();
    s.blocks.push(render::Block::new(150.0, 150.0));
    let img = render_scene(&s, 203, 97);
    assert_eq!(img.dimensions(), (203, 97));
    // Centre pixel is the grey block, a corner is the white background.
    let c = img.get_pixel(101, 48).0;
    assert!(c[0] < 200 && c[0] > 100, "block grey at centre, got {c:?}");
    let corner = img.get_pixel(0, 0).0;
    assert_eq!(corner, [255, 255, 255, 255]);
}

#[test]
fn no_adapter_message_is_one_clear_line() {
    let msg = render::RenderError::NoAdapter.to_string();
    assert!(!msg.contains('\n'));
    assert!(msg.contains("apt-get install mesa-vulkan-drivers libvulkan1"));
}
