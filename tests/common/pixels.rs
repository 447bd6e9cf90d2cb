//! Content checks on rendered PNGs: where the colours of the floor, blocks, goal, IR light
//! and path start lie, so a test can assert that a figure shows its parts where they belong
//! (not merely that it is not one colour).

use hexevo::render::build::floor_for;
use hexevo::render::theme::time_color;
use hexevo::render::theme::Style;
use hexevo::render::Color;
use image::RgbaImage;

/// A pixel rectangle `[x0, x1) x [y0, y1)`.
pub type Area = (u32, u32, u32, u32);

/// Whether `p` is within `tol` of `c` in every RGB channel.
pub fn near(p: &image::Rgba<u8>, c: Color, tol: u8) -> bool {
    let c = c.to_rgba8();
    (0..3).all(|i| p.0[i].abs_diff(c[i]) <= tol)
}

/// The pixels of `area` within `tol` of `c`.
pub fn find(img: &RgbaImage, area: Area, c: Color, tol: u8) -> Vec<(u32, u32)> {
    let mut v = Vec::new();
    for y in area.1..area.3.min(img.height()) {
        for x in area.0..area.2.min(img.width()) {
            if near(img.get_pixel(x, y), c, tol) {
                v.push((x, y));
            }
        }
    }
    v
}

/// What a colony panel shows, in coordinates relative to its floor (0..1 from the top-left
/// corner of the colony, x right, y down).
#[derive(Debug)]
pub struct Colony {
    /// Bounding box of the floor colour, in pixels.
    pub floor: Area,
    /// Pixels of block fill.
    pub block_pixels: usize,
    /// Centroid of the block fill.
    pub blocks_at: Option<(f32, f32)>,
    /// Centroid of the UV goal's colour.
    pub goal_at: Option<(f32, f32)>,
    /// Centroid of the IR light's colour.
    pub ir_at: Option<(f32, f32)>,
    /// Centroid of the path's start colour (time 0).
    pub path_start_at: Option<(f32, f32)>,
    /// Pixels of the path's start colour.
    pub path_start_pixels: usize,
}

/// Analyses the colony drawn inside `area` of `img` (light theme).
pub fn colony(img: &RgbaImage, area: Area) -> Colony {
    let floor = find(img, area, floor_for(false, 10.0).color, 3);
    assert!(
        floor.len() > 1000,
        "no colony floor in {area:?} ({} floor pixels)",
        floor.len()
    );
    let x0 = floor.iter().map(|p| p.0).min().unwrap();
    let x1 = floor.iter().map(|p| p.0).max().unwrap() + 1;
    let y0 = floor.iter().map(|p| p.1).min().unwrap();
    let y1 = floor.iter().map(|p| p.1).max().unwrap() + 1;
    let fa = (x0, y0, x1, y1);
    let rel = |pts: &[(u32, u32)]| -> Option<(f32, f32)> {
        (!pts.is_empty()).then(|| {
            let n = pts.len() as f32;
            let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| {
                (a.0 + p.0 as f32 + 0.5, a.1 + p.1 as f32 + 0.5)
            });
            (
                (sx / n - x0 as f32) / (x1 - x0) as f32,
                (sy / n - y0 as f32) / (y1 - y0) as f32,
            )
        })
    };
    let style = Style::default();
    // Wide: blocks lie under translucent cones and outlines too.
    let blocks = find(img, fa, style.block_fill, 24);
    let goal = find(img, fa, style.uv_light, 12);
    let ir = find(img, fa, style.ir_light, 12);
    // Wide: the path runs under translucent sensor cones.
    let start = find(img, fa, time_color(0.0), 30);
    Colony {
        floor: fa,
        block_pixels: blocks.len(),
        blocks_at: rel(&blocks),
        goal_at: rel(&goal),
        ir_at: rel(&ir),
        path_start_at: rel(&start),
        path_start_pixels: start.len(),
    }
}

/// Asserts the parts every colony panel has: blocks (at least `blocks` of 30 x 30), the
/// goal at the middle of the right wall, the IR light at the middle of the top wall, and a
/// path starting in the left part of the colony.
pub fn assert_colony(c: &Colony, blocks: usize, what: &str) {
    let w = (c.floor.2 - c.floor.0) as f32;
    // A 30 cm block is a tenth of the colony's side; its fill inside the outline covers at
    // least a quarter of that square even where jittered blocks overlap.
    let block_px = (w / 10.0).powi(2) * 0.25;
    assert!(
        c.block_pixels as f32 >= blocks as f32 * block_px,
        "{what}: {} block pixels, expected at least {blocks} blocks of {block_px:.0}: {c:?}",
        c.block_pixels
    );
    let goal = c
        .goal_at
        .unwrap_or_else(|| panic!("{what}: no goal: {c:?}"));
    assert!(
        goal.0 > 0.85 && (goal.1 - 0.5).abs() < 0.08,
        "{what}: goal at {goal:?}, expected (0.92, 0.5): {c:?}"
    );
    let ir = c
        .ir_at
        .unwrap_or_else(|| panic!("{what}: no IR light: {c:?}"));
    assert!(
        ir.1 < 0.08 && (ir.0 - 0.5).abs() < 0.08,
        "{what}: IR light at {ir:?}, expected (0.5, 0): {c:?}"
    );
    let start = c
        .path_start_at
        .unwrap_or_else(|| panic!("{what}: no path start: {c:?}"));
    assert!(
        start.0 < 0.4 && c.path_start_pixels >= 5,
        "{what}: path start at {start:?}, expected near the start area (0.13, 0.5): {c:?}"
    );
}
