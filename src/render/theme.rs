//! The colours of the colony view, the figures and the studio's panels, in one place.
//!
//! Marks that mean different things get colours far apart: the gait palette keeps clear of
//! the sensor colours ([`Style::default`]'s tactile green, IR orange and UV purple), so a
//! path coloured by gait is never read as a sensor. The studio converts these to egui
//! colours; nothing else in the crate picks a colour for these marks.

use super::scene::{Color, Floor, Style, Width};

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

/// Text drawn on the surround (an animation's caption): the figures' near-black on the
/// light page, a light grey on the dark surround.
pub fn text(dark: bool) -> Color {
    if dark {
        Color::hex(0xd8dde3)
    } else {
        Color::hex(0x202124)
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

/// The selected sensor's mount marker (fill, stroke).
pub const MOUNT_MARK: (Color, Color) = (Color::hex(0xffd166), Color::hex(0x7a5900));

/// Fitness plot: best fitness.
pub const PLOT_BEST: Color = Color::hex(0x2e9e4f);
/// Fitness plot: mean fitness.
pub const PLOT_MEAN: Color = Color::hex(0x5b9bf0);
/// Fitness plot: lowest fitness.
pub const PLOT_MIN: Color = Color::hex(0xe06c5a);
/// Fitness plot: individuals with a success (scaled).
pub const PLOT_SUCCESS: Color = Color::hex(0xc99a1e);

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
