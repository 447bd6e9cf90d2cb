//! The colours of the colony view, the figures and the studio's panels, in one place.
//!
//! Marks that mean different things get colours far apart: the gait palette keeps clear of
//! the sensor colours ([`Style::default`]'s tactile green, IR orange and UV purple), so a
//! path coloured by gait is never read as a sensor. The studio converts these to egui
//! colours; nothing else in the crate picks a colour: the colony scene's palette
//! ([`Style`], [`Floor`]), the figures' and plots' inks and the studio's panels all read
//! them here. The engine itself has no colours of its own: it draws what it is given.

use super::engine::color::Color;
use super::engine::geom::Width;
use crate::sim::sensor::SensorKind;

/// Floor, light grid and walls of the colony.
#[derive(Clone, Debug, PartialEq)]
pub struct Floor {
    /// Floor colour.
    pub color: Color,
    /// Grid spacing in colony units; 0 disables the grid.
    pub grid_spacing: f32,
    /// Grid line colour.
    pub grid_color: Color,
    /// Grid line width.
    pub grid_width: Width,
    /// Wall thickness in colony units, drawn outside the colony rectangle.
    pub wall_thickness: f32,
    /// Wall colour.
    pub wall_color: Color,
}

impl Default for Floor {
    fn default() -> Self {
        light_floor()
    }
}

/// Colours used for the fixed parts of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Block fill.
    pub block_fill: Color,
    /// Block outline.
    pub block_stroke: Color,
    /// Start area fill.
    pub start_fill: Color,
    /// Start area outline.
    pub start_stroke: Color,
    /// The IR light's glow.
    pub ir_glow: Color,
    /// The UV light's glow.
    pub uv_glow: Color,
    /// The IR light's dot.
    pub ir_light: Color,
    /// The UV light's (the goal's) dot.
    pub uv_light: Color,
    /// The goal circle's outline.
    pub goal_stroke: Color,
    /// Robot body fill.
    pub robot_fill: Color,
    /// Robot body outline.
    pub robot_stroke: Color,
    /// Tactile feelers.
    pub tactile: Color,
    /// IR sensors.
    pub ir_sensor: Color,
    /// UV sensors.
    pub uv_sensor: Color,
}

impl Default for Style {
    fn default() -> Self {
        light_style()
    }
}

impl Style {
    /// The colour of a sensor of `kind`.
    pub fn sensor_color(&self, kind: SensorKind) -> Color {
        match kind {
            SensorKind::Tactile => self.tactile,
            SensorKind::Ir => self.ir_sensor,
            SensorKind::Uv => self.uv_sensor,
        }
    }
}

/// Text and outlines on a light page (labels, titles, legend strokes).
pub const INK: Color = Color::hex(0x202124);

/// A figure panel's axis ticks and tick labels.
pub const AXIS: Color = Color::hex(0x555555);

/// A tactile feeler's colour is mixed halfway towards this while it touches something.
pub const FEELER_CONTACT: Color = Color::hex(0x00e040);

/// The light theme's scene style ([`Style::default`]).
pub fn light_style() -> Style {
    Style {
        block_fill: Color::hex(0x9a9a9a),
        block_stroke: Color::hex(0x5c5c5c),
        start_fill: Color::hex(0xcfe7d3).with_alpha(0.8),
        start_stroke: Color::hex(0x5b9a68),
        ir_glow: Color::hex(0xffc933).with_alpha(0.55),
        uv_glow: Color::hex(0x8a3ffc).with_alpha(0.35),
        ir_light: Color::hex(0xf2a900),
        uv_light: Color::hex(0x7b2cbf),
        goal_stroke: Color::hex(0x7b2cbf),
        robot_fill: Color::hex(0xc9d6e3),
        robot_stroke: Color::hex(0x2d3e50),
        tactile: Color::hex(0x2ca02c),
        ir_sensor: Color::hex(0xff7f0e),
        uv_sensor: Color::hex(0x9d4edd),
    }
}

/// The light theme's floor ([`Floor::default`]).
pub fn light_floor() -> Floor {
    Floor {
        color: Color::hex(0xf7f5f0),
        grid_spacing: 10.0,
        grid_color: Color::hex(0xe2ddd2),
        grid_width: Width::Px(1.0),
        wall_thickness: 4.0,
        wall_color: Color::hex(0x2f3136),
    }
}

/// Blue -> purple -> red colour ramp for "colour by time" (t in 0..=1).
pub fn time_color(t: f32) -> Color {
    const STOPS: [Color; 4] = [
        Color::hex(0x2166ac),
        Color::hex(0x6a51a3),
        Color::hex(0xc2378b),
        Color::hex(0xd7301f),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    STOPS[i].lerp(STOPS[i + 1], t - i as f32)
}

/// A qualitative palette (Tableau 10) for colouring paths by gait, run, etc.
pub fn category_color(i: usize) -> Color {
    const P: [u32; 10] = [
        0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22,
        0x17becf,
    ];
    Color::hex(P[i % P.len()])
}

/// The colour of gait `g` (0 straight, 1..7 left-k, 8..14 right-k, 15 reverse): sharper
/// turns are darker. Straight is a neutral near-black, left turns blue, right turns red,
/// reverse olive: none is a sensor's green, orange or purple.
pub fn gait_color(g: u8) -> Color {
    let k = |g: u8| (g as f32 - 1.0) / 6.0;
    match g {
        0 => Color::hex(0x262626),
        1..=7 => Color::hex(0x92c5de).lerp(Color::hex(0x08306b), k(g)),
        8..=14 => Color::hex(0xfc9fb5).lerp(Color::hex(0x99000d), k(g - 7)),
        _ => Color::hex(0x7a7a00),
    }
}

/// The colour around the colony (outside its walls): the figures' white page, or the
/// studio's dark surround. Sensor cones are covered with it where they pass the walls.
pub fn surround(dark: bool) -> Color {
    if dark {
        Color::hex(0x141619)
    } else {
        Color::WHITE
    }
}

/// Text drawn on the surround (an animation's caption): the figures' [`INK`] on the
/// light page, a light grey on the dark surround.
pub fn text(dark: bool) -> Color {
    if dark {
        Color::hex(0xd8dde3)
    } else {
        INK
    }
}

/// The floor, wall and grid colours of a theme.
pub fn floor_for(dark: bool, grid: f32) -> Floor {
    if dark {
        Floor {
            color: Color::hex(0x23262b),
            grid_spacing: grid,
            grid_color: Color::hex(0x2e3238),
            grid_width: Width::Px(1.0),
            wall_thickness: 4.0,
            wall_color: Color::hex(0x8c939d),
        }
    } else {
        Floor {
            grid_spacing: grid,
            ..Floor::default()
        }
    }
}

/// The scene style of a theme (blocks, start area, robot; sensors keep their colours).
pub fn style_for(dark: bool) -> Style {
    let mut s = Style::default();
    if dark {
        s.block_fill = Color::hex(0x6b7280);
        s.block_stroke = Color::hex(0xa3aab5);
        s.start_fill = Color::hex(0x2f5a3a).with_alpha(0.8);
        s.robot_fill = Color::hex(0x3b4a5c);
        s.robot_stroke = Color::hex(0xd8e1ea);
    }
    s
}

/// The population cloud's faint paths.
pub fn population(dark: bool) -> Color {
    if dark {
        Color::hex(0x9fb3c8).with_alpha(0.16)
    } else {
        Color::hex(0x40566b).with_alpha(0.14)
    }
}

/// Emphasis: the selected sensor in the view, the detecting sensors' numbers and the
/// fired rule's gait in the genome inspector.
pub fn highlight(dark: bool) -> Color {
    if dark {
        Color::hex(0xffd166)
    } else {
        Color::hex(0xb06d00)
    }
}

/// The selected sensor's mount marker (fill, stroke): filled with the theme's
/// [`highlight`], like the sensor's outline, so each theme has one highlight colour.
pub fn mount_mark(dark: bool) -> (Color, Color) {
    (highlight(dark), Color::hex(0x7a5900))
}

/// The world editor: the outline of the squares a block can cover once jittered (its
/// +/-10 jitter box).
pub fn edit_jitter(dark: bool) -> Color {
    if dark {
        Color::hex(0x9fb3c8).with_alpha(0.7)
    } else {
        Color::hex(0x40566b).with_alpha(0.6)
    }
}

/// The world editor's handles on the lights and the start area (fill, stroke).
pub fn edit_handle(dark: bool) -> (Color, Color) {
    if dark {
        (Color::hex(0xe8edf2), Color::hex(0x141619))
    } else {
        (Color::WHITE, Color::hex(0x202124))
    }
}

/// What fails the world editor's check: the item's outline in the view and the message in
/// the panel.
pub fn invalid(dark: bool) -> Color {
    if dark {
        Color::hex(0xff6b6b)
    } else {
        Color::hex(0xc62828)
    }
}

/// Fitness plot: best fitness.
pub const PLOT_BEST: Color = Color::hex(0x2e9e4f);
/// Fitness plot: mean fitness.
pub const PLOT_MEAN: Color = Color::hex(0x5b9bf0);
/// Fitness plot: lowest fitness.
pub const PLOT_MIN: Color = Color::hex(0xe06c5a);
/// Fitness plot: individuals with a success (scaled).
pub const PLOT_SUCCESS: Color = Color::hex(0xc99a1e);

/// Fitness plot: the line at the shown design's generation.
pub const PLOT_SHOWN: Color = Color::hex(0xa0a0a0);

/// The paper figures' curve plots (plotters, sRGB bytes): the grid's light lines.
pub const CURVES_GRID_RGB: [u8; 3] = [235, 235, 235];
/// The curve plots' best-fitness line.
pub const CURVES_BEST_RGB: [u8; 3] = [200, 40, 40];
/// The curve plots' mean-fitness line.
pub const CURVES_MEAN_RGB: [u8; 3] = [40, 90, 200];

/// A sweep's comparison figure (`figures/cells.png`): one colour per cell, in the cells'
/// order, cycled past eight (Okabe-Ito: distinguishable with colour blindness; its yellow
/// darkened to read on white).
pub const SWEEP_CELLS_RGB: [[u8; 3]; 8] = [
    [0, 114, 178],
    [213, 94, 0],
    [0, 158, 115],
    [204, 121, 167],
    [230, 159, 0],
    [86, 180, 233],
    [0, 0, 0],
    [170, 150, 20],
];

/// The study plots' colour per world setting (Okabe-Ito blue, sky blue, vermillion,
/// orange: distinguishable with colour blindness).
pub const STUDY_WORLDS_RGB: [[u8; 3]; 4] =
    [[0, 114, 178], [86, 180, 233], [213, 94, 0], [230, 159, 0]];

/// The study's specialisation heatmap: white at 0, this at 1 (a success rate's cell).
pub fn study_heat_rgb(t: f64) -> [u8; 3] {
    [
        (255.0 - 247.0 * t) as u8,
        (255.0 - 207.0 * t) as u8,
        (255.0 - 148.0 * t) as u8,
    ]
}

/// A history chart's heat (a share 0..1 of the population): the page colour at 0, deep blue
/// (light theme) or bright cyan-blue (dark) at 1, so an empty cell is the page itself.
pub fn history_heat_rgb(t: f64, dark: bool) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let (from, to) = if dark {
        ([20.0, 22.0, 25.0], [120.0, 200.0, 255.0])
    } else {
        ([255.0, 255.0, 255.0], [8.0, 48.0, 107.0])
    };
    std::array::from_fn(|i| (from[i] + (to[i] - from[i]) * t).round() as u8)
}

/// A history chart's grid lines.
pub fn history_grid_rgb(dark: bool) -> [u8; 3] {
    if dark {
        [52, 56, 62]
    } else {
        CURVES_GRID_RGB
    }
}

/// The generation view: the first parent (bits before each crossover cut).
pub const PARENT_A: Color = Color::hex(0x3b82f6);
/// The generation view: the second parent (bits from each cut on).
pub const PARENT_B: Color = Color::hex(0xf59e0b);
/// The generation view: the elite carried over unchanged.
pub const ELITE: Color = Color::hex(0x22c55e);
/// The generation view: a bit mutation flipped.
pub const MUTATED: Color = Color::hex(0xef4444);

/// Chromosome bits in the genome inspector: enable, angle, range and gait fields.
pub const BITS_ENABLE: Color = Color::hex(0x4cc96a);
/// Angle fields.
pub const BITS_ANGLE: Color = Color::hex(0x5b9bf0);
/// Range fields.
pub const BITS_RANGE: Color = Color::hex(0xc07bf0);
/// Gait fields.
pub const BITS_GAIT: Color = Color::hex(0xe8b93c);

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(a: Color, b: Color) -> f32 {
        let d = |x: f32, y: f32| (x - y) * 255.0;
        (d(a.r, b.r).powi(2) + d(a.g, b.g).powi(2) + d(a.b, b.b).powi(2)).sqrt()
    }

    /// Every gait colour is far from every sensor colour, and the four gait groups are far
    /// from each other (the issue: "straight" reused the tactile green).
    #[test]
    fn gait_palette_keeps_clear_of_the_sensor_colours() {
        let s = Style::default();
        for g in 0..16u8 {
            for (name, c) in [
                ("tactile", s.tactile),
                ("ir", s.ir_sensor),
                ("uv", s.uv_sensor),
            ] {
                let d = dist(gait_color(g), c);
                assert!(d > 90.0, "gait {g} is {d:.0} from the {name} sensor colour");
            }
        }
        let groups = [gait_color(0), gait_color(4), gait_color(11), gait_color(15)];
        for i in 0..groups.len() {
            for j in i + 1..groups.len() {
                let d = dist(groups[i], groups[j]);
                assert!(d > 90.0, "gait groups {i} and {j} are {d:.0} apart");
            }
        }
    }
}
