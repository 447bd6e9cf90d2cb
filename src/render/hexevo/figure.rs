//! Multi-panel figures: a grid of scenes with panel titles, a figure title and a legend,
//! rendered into one image (Figure 6 = per-environment grid, Figure 7 = two panels).

use glam::Vec2;
use image::RgbaImage;

use crate::render::offscreen::{Offscreen, PendingImage};
use crate::render::renderer::{Layer, Renderer};
use crate::render::scene::*;
use crate::render::RenderError;

/// One panel of a figure: a titled scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Its title.
    pub title: String,
    /// Its scene.
    pub scene: Scene,
    /// Narrowest the panel may be drawn, in pixels at scale 1, with its scene's labels
    /// (0: always). Tick labels need a margin the panel only has when it is large enough;
    /// below this width they are left out rather than run into each other.
    pub labels_min_px: f32,
}

impl Panel {
    /// A panel of `scene` titled `title`.
    pub fn new(title: impl Into<String>, scene: Scene) -> Panel {
        Panel {
            title: title.into(),
            scene,
            labels_min_px: 0.0,
        }
    }
}

/// What a legend entry shows before its label.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Swatch {
    /// Filled square.
    Fill(Color),
    /// Short line.
    Line(Color),
    /// Line with a colour ramp (e.g. time: `time_color(0)` -> `time_color(1)`).
    Ramp(Color, Color),
    /// Filled circle.
    Dot(Color),
}

/// One legend entry.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// Its mark.
    pub swatch: Swatch,
    /// Its text.
    pub label: String,
}

impl LegendEntry {
    /// A legend entry.
    pub fn new(swatch: Swatch, label: impl Into<String>) -> LegendEntry {
        LegendEntry {
            swatch,
            label: label.into(),
        }
    }
}

/// A grid of panels with a title and a legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Its title.
    pub title: Option<String>,
    /// Its panels, row by row.
    pub panels: Vec<Panel>,
    /// Grid columns; 0 = automatic (ceil(sqrt(n))).
    pub columns: usize,
    /// The legend below the panels.
    pub legend: Vec<LegendEntry>,
    /// The page colour.
    pub background: Color,
    /// The colour of the titles and the legend's text (default [`theme::INK`]; a light
    /// one on a dark page).
    ///
    /// [`theme::INK`]: crate::render::theme::INK
    pub ink: Color,
    /// Scale for font sizes and line widths; `None` = `max(1, min(w, h) / 700)`.
    pub px_scale: Option<f32>,
}

impl Figure {
    /// A figure of `panels` in `columns` columns.
    pub fn new(title: Option<String>, panels: Vec<Panel>, columns: usize) -> Figure {
        Figure {
            title,
            panels,
            columns,
            legend: Vec::new(),
            background: Color::WHITE,
            ink: crate::render::theme::INK,
            px_scale: None,
        }
    }
    /// Two panels side by side (Figure 7).
    pub fn side_by_side(title: impl Into<String>, left: Panel, right: Panel) -> Figure {
        Figure::new(Some(title.into()), vec![left, right], 2)
    }
    /// The figure with `legend`.
    pub fn with_legend(mut self, legend: Vec<LegendEntry>) -> Figure {
        self.legend = legend;
        self
    }
    /// The standard legend for colony scenes.
    pub fn default_legend(style: &Style) -> Vec<LegendEntry> {
        vec![
            LegendEntry::new(Swatch::Fill(style.block_fill), "block"),
            LegendEntry::new(Swatch::Dot(style.ir_light), "IR light"),
            LegendEntry::new(Swatch::Dot(style.uv_light), "UV goal"),
            LegendEntry::new(Swatch::Line(style.tactile), "tactile"),
            LegendEntry::new(Swatch::Fill(style.ir_sensor), "IR sensor"),
            LegendEntry::new(Swatch::Fill(style.uv_sensor), "UV sensor"),
            LegendEntry::new(
                Swatch::Ramp(time_color(0.0), time_color(1.0)),
                "path (time)",
            ),
        ]
    }

    /// The pixel scale of text and lines at `width` x `height` pixels.
    pub fn px_scale_for(&self, width: u32, height: u32) -> f32 {
        self.px_scale
            .unwrap_or_else(|| (width.min(height) as f32 / 700.0).max(1.0))
    }

    /// Columns and rows of the grid.
    pub fn grid_shape(&self) -> (usize, usize) {
        let n = self.panels.len().max(1);
        let cols = if self.columns == 0 {
            (n as f32).sqrt().ceil() as usize
        } else {
            self.columns.min(n)
        };
        (cols, n.div_ceil(cols))
    }

    /// Lay the figure out in a `width` x `height` image: returns the overlay scene (pixel
    /// units: background, titles, legend) and one viewport per panel. `measure(text, size)`
    /// gives a label's pixel width.
    ///
    /// Every title and legend label is fitted to the width it has (see [`fit_text`]): the
    /// figure title to the image, each panel title to its grid cell, so titles never run
    /// into each other or off the image at any size; text that cannot be drawn legibly
    /// ([`MIN_TEXT_PX`]) is left out. The title, the grid and the legend are stacked
    /// without gaps between them and the stack is centred vertically, so a figure whose
    /// panels cannot fill the height (two square panels side by side in a square image)
    /// has equal margins above and below, not empty bands inside.
    pub fn build(
        &self,
        width: u32,
        height: u32,
        measure: &mut dyn FnMut(&str, f32) -> f32,
    ) -> (Scene, Vec<Viewport>) {
        let (overlay, viewports, _) = self.layout(width, height, measure);
        (overlay, viewports)
    }

    /// [`Figure::build`], plus the height the stacked content uses (without margins).
    fn layout(
        &self,
        width: u32,
        height: u32,
        measure: &mut dyn FnMut(&str, f32) -> f32,
    ) -> (Scene, Vec<Viewport>, f32) {
        let s = self.px_scale_for(width, height);
        let (w, h) = (width as f32, height as f32);
        let mut overlay = Scene::blank(Rect::new(0.0, 0.0, w, h));
        overlay.background = Some(self.background);
        let text = self.ink;
        // Margins and gaps shrink with tiny images, so the panels stay inside.
        let small = w.min(h);
        let m = (10.0 * s).min(small * 0.05);

        // Figure title: up to two lines across the image.
        let title = self
            .title
            .as_deref()
            .and_then(|t| fit_text(t, 18.0 * s, w - 2.0 * m, 2, measure))
            .filter(|f| f.height() <= h * 0.2);
        let title_h = title.as_ref().map_or(0.0, |f| f.height() + 6.0 * s);

        // Legend: entries packed into centred rows; the font shrinks if one entry is wider
        // than the image, and the legend is left out where it would not be legible.
        let legend = self.legend_rows(w - 2.0 * m, 12.0 * s, s, measure);
        let legend = legend.filter(|l| l.height + 4.0 * s <= h * 0.25);
        let legend_h = legend.as_ref().map_or(0.0, |l| l.height + 4.0 * s);

        // Grid cells in the height left.
        let (cols, rows) = self.grid_shape();
        let gap = (12.0 * s).min(small * 0.04);
        let avail_h = (h - 2.0 * m - title_h - legend_h).max(1.0);
        let grid_w = (w - 2.0 * m - gap * (cols - 1) as f32).max(1.0);
        let grid_h = (avail_h - gap * (rows - 1) as f32).max(1.0);
        let cell = Vec2::new(grid_w / cols as f32, grid_h / rows as f32);

        // Panel titles: each fitted to its cell, then all drawn at the smallest size any
        // needs, so the grid reads evenly; left out where the scene would lose half its cell.
        let nominal = 13.0 * s;
        let title_w = cell.x - 4.0 * s;
        let mut fit_all = |size: f32, lines: usize| -> Vec<Option<FittedText>> {
            self.panels
                .iter()
                .map(|p| {
                    (!p.title.is_empty())
                        .then(|| fit_text(&p.title, size, title_w, lines, measure))
                        .flatten()
                })
                .collect()
        };
        let smallest = |fits: &[Option<FittedText>], from: f32| {
            fits.iter()
                .flatten()
                .map(|f| f.size_px)
                .fold(from, f32::min)
        };
        let band = |titles: &[Option<FittedText>]| {
            titles
                .iter()
                .flatten()
                .map(|f| f.height() + 4.0 * s)
                .fold(0.0, f32::max)
        };
        let size = smallest(&fit_all(nominal, 2), nominal);
        let mut panel_titles: Vec<Option<FittedText>> = fit_all(size, 2)
            .into_iter()
            .map(|f| f.filter(|f| f.size_px == size || f.size_px <= MIN_TEXT_PX))
            .collect();
        let mut th = band(&panel_titles);
        if th > cell.y * 0.25 {
            // Small cells: one line each (smaller, or shortened) leaves room for the scene.
            let size = smallest(&fit_all(size, 1), size);
            panel_titles = fit_all(size, 1);
            th = band(&panel_titles);
        }
        if th > cell.y * 0.5 {
            panel_titles.iter_mut().for_each(|t| *t = None);
            th = 0.0;
        }

        // Scene sizes; rows as tall as their tallest panel; the stack centred.
        let sizes: Vec<Vec2> = self
            .panels
            .iter()
            .map(|p| {
                let (aw, ah) = (cell.x, (cell.y - th).max(1.0));
                let view = p.scene.camera.view;
                let aspect = view.width() / view.height().max(1e-6);
                if aw / ah > aspect {
                    Vec2::new(ah * aspect, ah)
                } else {
                    Vec2::new(aw, aw / aspect)
                }
            })
            .collect();
        let row_h: Vec<f32> = (0..rows)
            .map(|r| {
                sizes
                    .iter()
                    .skip(r * cols)
                    .take(cols)
                    .map(|v| v.y + th)
                    .fold(0.0, f32::max)
            })
            .collect();
        let used = title_h + row_h.iter().sum::<f32>() + gap * (rows - 1) as f32 + legend_h;
        let top = m + ((h - 2.0 * m - used) * 0.5).max(0.0);

        if let Some(t) = &title {
            push_lines(&mut overlay, t, Vec2::new(w * 0.5, top), s, text);
        }
        let mut viewports = Vec::with_capacity(self.panels.len());
        let mut y_row = top + title_h;
        for (r, rh) in row_h.iter().enumerate() {
            for i in (r * cols)..((r + 1) * cols).min(self.panels.len()) {
                let cx = m + (i % cols) as f32 * (cell.x + gap) + cell.x * 0.5;
                let v = sizes[i];
                if let Some(t) = &panel_titles[i] {
                    push_lines(&mut overlay, t, Vec2::new(cx, y_row + 2.0 * s), s, text);
                }
                let rect = Rect::new(
                    (cx - v.x * 0.5).round(),
                    (y_row + th).round(),
                    (cx + v.x * 0.5).round(),
                    (y_row + th + v.y).round(),
                );
                viewports.push(Viewport::sub(rect, [width, height], s));
            }
            y_row += rh + gap;
        }
        if let Some(l) = &legend {
            let y0 = y_row - gap + 4.0 * s;
            self.push_legend(&mut overlay, l, y0, w, m, s, text);
        }
        (overlay, viewports, used)
    }

    /// Packs the legend into rows of `avail` px at `size_px` (smaller if one entry is wider
    /// than `avail`); `None` when it cannot be legible.
    fn legend_rows(
        &self,
        avail: f32,
        size_px: f32,
        s: f32,
        measure: &mut dyn FnMut(&str, f32) -> f32,
    ) -> Option<LegendLayout> {
        if self.legend.is_empty() {
            return None;
        }
        let (sw, gap, sep) = (18.0 * s, 6.0 * s, 16.0 * s);
        let widest = self
            .legend
            .iter()
            .map(|e| measure(&e.label, size_px))
            .fold(0.0, f32::max);
        let room = avail - sw - gap;
        let size_px = if widest <= room {
            size_px
        } else {
            size_px * room / widest.max(1e-3) * 0.98
        };
        if size_px < MIN_TEXT_PX {
            return None;
        }
        let widths: Vec<f32> = self
            .legend
            .iter()
            .map(|e| measure(&e.label, size_px))
            .collect();
        if widths.iter().any(|tw| sw + gap + tw > avail) {
            return None;
        }
        let mut rows: Vec<(Vec<usize>, f32)> = vec![(Vec::new(), 0.0)];
        for (i, tw) in widths.iter().enumerate() {
            let ew = sw + gap + tw;
            let row = rows.last_mut().expect("one row");
            let add = if row.0.is_empty() { ew } else { sep + ew };
            if !row.0.is_empty() && row.1 + add > avail {
                rows.push((vec![i], ew));
            } else {
                row.0.push(i);
                row.1 += add;
            }
        }
        let lh = (22.0 * s).max(size_px * 1.5);
        Some(LegendLayout {
            height: lh * rows.len() as f32,
            line_height: lh,
            size_px,
            widths,
            rows,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn push_legend(
        &self,
        overlay: &mut Scene,
        l: &LegendLayout,
        y0: f32,
        w: f32,
        m: f32,
        s: f32,
        text: Color,
    ) {
        let (sw, gap, sep) = (18.0 * s, 6.0 * s, 16.0 * s);
        for (r, (items, total)) in l.rows.iter().enumerate() {
            let mut x = ((w - total) * 0.5).max(m);
            let cy = y0 + l.line_height * (r as f32 + 0.5);
            for &i in items {
                let (e, tw) = (&self.legend[i], l.widths[i]);
                let c = Vec2::new(x + sw * 0.5, cy);
                let line_w = Width::Px(3.0);
                match e.swatch {
                    Swatch::Fill(col) => overlay.shapes.push(Shape::Rect {
                        rect: Rect::from_center_size(c, Vec2::new(sw, 10.0 * s)),
                        fill: col,
                        stroke: col.lerp(Color::BLACK, 0.35),
                        stroke_width: Width::Px(1.0),
                    }),
                    Swatch::Dot(col) => overlay.shapes.push(Shape::Circle {
                        center: c,
                        radius: 5.0 * s,
                        fill: col,
                        stroke: crate::render::theme::INK,
                        stroke_width: Width::Px(1.0),
                    }),
                    Swatch::Line(col) => overlay.shapes.push(Shape::Line {
                        a: c - Vec2::X * sw * 0.5,
                        b: c + Vec2::X * sw * 0.5,
                        color: col,
                        width: line_w,
                    }),
                    Swatch::Ramp(a, b) => {
                        let n = 8;
                        let pts = (0..=n)
                            .map(|i| c + Vec2::X * sw * (i as f32 / n as f32 - 0.5))
                            .collect();
                        let colors = (0..=n).map(|i| a.lerp(b, i as f32 / n as f32)).collect();
                        overlay.paths.push(Path {
                            points: pts,
                            colors,
                            width: line_w,
                        });
                    }
                }
                overlay.labels.push(
                    Label::new(
                        e.label.clone(),
                        Vec2::new(x + sw + gap, cy),
                        Space::Colony,
                        l.size_px / s,
                    )
                    .anchored(Anchor::CenterLeft)
                    .colored(text),
                );
                x += sw + gap + tw + sep;
            }
        }
    }

    /// The height at which this figure's panels just fill `width`, with the usual margins:
    /// the default height of a figure whose panels sit side by side (Fig. 7), so that it
    /// has no empty bands.
    pub fn fitted_height(&self, width: u32, measure: &mut dyn FnMut(&str, f32) -> f32) -> u32 {
        let mut h = width;
        for _ in 0..6 {
            // Lay out at this height's scale in a tall image: the panels are then limited
            // by the width, and the content height is what this width needs.
            let mut tall = self.clone();
            let s = self.px_scale_for(width, h);
            tall.px_scale = Some(s);
            let (_, _, used) = tall.layout(width, 8192, measure);
            let need = ((used + 20.0 * s).ceil() as u32).clamp(16, 8192);
            if need == h {
                break;
            }
            h = need;
        }
        h
    }
}

/// Smallest font size, in pixels, that a title or legend label is drawn at; below it,
/// text is shortened with "..." or left out.
pub const MIN_TEXT_PX: f32 = 7.0;

/// Fewest characters of a title kept before "..." when it is shortened.
const MIN_SHORTENED: usize = 4;

/// Text fitted into a width: the lines to draw and their font size in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct FittedText {
    /// Lines, top to bottom.
    pub lines: Vec<String>,
    /// Font size in pixels.
    pub size_px: f32,
}

impl FittedText {
    /// Height of the lines in pixels.
    pub fn height(&self) -> f32 {
        self.lines.len() as f32 * self.size_px * crate::render::text::LINE_HEIGHT
    }
}

/// Lays `text` out within `width` px: on one line at `size_px` if it fits; else broken
/// at spaces onto up to `max_lines` balanced lines (a break after ':' or before '(' is
/// preferred); else the same at smaller sizes, down to [`MIN_TEXT_PX`]; else shortened
/// with "..." on one line at that size. `None` when not even that fits.
pub fn fit_text(
    text: &str,
    size_px: f32,
    width: f32,
    max_lines: usize,
    measure: &mut dyn FnMut(&str, f32) -> f32,
) -> Option<FittedText> {
    let mut size = size_px;
    loop {
        if let Some(lines) = wrap(text, size, width, max_lines, measure) {
            return Some(FittedText {
                lines,
                size_px: size,
            });
        }
        if size <= MIN_TEXT_PX {
            break;
        }
        size = (size * 0.92).max(MIN_TEXT_PX);
    }
    // Shorten, character by character, keeping at least a few characters (a lone "..."
    // says nothing).
    let chars: Vec<char> = text.chars().collect();
    for n in (MIN_SHORTENED.min(chars.len())..chars.len()).rev() {
        let head: String = chars[..n].iter().collect();
        let cut = format!("{}...", head.trim_end().trim_end_matches([',', ':', ';']));
        if measure(&cut, size) <= width {
            return Some(FittedText {
                lines: vec![cut],
                size_px: size,
            });
        }
    }
    None
}

/// `text` on at most `max_lines` lines no wider than `width` at `size` px, or `None`.
fn wrap(
    text: &str,
    size: f32,
    width: f32,
    max_lines: usize,
    measure: &mut dyn FnMut(&str, f32) -> f32,
) -> Option<Vec<String>> {
    if measure(text, size) <= width {
        return Some(vec![text.to_string()]);
    }
    if max_lines < 2 {
        return None;
    }
    // Balanced two-way split first (the common case: "name: details"), then recurse.
    let spaces: Vec<usize> = text.match_indices(' ').map(|(i, _)| i).collect();
    let mut best: Option<(f32, Vec<String>)> = None;
    for &i in &spaces {
        let (a, b) = (text[..i].trim_end(), text[i + 1..].trim_start());
        if a.is_empty() || b.is_empty() {
            continue;
        }
        let wa = measure(a, size);
        if wa > width {
            continue;
        }
        let Some(rest) = wrap(b, size, width, max_lines - 1, measure) else {
            continue;
        };
        let widest = rest.iter().map(|l| measure(l, size)).fold(wa, f32::max);
        // Breaks between phrases cost less than their width suggests: after "name:", before
        // "(...)", after a comma.
        let weight = if a.ends_with(':') {
            0.6
        } else if b.starts_with('(') {
            0.7
        } else if a.ends_with(',') {
            0.85
        } else {
            1.0
        };
        let score = widest * weight;
        if best.as_ref().is_none_or(|(s, _)| score < *s) {
            let mut lines = vec![a.to_string()];
            lines.extend(rest);
            best = Some((score, lines));
        }
    }
    best.map(|(_, l)| l)
}

/// Pushes fitted lines centred under `top_center` (pixels) as overlay labels.
fn push_lines(overlay: &mut Scene, t: &FittedText, top_center: Vec2, s: f32, color: Color) {
    let lh = t.size_px * crate::render::text::LINE_HEIGHT;
    for (k, line) in t.lines.iter().enumerate() {
        overlay.labels.push(
            Label::new(
                line.clone(),
                top_center + Vec2::Y * lh * k as f32,
                Space::Colony,
                t.size_px / s,
            )
            .anchored(Anchor::TopCenter)
            .colored(color),
        );
    }
}

/// A packed legend: rows of entry indices with their total widths.
struct LegendLayout {
    height: f32,
    line_height: f32,
    size_px: f32,
    widths: Vec<f32>,
    rows: Vec<(Vec<usize>, f32)>,
}

/// Narrowest panel, in pixels at scale 1, drawn with its scene's labels (tick labels).
pub const MIN_TICKED_PANEL_PX: f32 = 300.0;

impl Renderer {
    /// Upload a whole figure for a `width` x `height` target.
    pub fn prepare_figure(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        figure: &Figure,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        let (overlay, viewports) =
            figure.build(width, height, &mut |t, size| self.measure_text(t, size).x);
        let s = figure.px_scale_for(width, height);
        // A panel too small for its labels (tick labels need a margin of about 20 px) is
        // drawn without them rather than with labels running into each other.
        let scenes: Vec<std::borrow::Cow<'_, Scene>> = figure
            .panels
            .iter()
            .zip(&viewports)
            .map(|(p, vp)| {
                if p.scene.labels.is_empty() || vp.rect.width() >= p.labels_min_px * s {
                    std::borrow::Cow::Borrowed(&p.scene)
                } else {
                    let mut bare = p.scene.clone();
                    bare.labels.clear();
                    std::borrow::Cow::Owned(bare)
                }
            })
            .collect();
        let mut layers = Vec::with_capacity(figure.panels.len() + 1);
        layers.push(Layer {
            scene: &overlay,
            viewport: Viewport::full(width, height).with_px_scale(s),
        });
        for (scene, vp) in scenes.iter().zip(viewports) {
            layers.push(Layer {
                scene,
                viewport: vp,
            });
        }
        self.prepare_layers(device, queue, [width, height], &layers)
    }
}

impl Offscreen {
    /// Render a figure to a `width` x `height` image.
    pub fn render_figure(
        &mut self,
        figure: &Figure,
        width: u32,
        height: u32,
    ) -> Result<RgbaImage, RenderError> {
        self.start_render_figure(figure, width, height)?.wait()
    }

    /// [`Offscreen::render_figure`] without waiting for the readback (a page).
    pub fn start_render_figure(
        &mut self,
        figure: &Figure,
        width: u32,
        height: u32,
    ) -> Result<PendingImage, RenderError> {
        let (device, queue) = self.device_queue();
        self.renderer()
            .prepare_figure(&device, &queue, figure, width, height)?;
        self.draw_and_start_read(width, height)
    }
}

#[cfg(test)]
mod tests {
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
            .map(|(e, n)| Panel::new(format!("{e}: {n} sensors, 3/3 reached"), Scene::colony()))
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
        let left = Panel::new("training world `paper`: 1/1 reached", Scene::colony());
        let right = Panel::new("`reality-gap` world: 0/1 reached", Scene::colony());
        Figure::side_by_side(title, left, right)
            .with_legend(Figure::default_legend(&Style::default()))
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
                v.rect.min.x >= 0.0
                    && v.rect.max.x <= wf
                    && v.rect.min.y >= 0.0
                    && v.rect.max.y <= hf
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
            .map(|i| Panel::new(format!("env {i}"), Scene::colony()))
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
}
