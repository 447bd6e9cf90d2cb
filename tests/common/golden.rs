//! Golden-image comparison shared by the render tests.
//!
//! Why this shape: a mean or a percentile over a whole image dilutes a small element (a
//! 25 cm feeler is ~100 pixels of a 1024x1024 figure), so the comparison counts pixels in
//! absolute numbers instead:
//!
//! * the per-pixel difference is the largest of |R|, |G|, |B| (alpha is ignored: every
//!   render is opaque, and counting it only dilutes real colour errors);
//! * at most [`Tolerance::max_strong`] pixels of the whole image may differ by more than
//!   [`Tolerance::strong`] (lavapipe's run-to-run noise is a few anti-aliased edge pixels);
//! * in every [`Tolerance::tile`] x `tile` region at most [`Tolerance::max_tile_visible`]
//!   pixels may differ by more than [`Tolerance::visible`], so a faint element (a
//!   time-lapse outline, a thin label) that is removed or moved is caught where it was.
//!
//! `UPDATE_GOLDEN=1` (exactly "1") rewrites a reference; any other value compares. On a
//! failure `<name>.actual.png`, `<name>.expected.png` and `<name>.diff.png` are written to
//! `target/golden-failures/`.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use image::{Rgba, RgbaImage};

/// Thresholds of [`compare`].
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// A pixel is "strongly" different above this max-channel error (0..=255).
    pub strong: u8,
    /// Strongly different pixels allowed in the whole image.
    pub max_strong: usize,
    /// A pixel is "visibly" different above this max-channel error.
    pub visible: u8,
    /// Side of the square regions of the local check, in pixels.
    pub tile: u32,
    /// Visibly different pixels allowed in any one region.
    pub max_tile_visible: usize,
}

/// Loose enough for lavapipe's (and a GPU's) anti-aliasing noise, tight enough for one
/// feeler, cone, label, title, path, block or robot body (see `render_golden.rs`, which
/// removes each and asserts the comparison fails).
pub const TOLERANCE: Tolerance = Tolerance {
    strong: 48,
    max_strong: 24,
    visible: 16,
    tile: 32,
    max_tile_visible: 24,
};

/// What [`compare`] measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Pixels differing by more than `strong`.
    pub strong: usize,
    /// Pixels differing by more than `visible`.
    pub visible: usize,
    /// The region with the most visibly different pixels: (x, y) of its corner, count.
    pub worst_tile: (u32, u32, usize),
    /// Largest max-channel error.
    pub max: u8,
}

impl Report {
    /// Whether the image matches under `tol`.
    pub fn passes(&self, tol: &Tolerance) -> bool {
        self.strong <= tol.max_strong && self.worst_tile.2 <= tol.max_tile_visible
    }

    /// One line for messages.
    pub fn describe(&self, tol: &Tolerance) -> String {
        format!(
            "{} pixels off by more than {} (limit {}), worst {}x{} region at ({}, {}) has {} pixels off by more than {} (limit {}), {} such pixels in all, max error {}",
            self.strong,
            tol.strong,
            tol.max_strong,
            tol.tile,
            tol.tile,
            self.worst_tile.0,
            self.worst_tile.1,
            self.worst_tile.2,
            tol.visible,
            tol.max_tile_visible,
            self.visible,
            self.max
        )
    }
}

/// Max-channel RGB difference of two pixels (alpha ignored).
pub fn pixel_error(a: &Rgba<u8>, b: &Rgba<u8>) -> u8 {
    (0..3).map(|c| a.0[c].abs_diff(b.0[c])).max().unwrap_or(0)
}

/// Compares two images of the same size; also returns a diff image (the expected image
/// faded, visibly different pixels in red).
pub fn compare(actual: &RgbaImage, expected: &RgbaImage, tol: &Tolerance) -> (Report, RgbaImage) {
    assert_eq!(actual.dimensions(), expected.dimensions(), "image sizes");
    let (w, h) = actual.dimensions();
    let (tw, th) = (w.div_ceil(tol.tile), h.div_ceil(tol.tile));
    let mut tiles = vec![0usize; (tw * th) as usize];
    let mut diff = RgbaImage::new(w, h);
    let (mut strong, mut visible, mut max) = (0usize, 0usize, 0u8);
    for (x, y, a) in actual.enumerate_pixels() {
        let e = expected.get_pixel(x, y);
        let m = pixel_error(a, e);
        max = max.max(m);
        if m > tol.strong {
            strong += 1;
        }
        if m > tol.visible {
            visible += 1;
            tiles[((y / tol.tile) * tw + x / tol.tile) as usize] += 1;
        }
        let g = ((e.0[0] as u16 + e.0[1] as u16 + e.0[2] as u16) / 12 + 170) as u8;
        diff.put_pixel(
            x,
            y,
            if m > tol.visible {
                Rgba([255, 0, 0, 255])
            } else {
                Rgba([g, g, g, 255])
            },
        );
    }
    let (i, &n) = tiles
        .iter()
        .enumerate()
        .max_by_key(|&(i, &n)| (n, std::cmp::Reverse(i)))
        .unwrap_or((0, &0));
    let worst_tile = ((i as u32 % tw) * tol.tile, (i as u32 / tw) * tol.tile, n);
    (
        Report {
            strong,
            visible,
            worst_tile,
            max,
        },
        diff,
    )
}

/// Whether `UPDATE_GOLDEN`'s value asks for the references to be rewritten: exactly "1".
pub fn update_requested(value: Option<&OsStr>) -> bool {
    value == Some(OsStr::new("1"))
}

/// Compare or update mode, from the environment.
pub fn update_from_env() -> bool {
    update_requested(std::env::var_os("UPDATE_GOLDEN").as_deref())
}

/// `tests/golden/`.
pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// `target/golden-failures/` (next to the test binaries' `tmp/`).
pub fn failure_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .unwrap_or(Path::new("target"))
        .join("golden-failures")
}

fn save(img: &RgbaImage, path: &Path) -> Result<(), String> {
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
    }
    hexevo::render::save_png_atomic(img, path).map_err(|e| e.to_string())
}

/// Compares `actual` with `<dir>/<name>.png`, or rewrites that file when `update` is true.
/// Err(message) on a mismatch, after writing the failure artefacts.
pub fn check_in(dir: &Path, name: &str, actual: &RgbaImage, update: bool) -> Result<(), String> {
    let reference = dir.join(format!("{name}.png"));
    if update {
        save(actual, &reference)?;
        eprintln!("UPDATE_GOLDEN=1: rewrote {}", reference.display());
        return Ok(());
    }
    let expected = image::open(&reference)
        .map_err(|e| {
            format!(
                "cannot read reference {}: {e} (run `UPDATE_GOLDEN=1 cargo test --test render_golden` to create it)",
                reference.display()
            )
        })?
        .to_rgba8();
    if expected.dimensions() != actual.dimensions() {
        return Err(format!(
            "{name}: size {:?} differs from the reference's {:?}",
            actual.dimensions(),
            expected.dimensions()
        ));
    }
    let (r, diff) = compare(actual, &expected, &TOLERANCE);
    if r.passes(&TOLERANCE) {
        return Ok(());
    }
    let out = failure_dir();
    let paths = ["actual", "expected", "diff"].map(|k| out.join(format!("{name}.{k}.png")));
    save(actual, &paths[0])?;
    save(&expected, &paths[1])?;
    save(&diff, &paths[2])?;
    Err(format!(
        "{name}: image differs from {}: {}; wrote {}, {} and {}",
        reference.display(),
        r.describe(&TOLERANCE),
        paths[0].display(),
        paths[1].display(),
        paths[2].display()
    ))
}

/// [`check_in`] with `tests/golden/` and the mode `UPDATE_GOLDEN` asks for.
pub fn check(name: &str, actual: &RgbaImage) -> Result<(), String> {
    check_in(&golden_dir(), name, actual, update_from_env())
}
