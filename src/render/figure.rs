//! Multi-panel figures: a grid of scenes with panel titles, a figure title and a legend,
//! rendered into one image (Figure 6 = per-environment grid, Figure 7 = two panels).

use glam::Vec2;
use image::RgbaImage;

use super::offscreen::Offscreen;
use super::renderer::{Layer, Renderer};
use super::scene::*;
use super::RenderError;

#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    pub title: String,
    pub scene: Scene,
}

impl Panel {
    pub fn new(title: impl Into<String>, scene: Scene) -> Panel {
        Panel {
            title: title.into(),
            scene,
        }
    }
}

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

#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    pub swatch: Swatch,
    pub label: String,
}

impl LegendEntry {
    pub fn new(swatch: Swatch, label: impl Into<String>) -> LegendEntry {
        LegendEntry {
            swatch,
            label: label.into(),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub title: Option<String>,
    pub panels: Vec<Panel>,
    /// Grid columns; 0 = automatic (ceil(sqrt(n))).
    pub columns: usize,
    pub legend: Vec<LegendEntry>,
    pub background: Color,
    /// Scale for font sizes and line widths; `None` = `max(1, min(w, h) / 700)`.
    pub px_scale: Option<f32>,
}

impl Figure {
    pub fn new(title: Option<String>, panels: Vec<Panel>, columns: usize) -> Figure {
        Figure {
            title,
            panels,
            columns,
            legend: Vec::new(),
            background: Color::WHITE,
            px_scale: None,
        }
    }
    /// Two panels side by side (Figure 7).
    pub fn side_by_side(title: impl Into<String>, left: Panel, right: Panel) -> Figure {
        Figure::new(Some(title.into()), vec![left, right], 2)
    }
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

    pub fn px_scale_for(&self, width: u32, height: u32) -> f32 {
        self.px_scale
            .unwrap_or_else(|| (width.min(height) as f32 / 700.0).max(1.0))
    }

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
    pub fn build(
        &self,
        width: u32,
        height: u32,
        measure: &mut dyn FnMut(&str, f32) -> f32,
    ) -> (Scene, Vec<Viewport>) {
        let s = self.px_scale_for(width, height);
        let (w, h) = (width as f32, height as f32);
        let mut overlay = Scene::blank(Rect::new(0.0, 0.0, w, h));
        overlay.background = Some(self.background);
        let text = Color::hex(0x202124);

        let m = 10.0 * s;
        let mut top = m;
        if let Some(t) = &self.title {
            overlay.labels.push(
                Label::new(t.clone(), Vec2::new(w * 0.5, top), Space::Colony, 18.0)
                    .anchored(Anchor::TopCenter)
                    .colored(text),
            );
            top += 28.0 * s;
        }
        let mut bottom = h - m;
        if !self.legend.is_empty() {
            let lh = 22.0 * s;
            let fs = 12.0;
            let sw = 18.0 * s;
            let gap = 6.0 * s;
            let sep = 16.0 * s;
            let widths: Vec<f32> = self
                .legend
                .iter()
                .map(|e| measure(&e.label, fs * s))
                .collect();
            // Pack entries into centred rows that fit the width.
            let avail = w - 2.0 * m;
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
            let n_rows = rows.len();
            for (r, (items, total)) in rows.iter().enumerate() {
                let mut x = ((w - total) * 0.5).max(m);
                let cy = bottom - lh * (n_rows - r) as f32 + lh * 0.5;
                for &i in items {
                    let (e, tw) = (&self.legend[i], widths[i]);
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
                            stroke: Color::hex(0x202124),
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
                            fs,
                        )
                        .anchored(Anchor::CenterLeft)
                        .colored(text),
                    );
                    x += sw + gap + tw + sep;
                }
            }
            bottom -= lh * (n_rows - 1) as f32;
            bottom -= lh + 4.0 * s;
        }

        let (cols, rows) = self.grid_shape();
        let gap = 12.0 * s;
        let grid_w = (w - 2.0 * m - gap * (cols - 1) as f32).max(1.0);
        let grid_h = (bottom - top - gap * (rows - 1) as f32).max(1.0);
        let cell = Vec2::new(grid_w / cols as f32, grid_h / rows as f32);
        let title_h = 20.0 * s;
        let mut viewports = Vec::with_capacity(self.panels.len());
        for (i, p) in self.panels.iter().enumerate() {
            let (cx, cy) = ((i % cols) as f32, (i / cols) as f32);
            let x0 = m + cx * (cell.x + gap);
            let y0 = top + cy * (cell.y + gap);
            let has_title = !p.title.is_empty();
            let th = if has_title { title_h } else { 0.0 };
            // Fit the scene's aspect ratio below the title; centre title + scene in the cell.
            let (aw, ah) = (cell.x, (cell.y - th).max(1.0));
            let view = p.scene.camera.view;
            let aspect = view.width() / view.height().max(1e-6);
            let (vw, vh) = if aw / ah > aspect {
                (ah * aspect, ah)
            } else {
                (aw, aw / aspect)
            };
            let cx = x0 + cell.x * 0.5;
            let group_top = y0 + (cell.y - th - vh) * 0.5;
            if has_title {
                overlay.labels.push(
                    Label::new(
                        p.title.clone(),
                        Vec2::new(cx, group_top + 2.0 * s),
                        Space::Colony,
                        13.0,
                    )
                    .anchored(Anchor::TopCenter)
                    .colored(text),
                );
            }
            let rect = Rect::new(
                (cx - vw * 0.5).round(),
                (group_top + th).round(),
                (cx + vw * 0.5).round(),
                (group_top + th + vh).round(),
            );
            viewports.push(Viewport::sub(rect, [width, height], s));
        }
        (overlay, viewports)
    }
}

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
        let mut layers = Vec::with_capacity(figure.panels.len() + 1);
        layers.push(Layer {
            scene: &overlay,
            viewport: Viewport::full(width, height).with_px_scale(s),
        });
        for (p, vp) in figure.panels.iter().zip(viewports) {
            layers.push(Layer {
                scene: &p.scene,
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
        let (device, queue) = self.device_queue();
        self.renderer()
            .prepare_figure(&device, &queue, figure, width, height)?;
        self.draw_and_read(width, height)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
