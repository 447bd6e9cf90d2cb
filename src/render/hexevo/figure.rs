//! Multi-panel figures: a grid of scenes with panel titles, a figure title and a legend,
//! rendered into one image (Figure 6 = per-environment grid, Figure 7 = two panels).

use glam::Vec2;
use image::RgbaImage;

use crate::render::colony::ColonyScene;
use crate::render::offscreen::{Offscreen, PendingImage};
use crate::render::renderer::{Layer, Renderer};
use crate::render::scene::*;
use crate::render::theme::{self, time_color, Style};
use crate::render::RenderError;

use super::text_fit::{fit_text, FittedText, MIN_TEXT_PX};

/// One panel of a figure: a titled scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Its title.
    pub title: String,
    /// Its scene.
    pub scene: ColonyScene,
    /// Narrowest the panel may be drawn, in pixels at scale 1, with its scene's labels
    /// (0: always). Tick labels need a margin the panel only has when it is large enough;
    /// below this width they are left out rather than run into each other.
    pub labels_min_px: f32,
}

impl Panel {
    /// A panel of `scene` titled `title`.
    pub fn new(title: impl Into<String>, scene: ColonyScene) -> Panel {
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
            ink: theme::INK,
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

        let (panel_titles, th) = self.panel_titles(cell, s, measure);
        // Scene sizes; rows as tall as their tallest panel; the stack centred.
        let sizes = self.panel_sizes(cell, th);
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

    /// Panel titles: each fitted to its `cell`, then all drawn at the smallest size any
    /// needs, so the grid reads evenly; left out where the scene would lose half its cell.
    /// Returns the titles and the height of their band.
    fn panel_titles(
        &self,
        cell: Vec2,
        s: f32,
        measure: &mut dyn FnMut(&str, f32) -> f32,
    ) -> (Vec<Option<FittedText>>, f32) {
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
        (panel_titles, th)
    }

    /// Each panel's scene size in a `cell` under a title band `th` high: as large as its
    /// camera's aspect allows.
    fn panel_sizes(&self, cell: Vec2, th: f32) -> Vec<Vec2> {
        self.panels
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
            .collect()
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
                        radius: Width::Units(5.0 * s),
                        fill: col,
                        stroke: theme::INK,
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
                        overlay.shapes.push(Shape::Path(Path {
                            points: pts,
                            colors,
                            width: line_w,
                        }));
                    }
                }
                overlay.labels.push(
                    Label::new(
                        e.label.clone(),
                        Vec2::new(x + sw + gap, cy),
                        Space::Units,
                        l.size_px / s,
                        text,
                    )
                    .anchored(Anchor::CenterLeft),
                );
                x += sw + gap + tw + sep;
            }
        }
    }

    /// [`Figure::fitted_height`] with the text measured on the CPU with the renderer's own
    /// font and shaping ([`crate::render::text::TextMeasure`]): what the figures are saved at.
    pub fn fitted_height_for(&self, width: u32) -> u32 {
        let mut m = crate::render::text::TextMeasure::default();
        self.fitted_height(width, &mut |t, size| m.measure(t, size).x)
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

/// Pushes fitted lines centred under `top_center` (pixels) as overlay labels.
fn push_lines(overlay: &mut Scene, t: &FittedText, top_center: Vec2, s: f32, color: Color) {
    let lh = t.size_px * crate::render::text::LINE_HEIGHT;
    for (k, line) in t.lines.iter().enumerate() {
        overlay.labels.push(
            Label::new(
                line.clone(),
                top_center + Vec2::Y * lh * k as f32,
                Space::Units,
                t.size_px / s,
                color,
            )
            .anchored(Anchor::TopCenter),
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
        let scenes: Vec<std::borrow::Cow<'_, ColonyScene>> = figure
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
                scene: scene.as_ref(),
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
mod tests;
