use glam::DVec2;

use super::*;
use crate::experiment::ExperimentConfig;

fn world(blocks: Vec<[f64; 2]>) -> (ColonyParams, RobotParams, Environment) {
    let cfg = ExperimentConfig::shipped();
    (cfg.colony, cfg.robot, Environment::new("test", blocks))
}

#[test]
fn the_open_colony_is_the_straight_line() {
    let (c, r, env) = world(vec![]);
    let d = Difficulty::of(&env, &c, &r, 5, 1);
    let straight = (DVec2::from(r.start) - DVec2::from(c.goal)).length() - c.goal_radius;
    assert_eq!(d.straight, straight);
    let path = d.path.unwrap();
    assert!(
        path >= straight && path <= straight + 1e-9,
        "{path} vs {straight}"
    );
    assert_eq!(d.waypoints.len(), 2);
    // The passage is the colony between the top and bottom walls.
    let want = (300.0 - 2.0 * 450f64.sqrt()) / 2.0;
    assert!((d.clearance.unwrap() - want).abs() < 1e-9, "{d:?}");
    let j = d.jitter.unwrap();
    assert_eq!((j.min, j.max, j.no_path), (Some(path), Some(path), 0));
}

/// A wall of blocks across the colony at x = 150 with one gap: the footprint must go
/// through the gap, around the gap's corner (grown by r: a quarter circle of radius r
/// round the block's corner), and the length has a closed form.
#[test]
fn a_wall_with_one_gap_goes_through_the_gap() {
    // Blocks at x = 150 cover x in [135, 165], y in [0, 210]; the gap is y in [210, 300].
    let blocks: Vec<[f64; 2]> = (0..7).map(|i| [150.0, 15.0 + 30.0 * i as f64]).collect();
    let (c, r, env) = world(blocks);
    let geo = Geometry::new(&c, &r, &env);
    let placed = env.nominal_blocks(&c);
    let route = geo.shortest_path(&placed).expect("a path through the gap");
    // Exact: a tangent from the start to the circle of radius rr round the corner
    // (135, 210), its arc down to the bottom of that circle, 30 units along the grown
    // block's bottom side y = 210 + rr, the arc of the circle round (165, 210) and a
    // tangent towards the goal. Angles are atan2(y, x) with y pointing down.
    let rr = 450f64.sqrt();
    // The start and the goal as the configuration has them (on one line, y = 150).
    let s = DVec2::from(r.start);
    let g = DVec2::from(c.goal);
    assert_eq!(
        s.y, g.y,
        "the closed form below assumes start and goal level"
    );
    let (c1, c2) = (DVec2::new(135.0, 210.0), DVec2::new(165.0, 210.0));
    let tangent = |p: DVec2, c: DVec2| ((p - c).length_squared() - rr * rr).sqrt();
    let touch = |p: DVec2, c: DVec2| {
        let to = (p - c).y.atan2((p - c).x);
        (to, (rr / (p - c).length()).acos())
    };
    let tau = std::f64::consts::TAU;
    let down = std::f64::consts::FRAC_PI_2;
    let (to_s, off_s) = touch(s, c1);
    let a1 = (to_s - off_s - down).rem_euclid(tau);
    let (to_g, off_g) = touch(g, c2);
    let a2 = (down - to_g - off_g).rem_euclid(tau);
    assert!(a1 < 1.0 && a2 < 1.0, "{a1} {a2}");
    let (t1, t2) = (tangent(s, c1), tangent(g, c2));
    // The path to the goal point, less the goal radius (the last leg points at it).
    let exact = t1 + rr * a1 + 30.0 + rr * a2 + t2 - c.goal_radius;
    let bound = geo.resolution() * (a1 + a2) + 1e-9;
    assert!(
        route.length >= exact - 1e-9 && route.length <= exact + bound,
        "{} vs exact {exact} (+{bound})",
        route.length
    );
    assert!(
        route.points.iter().all(|p| geo.free(*p, &placed)),
        "{route:?}"
    );
    // It goes through the gap: some vertex below the wall's end.
    assert!(route.points.iter().any(|p| p.y > 210.0 + rr));
    // The clearance is the gap: from the wall's end (y = 210) to the bottom wall.
    let want = (90.0 - 2.0 * rr) / 2.0;
    let got = geo.clearance(&route, &placed);
    assert!((got - want).abs() < 0.05, "{got} vs {want}");
}

#[test]
fn a_closed_wall_has_no_path_and_a_gap_just_wide_enough_has_one() {
    let closed: Vec<[f64; 2]> = (0..10).map(|i| [150.0, 15.0 + 30.0 * i as f64]).collect();
    let (c, r, env) = world(closed.clone());
    let d = Difficulty::of(&env, &c, &r, 3, 7);
    assert_eq!((d.path, d.detour, d.clearance), (None, None, None));
    assert!(d.waypoints.is_empty());
    assert_eq!(d.jitter.unwrap().no_path, 3, "jitter of 10 keeps it shut");
    // A gap of 2r + 0.2 between two blocks (wider than 2 (r + delta)) lets it through;
    // 2r - 0.2 does not.
    let rr = 450f64.sqrt();
    for (gap, open) in [(2.0 * rr + 0.2, true), (2.0 * rr - 0.2, false)] {
        let mut blocks: Vec<[f64; 2]> = closed.clone();
        blocks.retain(|b| b[1] < 150.0);
        // Blocks above end at y = 150; one below starts at 150 + gap.
        let y0 = 150.0 + gap + 15.0;
        let mut y = y0;
        while y - 15.0 < 300.0 {
            blocks.push([150.0, y.min(285.0)]);
            y += 30.0;
        }
        let (c, r, env) = world(blocks);
        let d = Difficulty::of(&env, &c, &r, 0, 0);
        assert_eq!(d.path.is_some(), open, "gap {gap}: {d:?}");
        if open {
            assert!((d.clearance.unwrap() - 0.1).abs() < 0.01, "{d:?}");
        }
    }
}

#[test]
fn the_start_in_a_block_or_the_goal_circle() {
    let (c, r, env) = world(vec![[45.0, 150.0]]);
    let d = Difficulty::of(&env, &c, &r, 0, 0);
    assert_eq!(d.path, None);
    let (c, r, mut env) = world(vec![]);
    env.start = Some([270.0, 150.0]);
    let d = Difficulty::of(&env, &c, &r, 0, 0);
    assert_eq!((d.straight, d.path, d.detour), (0.0, Some(0.0), Some(1.0)));
}

#[test]
fn paths_are_free_and_results_repeat() {
    let cfg = ExperimentConfig::shipped();
    for name in [
        "central-mountain",
        "double-ridge",
        "random-two",
        "single-left-ridge",
    ] {
        let env = crate::experiment::load_environment(name, &cfg).unwrap();
        let a = Difficulty::of(&env, &cfg.colony, &cfg.robot, 6, 1000003);
        let b = Difficulty::of(&env, &cfg.colony, &cfg.robot, 6, 1000003);
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "{name}");
        let geo = Geometry::new(&cfg.colony, &cfg.robot, &env);
        let blocks = env.nominal_blocks(&cfg.colony);
        let path = a.path.expect(name);
        assert!(path >= a.straight, "{name}");
        // Every leg is free for the real footprint, densely sampled.
        for w in a.waypoints.windows(2) {
            let (p, q) = (DVec2::from(w[0]), DVec2::from(w[1]));
            for i in 0..=200 {
                let x = p + (q - p) * (i as f64 / 200.0);
                assert!(geo.free(x, &blocks), "{name}: {x} collides");
            }
        }
        let sum: f64 = a
            .waypoints
            .windows(2)
            .map(|w| (DVec2::from(w[1]) - DVec2::from(w[0])).length())
            .sum();
        assert!((sum - path).abs() < 1e-9, "{name}: {sum} vs {path}");
        let end = DVec2::from(*a.waypoints.last().unwrap());
        assert!((end - geo.goal()).length() <= 15.0 + 1e-9);
    }
}

#[test]
fn jitter_draws_are_the_fresh_trials_blocks() {
    let cfg = ExperimentConfig::shipped();
    let env = crate::experiment::load_environment("random-two", &cfg).unwrap();
    let d = Difficulty::of(&env, &cfg.colony, &cfg.robot, 4, 99);
    let world = cfg.world();
    let geo = Geometry::new(&cfg.colony, &cfg.robot, &env);
    let j = d.jitter.unwrap();
    for k in 0..4u64 {
        let mut blocks = Vec::new();
        crate::sim::trial::place_blocks(&world, &env, &TrialKey::fresh(99, k), true, &mut blocks);
        assert_eq!(
            j.lengths[k as usize],
            geo.shortest_path(&blocks).map(|r| r.length)
        );
    }
}

#[test]
fn the_first_seed_meets_the_rule_and_none_before_it_does() {
    let cfg = ExperimentConfig::shipped();
    let (c, r) = (&cfg.colony, &cfg.robot);
    let found = first_seed_with_detour(c, r, 8, None, 1, 200, 1.3, 0, 5).unwrap();
    assert!(found.difficulty.detour.unwrap() >= 1.3);
    assert_eq!(found.env.name, format!("random-{}", found.seed));
    for s in 1..found.seed {
        let e = Environment::generate("x", 8, c, r, Stream::new(s, Purpose::Environment)).unwrap();
        let d = Difficulty::of(&e, c, r, 0, 5);
        assert!(d.detour.unwrap() < 1.3, "seed {s}");
    }
    let e = first_seed_with_detour(c, r, 8, None, 1, 3, 50.0, 0, 5).unwrap_err();
    assert!(e.starts_with("no seed in 1..=3"), "{e}");
}
