//! A [`ColonyScene`] drawn as the engine's primitives, in layer order: background, floor
//! and grid, start area, the lights' glows and the goal circle, blocks, the lights, walls,
//! paths, robots (each one's sensors under its body), extra shapes, labels.

use glam::Vec2;

use super::{drawn_block, ColonyScene, DrawnPose, LightKind, Robot, RobotStyle, SensorShape};
use crate::render::engine::emit::{Draw, Painter};
use crate::render::engine::scene::{Camera, Color, Shape, Width};
use crate::render::theme;

impl Draw for ColonyScene {
    fn camera(&self) -> Camera {
        self.camera
    }

    fn draw(&self, p: &mut Painter<'_>) {
        if let Some(bg) = self.background {
            p.fill_viewport(bg);
        }
        self.draw_floor(p);
        self.draw_lights_and_blocks(p);
        self.draw_walls(p);
        for path in &self.paths {
            p.path(path);
        }
        for r in &self.robots {
            draw_robot(p, &self.style, r);
        }
        for s in &self.shapes {
            p.shape(s);
        }
        for l in &self.labels {
            p.label(l);
        }
    }
}

impl ColonyScene {
    /// The floor, its grid and the start area.
    fn draw_floor(&self, p: &mut Painter<'_>) {
        if let Some(floor) = &self.floor {
            p.shape(&Shape::Fill {
                rect: self.colony,
                color: floor.color,
            });
            p.shape(&Shape::Grid {
                rect: self.colony,
                spacing: floor.grid_spacing,
                color: floor.grid_color,
                width: floor.grid_width,
            });
        }
        if let Some(sa) = self.start_area {
            p.shape(&Shape::Rect {
                rect: sa,
                fill: self.style.start_fill,
                stroke: self.style.start_stroke,
                stroke_width: Width::Px(1.0),
            });
        }
    }

    /// The glows (clipped to the floor when there is one), the goal circles, the blocks and
    /// the lights' dots above them.
    fn draw_lights_and_blocks(&self, p: &mut Painter<'_>) {
        let st = &self.style;
        let clip = self.floor.as_ref().map(|_| self.colony);
        for l in &self.lights {
            let color = match l.kind {
                LightKind::Ir => st.ir_glow,
                LightKind::Uv => st.uv_glow,
            };
            p.shape(&Shape::Glow {
                center: l.pos,
                radius: l.glow_radius,
                color,
                clip,
            });
        }
        for l in &self.lights {
            if let Some(r) = l.goal_radius {
                p.shape(&Shape::Circle {
                    center: l.pos,
                    radius: Width::Units(r),
                    fill: st.goal_stroke.with_alpha(0.08),
                    stroke: st.goal_stroke,
                    stroke_width: Width::Px(1.5),
                });
            }
        }
        for b in &self.blocks {
            let (center, side) = drawn_block(b);
            p.shape(&Shape::OrientedRect {
                center,
                half: Vec2::splat(side * 0.5),
                rot: Vec2::X,
                corner: Width::Px(1.0),
                fill: st.block_fill,
                stroke: st.block_stroke,
                stroke_width: Width::Px(1.0),
            });
        }
        for l in &self.lights {
            let fill = match l.kind {
                LightKind::Ir => st.ir_light,
                LightKind::Uv => st.uv_light,
            };
            p.shape(&Shape::Circle {
                center: l.pos,
                radius: Width::AtLeast {
                    units: 3.0,
                    px: 3.0,
                },
                fill,
                stroke: theme::INK,
                stroke_width: Width::Px(1.0),
            });
        }
    }

    /// The walls as a frame around the colony (four bars, so no big empty quad), above the
    /// glows and blocks.
    fn draw_walls(&self, p: &mut Painter<'_>) {
        let Some(floor) = &self.floor else {
            return;
        };
        if floor.wall_thickness <= 0.0 {
            return;
        }
        for rect in self
            .colony
            .frame_to(self.colony.expand(floor.wall_thickness))
        {
            p.shape(&Shape::Fill {
                rect,
                color: floor.wall_color,
            });
        }
    }
}

/// One robot: its sensors under its body, the body, and the heading mark (a line from the
/// centre to the front edge and a dot there).
fn draw_robot(p: &mut Painter<'_>, st: &theme::Style, r: &Robot) {
    let a = r.alpha.clamp(0.0, 1.0);
    let pose = DrawnPose::of(&r.pose);
    let heading = pose.heading_deg.to_radians();
    for sensor in &r.sensors {
        let base = st.sensor_color(sensor.kind);
        match sensor.shape {
            SensorShape::Cone {
                mount,
                angle_deg,
                range,
                spread_deg,
            } => {
                let ang = heading + angle_deg.to_radians();
                let (fill_a, stroke_a, sw) = if sensor.detecting {
                    (0.30, 1.0, 1.6)
                } else {
                    (0.09, 0.55, 1.0)
                };
                p.shape(&Shape::Wedge {
                    apex: pose.to_world(mount),
                    axis: Vec2::new(ang.cos(), ang.sin()),
                    radius: range,
                    half_angle: (spread_deg * 0.5).to_radians(),
                    fill: base.fade(fill_a * a),
                    stroke: base.fade(stroke_a * a),
                    stroke_width: Width::Px(sw),
                });
            }
            SensorShape::Feeler { start, end } => {
                let (col, w) = if sensor.detecting {
                    (base.lerp(theme::FEELER_CONTACT, 0.5), 3.0)
                } else {
                    (base.fade(0.8), 2.0)
                };
                let tip = pose.to_world(end);
                p.shape(&Shape::Line {
                    a: pose.to_world(start),
                    b: tip,
                    color: col.fade(a),
                    width: Width::Px(w),
                });
                if sensor.detecting {
                    p.shape(&Shape::Circle {
                        center: tip,
                        radius: Width::Px(3.0),
                        fill: col.fade(a),
                        stroke: Color::TRANSPARENT,
                        stroke_width: Width::Px(0.0),
                    });
                }
            }
        }
    }
    let fill = match r.style {
        RobotStyle::Solid => r.color.unwrap_or(st.robot_fill).fade(a),
        RobotStyle::Outline => Color::TRANSPARENT,
    };
    let stroke = st.robot_stroke.fade(a);
    p.shape(&Shape::OrientedRect {
        center: pose.pos,
        half: Vec2::splat(r.size * 0.5),
        rot: Vec2::new(heading.cos(), heading.sin()),
        corner: Width::Units(2.0),
        fill,
        stroke,
        stroke_width: Width::Px(1.5),
    });
    let front = pose.to_world(Vec2::new(r.size * 0.5, 0.0));
    p.shape(&Shape::Line {
        a: pose.pos,
        b: front,
        color: stroke,
        width: Width::Px(2.0),
    });
    p.shape(&Shape::Circle {
        center: front,
        radius: Width::AtLeast {
            units: r.size * 0.08,
            px: 2.0,
        },
        fill: stroke,
        stroke: Color::TRANSPARENT,
        stroke_width: Width::Px(0.0),
    });
}

#[cfg(test)]
mod tests {
    use glam::{DVec2, Vec2};

    use super::super::{shipped_world, DrawnPose, Robot, Sensor};
    use crate::render::engine::frame::{FrameBuilder, Pipe};
    use crate::render::engine::instance::ShapeKind;
    use crate::render::engine::scene::{Camera, Color, Path, Viewport, Width};
    use crate::render::hexevo::colony::ColonyScene;
    use crate::sim::{Block, Pose, SensorKind};

    fn bare_scene() -> ColonyScene {
        let mut s = ColonyScene::colony();
        s.background = None;
        s.floor = None;
        s.start_area = None;
        s.camera = Camera::fit(s.colony);
        s
    }

    #[test]
    fn cone_instance_has_range_and_spread() {
        let mut s = bare_scene();
        let robot =
            Robot::new(Pose::new(150.0, 150.0, 90.0), 30.0).with_sensors(vec![Sensor::cone(
                SensorKind::Ir,
                Vec2::new(15.0, 0.0),
                30.0,
                100.0,
                40.0,
                true,
            )]);
        s.robots.push(robot);
        let v = Viewport::full(600, 600); // 2 px per unit
        let mut f = FrameBuilder::default();
        f.add_scene(&s, &v);
        let cones: Vec<_> = f
            .shapes
            .iter()
            .filter(|i| i.kind == ShapeKind::Cone.id())
            .collect();
        assert_eq!(cones.len(), 1);
        let c = cones[0];
        // Apex: 15 units ahead of (150,150) at heading 90 -> (150,165) -> px (300,330).
        assert!((Vec2::from(c.a) - Vec2::new(300.0, 330.0)).length() < 1e-3);
        // Axis at heading + 30 = 120 degrees.
        let axis = Vec2::new(c.params[0], c.params[1]);
        let want = Vec2::new(120f32.to_radians().cos(), 120f32.to_radians().sin());
        assert!((axis - want).length() < 1e-5);
        assert!((c.params[2] - 200.0).abs() < 1e-3, "range in px");
        assert!(
            (c.params[3] - 20f32.to_radians()).abs() < 1e-6,
            "half spread"
        );
        // The robot body is a rotated rect after the sensor.
        let body = f
            .shapes
            .iter()
            .find(|i| i.kind == ShapeKind::Rect.id())
            .unwrap();
        assert_eq!(body.b, [30.0, 30.0]);
    }

    #[test]
    fn feeler_segment_endpoints() {
        let length = shipped_world().sensors.tactile_length as f32;
        let s = Sensor::feeler(Vec2::new(15.0, -10.0), -45.0, length, false);
        match s.shape {
            super::SensorShape::Feeler { start, end } => {
                assert_eq!(start, Vec2::new(15.0, -10.0));
                assert!(((end - start).length() - 25.0).abs() < 1e-4);
                assert!(end.y < start.y, "negative angle turns left (-y)");
            }
            _ => panic!(),
        }
    }

    #[test]
    fn pose_frame_heading_clockwise() {
        let p = DrawnPose::of(&Pose::new(100.0, 100.0, 90.0));
        // Heading 90 points down the screen (+y); robot's right (+y local) is then -x.
        let f = p.to_world(Vec2::new(10.0, 0.0));
        assert!((f - Vec2::new(100.0, 110.0)).length() < 1e-4);
        let r = p.to_world(Vec2::new(0.0, 10.0));
        assert!((r - Vec2::new(90.0, 100.0)).length() < 1e-4);
    }

    #[test]
    fn full_scene_orders_layers() {
        let mut s = ColonyScene::colony();
        s.blocks.push(Block::new(DVec2::new(100.0, 100.0), 30.0));
        s.paths.push(Path::new(
            vec![Vec2::ZERO, Vec2::ONE, Vec2::new(2.0, 0.0)],
            Color::BLACK,
            Width::Px(1.0),
        ));
        s.robots.push(Robot::new(Pose::new(0.0, 0.0, 0.0), 30.0));
        let mut f = FrameBuilder::default();
        f.add_scene(&s, &Viewport::full(512, 512));
        let pipes: Vec<Pipe> = f.cmds.iter().map(|c| c.pipe).collect();
        let seg = pipes.iter().position(|p| *p == Pipe::Segments).unwrap();
        assert!(pipes[..seg].iter().all(|p| matches!(p, Pipe::Shape(_))));
        assert!(pipes[seg + 1..].iter().all(|p| matches!(p, Pipe::Shape(_))));
        assert!(!pipes[seg + 1..].is_empty(), "robot drawn after paths");
        // 29 + 29 interior grid lines.
        let grid = f
            .shapes
            .iter()
            .filter(|i| i.kind == ShapeKind::Segment.id() && i.params[1] == 0.0)
            .count();
        assert_eq!(grid, 58);
    }
}
