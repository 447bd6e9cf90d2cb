//! Figure layout: every title and legend label fits, at every accepted size.

use super::*;
use crate::render::build::PathColoring;
use crate::render::text::TextMeasure;

/// The panel titles `hexevo paper` gives Fig. 6 (the longest environment names).
fn figure6_like() -> Figure {
    let envs = [
        ("central-mountain", 8),
        ("single-left-ridge", 7),
        ("single-right-ridge", 6),
        ("double-ridge", 6),
        ("random-one", 8),
        ("random-two", 5),
        ("random-three", 12),
    ];
    let panels = envs
        .iter()
        .map(|(e, n)| {
            Panel::new(
                format!("{e}: {n} sensors, 3/3 reached"),
                ColonyScene::colony(),
            )
        })
        .collect();
    crate::render::figures::figure6(panels, PathColoring::Time)
}

/// Fig. 7 with the longest title a design gives (every sensor on).
fn figure7_like() -> Figure {
    let sensors: Vec<String> = (0..12).map(crate::sim::sensor::sensor_label).collect();
    let title = format!(
        "single-right-ridge ({}): outlines every 10 steps (cf. the paper's Fig. 7)",
        sensors.join(", ")
    );
    let left = Panel::new("training world `paper`: 1/1 reached", ColonyScene::colony());
    let right = Panel::new("`reality-gap` world: 0/1 reached", ColonyScene::colony());
    Figure::side_by_side(title, left, right).with_legend(Figure::default_legend(&Style::default()))
}

/// Each overlay label's box in pixels, measured with the renderer's font and shaping.
fn label_boxes(
    fig: &Figure,
    overlay: &Scene,
    w: u32,
    h: u32,
    m: &mut TextMeasure,
) -> Vec<(String, Rect)> {
    let s = fig.px_scale_for(w, h);
    overlay
        .labels
        .iter()
        .map(|l| {
            let size = m.measure(&l.text, l.size_px * s);
            let min = l.pos - l.anchor.fraction() * size;
            (
                l.text.clone(),
                Rect::new(min.x, min.y, min.x + size.x, min.y + size.y),
            )
        })
        .collect()
}

fn overlaps(a: &Rect, b: &Rect) -> bool {
    // One pixel of slack for rounding.
    a.min.x + 1.0 < b.max.x
        && b.min.x + 1.0 < a.max.x
        && a.min.y + 1.0 < b.max.y
        && b.min.y + 1.0 < a.max.y
}

/// Lays `fig` out at `w` x `h` and checks that every label lies in the image, clear of
/// every other label and of every panel.
fn check_fits(fig: &Figure, w: u32, h: u32, m: &mut TextMeasure) -> (Scene, Vec<Viewport>) {
    let (overlay, vps) = fig.build(w, h, &mut |t, size| m.measure(t, size).x);
    let boxes = label_boxes(fig, &overlay, w, h, m);
    let (wf, hf) = (w as f32, h as f32);
    for (t, b) in &boxes {
        assert!(
            b.min.x >= -0.5 && b.min.y >= -0.5 && b.max.x <= wf + 0.5 && b.max.y <= hf + 0.5,
            "{w}x{h}: {t:?} at {b:?} leaves the image"
        );
        for v in &vps {
            assert!(
                !overlaps(b, &v.rect),
                "{w}x{h}: {t:?} at {b:?} runs into a panel at {:?}",
                v.rect
            );
        }
    }
    for (i, (ta, a)) in boxes.iter().enumerate() {
        for (tb, b) in &boxes[i + 1..] {
            assert!(
                !overlaps(a, b),
                "{w}x{h}: {ta:?} at {a:?} runs into {tb:?} at {b:?}"
            );
        }
    }
    for v in &vps {
        assert!(
            v.rect.min.x >= 0.0 && v.rect.max.x <= wf && v.rect.min.y >= 0.0 && v.rect.max.y <= hf
        );
    }
    (overlay, vps)
}

/// The CLI accepts 16..=8192 pixels a side (`render --width/--height`).
const SIZES: [(u32, u32); 9] = [
    (16, 16),
    (16, 8192),
    (8192, 16),
    (64, 64),
    (200, 200),
    (400, 400),
    (1024, 1024),
    (1500, 1100),
    (8192, 8192),
];

#[test]
fn figure_titles_fit_their_panels_at_every_accepted_size() {
    let mut m = TextMeasure::default();
    for fig in [figure6_like(), figure7_like()] {
        for (w, h) in SIZES {
            check_fits(&fig, w, h, &mut m);
        }
        let h7 = fig.fitted_height(1024, &mut |t, s| m.measure(t, s).x);
        check_fits(&fig, 1024, h7, &mut m);
    }
}

#[test]
fn default_size_figures_keep_every_title_whole() {
    let mut m = TextMeasure::default();
    let fig = figure6_like();
    let (overlay, vps) = check_fits(&fig, 1024, 1024, &mut m);
    let all: Vec<&str> = overlay.labels.iter().map(|l| l.text.as_str()).collect();
    let joined = all.join(" ");
    for p in &fig.panels {
        assert!(
            joined.contains(&p.title),
            "{:?} is not drawn whole: {all:?}",
            p.title
        );
    }
    assert!(joined.contains(fig.title.as_deref().unwrap()));
    assert!(!joined.contains("..."), "{all:?}");
    // Titles stay legible: at least 80% of their nominal size.
    let s = fig.px_scale_for(1024, 1024);
    for l in &overlay.labels {
        assert!(
            l.size_px * s >= 0.8 * 12.0 * s,
            "{:?} at {} px",
            l.text,
            l.size_px * s
        );
    }
    // Panels of a 3-column grid at 1024 px are large.
    assert!(vps.iter().all(|v| v.rect.width() > 220.0), "{vps:?}");
}

#[test]
fn figure7_has_no_empty_bands() {
    let mut m = TextMeasure::default();
    let fig = figure7_like();
    let measure = &mut |t: &str, s: f32| m.measure(t, s).x;
    let h = fig.fitted_height(1024, measure);
    assert!((500..=760).contains(&h), "fitted height {h}");
    let mut m = TextMeasure::default();
    for (w, h) in [(1024, h), (1024, 1024), (1400, 1400)] {
        let (overlay, vps) = check_fits(&fig, w, h, &mut m);
        let boxes = label_boxes(&fig, &overlay, w, h, &mut m);
        let panel_top = vps.iter().map(|v| v.rect.min.y).fold(f32::MAX, f32::min);
        let panel_bottom = vps.iter().map(|v| v.rect.max.y).fold(0.0, f32::max);
        let above: Vec<&Rect> = boxes
            .iter()
            .map(|b| &b.1)
            .filter(|b| b.max.y <= panel_top + 1.0)
            .collect();
        let below: Vec<&Rect> = boxes
            .iter()
            .map(|b| &b.1)
            .filter(|b| b.min.y >= panel_bottom - 1.0)
            .collect();
        let first = above.iter().map(|b| b.min.y).fold(f32::MAX, f32::min);
        let last_title = above.iter().map(|b| b.max.y).fold(0.0, f32::max);
        let legend_top = below.iter().map(|b| b.min.y).fold(f32::MAX, f32::min);
        let last = below.iter().map(|b| b.max.y).fold(0.0, f32::max);
        let s = fig.px_scale_for(w, h);
        // Title right above the panels, legend right below them.
        assert!(
            panel_top - last_title <= 12.0 * s,
            "{w}x{h}: {} px between titles and panels",
            panel_top - last_title
        );
        assert!(
            legend_top - panel_bottom <= 16.0 * s,
            "{w}x{h}: {} px between panels and legend",
            legend_top - panel_bottom
        );
        // What is left over is split evenly above and below.
        let (top_margin, bottom_margin) = (first, h as f32 - last);
        assert!(
            (top_margin - bottom_margin).abs() <= 12.0 * s,
            "{w}x{h}: margins {top_margin} and {bottom_margin}"
        );
        if h < 1024 {
            assert!(
                top_margin + bottom_margin <= 0.1 * h as f32,
                "{w}x{h}: margins {top_margin} + {bottom_margin}"
            );
        }
    }
}

#[test]
fn grid_layout_keeps_panels_inside_and_square() {
    let panels = (0..6)
        .map(|i| Panel::new(format!("env {i}"), ColonyScene::colony()))
        .collect();
    let fig = Figure::new(Some("Figure 6".into()), panels, 3)
        .with_legend(Figure::default_legend(&Style::default()));
    let (overlay, vps) = fig.build(900, 600, &mut |t, s| t.len() as f32 * s * 0.5);
    assert_eq!(vps.len(), 6);
    assert_eq!(fig.grid_shape(), (3, 2));
    for v in &vps {
        assert!(v.rect.min.x >= 0.0 && v.rect.max.x <= 900.0);
        assert!(v.rect.min.y >= 28.0 && v.rect.max.y <= 600.0);
        assert!((v.rect.width() - v.rect.height()).abs() <= 1.0);
        assert!(v.clip);
    }
    // Rows don't overlap.
    assert!(vps[0].rect.max.y <= vps[3].rect.min.y);
    // Title + 6 panel titles + 7 legend labels.
    assert_eq!(overlay.labels.len(), 1 + 6 + 7);
}
