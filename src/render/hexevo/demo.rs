//! Fixed demo scenes: used by the golden-image tests, the benchmark, and handy for a
//! `render-demo` style CLI command.

use glam::{DVec2, Vec2};

use crate::render::colony::{shipped_world, time_path, ColonyScene, Light, Robot, Sensor};
use crate::render::figure::{Figure, Panel};
use crate::render::scene::*;
use crate::render::theme;
use crate::sim::{Block, Pose, SensorKind};

/// A deterministic wiggly trajectory from the start area towards `goal`.
pub fn demo_trajectory(n: usize, start: Vec2, goal: Vec2, phase: f32) -> Vec<Vec2> {
    let n = n.max(2);
    (0..n)
        .map(|i| {
            let t = i as f32 / (n - 1) as f32;
            let base = start.lerp(goal, t);
            let dir = (goal - start).normalize_or_zero();
            let normal = Vec2::new(-dir.y, dir.x);
            let wiggle = (t * 9.0 + phase).sin() * 22.0 * (t * std::f32::consts::PI).sin()
                + (t * 31.0 + phase * 2.0).sin() * 3.0;
            base + normal * wiggle
        })
        .collect()
}

/// The simulation's pose at `p` facing `heading_deg`, the heading kept as given (not wrapped
/// into `[0, 360)` as [`Pose::new`] does): the drawn corners come from this exact angle, as
/// they did before the scene used sim's pose, so the pictures stay the same to the pixel.
fn pose(p: Vec2, heading_deg: f32) -> Pose {
    Pose {
        pos: DVec2::new(p.x as f64, p.y as f64),
        heading: heading_deg as f64,
    }
}

/// 8 blocks, an IR light, the UV goal, a path coloured by time, time-lapse ghosts and a
/// robot with one tactile feeler (detecting) and two light-sensor cones (IR detecting, UV not).
pub fn demo_scene() -> ColonyScene {
    let world = shipped_world();
    let side = world.colony.block_size;
    let feeler = world.sensors.tactile_length as f32;
    let size = world.robot.base_size as f32;
    let mut s = ColonyScene::colony();
    for (x, y) in [
        (95.0, 60.0),
        (120.0, 230.0),
        (150.0, 120.0),
        (185.0, 195.0),
        (215.0, 70.0),
        (245.0, 145.0),
        (75.0, 200.0),
        (260.0, 250.0),
    ] {
        s.blocks.push(Block::new(DVec2::new(x, y), side));
    }
    s.lights.push(Light::ir(200.0, 260.0));
    s.lights
        .push(Light::uv_goal(265.0, 40.0, world.colony.goal_radius as f32));
    let pts = demo_trajectory(120, Vec2::new(40.0, 150.0), Vec2::new(200.0, 110.0), 0.3);
    for (i, k) in [20usize, 50, 80].iter().enumerate() {
        let p = pts[*k];
        let q = pts[k + 1];
        let h = (q - p).to_angle().to_degrees();
        s.robots
            .push(Robot::ghost(pose(p, h), size, 0.25 + 0.15 * i as f32));
    }
    s.paths.push(time_path(pts.clone(), Width::Px(2.0)));
    let end = *pts.last().unwrap();
    let prev = pts[pts.len() - 2];
    let heading = (end - prev).to_angle().to_degrees();
    s.robots
        .push(Robot::new(pose(end, heading), size).with_sensors(vec![
            Sensor::feeler(Vec2::new(15.0, 8.0), 35.0, feeler, true),
            Sensor::cone(
                SensorKind::Ir,
                Vec2::new(15.0, -8.0),
                -20.0,
                70.0,
                50.0,
                true,
            ),
            Sensor::cone(
                SensorKind::Uv,
                Vec2::new(15.0, 0.0),
                -60.0,
                90.0,
                30.0,
                false,
            ),
        ]));
    s.labels.push(
        Label::new(
            "IR",
            Vec2::new(200.0, 272.0),
            Space::Units,
            12.0,
            theme::INK,
        )
        .anchored(Anchor::TopCenter),
    );
    s.labels.push(
        Label::new(
            "goal",
            Vec2::new(265.0, 58.0),
            Space::Units,
            12.0,
            theme::INK,
        )
        .anchored(Anchor::TopCenter),
    );
    s
}

/// `n_paths` paths of `points` points each, coloured by time: a stress frame.
pub fn stress_scene(n_paths: usize, points: usize) -> ColonyScene {
    let mut s = demo_scene();
    s.paths.clear();
    s.robots.truncate(0);
    for i in 0..n_paths {
        let a = i as f32 * 0.618_034 * std::f32::consts::TAU;
        let goal = Vec2::new(150.0, 150.0) + Vec2::new(a.cos(), a.sin()) * 120.0;
        let pts = demo_trajectory(points, Vec2::new(40.0, 150.0), goal, i as f32 * 0.37);
        let mut p = time_path(pts, Width::Px(1.0));
        for c in &mut p.colors {
            c.a = 0.6;
        }
        s.paths.push(p);
    }
    s
}

/// Two panels side by side with a title, panel titles and a legend.
pub fn demo_figure() -> Figure {
    let left = demo_scene();
    let mut right = demo_scene();
    right.blocks.truncate(4);
    right.paths = vec![time_path(
        demo_trajectory(150, Vec2::new(40.0, 150.0), Vec2::new(265.0, 40.0), 1.7),
        Width::Px(2.0),
    )];
    right.robots.clear();
    right.robots.push(
        Robot::new(
            pose(Vec2::new(250.0, 55.0), -45.0),
            shipped_world().robot.base_size as f32,
        )
        .with_sensors(vec![
            Sensor::feeler(
                Vec2::new(15.0, -8.0),
                -30.0,
                shipped_world().sensors.tactile_length as f32,
                false,
            ),
            Sensor::cone(SensorKind::Uv, Vec2::new(15.0, 0.0), 0.0, 80.0, 40.0, true),
        ]),
    );
    let style = left.style.clone();
    Figure::side_by_side(
        "Best controllers, two environments",
        Panel::new("environment A", left),
        Panel::new("environment B", right),
    )
    .with_legend(Figure::default_legend(&style))
}
