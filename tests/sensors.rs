//! Sensor geometry as table tests (docs/model.md, "Sensors"): feelers against blocks and walls, light
//! cones at their range and spread edges, for each mount and heading.

use glam::DVec2;
use hexevo::experiment::ExperimentConfig;
use hexevo::ga::Chromosome;
use hexevo::sim::rng::{Purpose, Stream};
use hexevo::sim::sensor::{Rig, SensorGene};
use hexevo::sim::{Block, Design, Pose, SensorKind, World};

fn world() -> (ExperimentConfig, World) {
    let cfg = ExperimentConfig::shipped();
    let w = cfg.world();
    (cfg, w)
}

/// A design with only `slot` on, at `angle`, with light range gene `range`.
fn single(slot: usize, angle: u16, range: u8, gait: u8) -> Design {
    let mut d = Chromosome::default().decode();
    d.sensors[slot] = SensorGene {
        enabled: true,
        angle_deg: angle,
        range_code: range,
        gait,
    };
    d.default_gait = 0;
    d
}

fn reads(
    w: &World,
    cfg: &ExperimentConfig,
    d: &Design,
    pose: Pose,
    blocks: &[Block],
) -> [bool; 12] {
    let profile = cfg.noise_profile("paper").unwrap().clone();
    let rig = Rig::new(d, w, &profile, Stream::new(0, Purpose::SensorCalibration));
    rig.sense_all(
        pose.pos,
        pose.forward(),
        w,
        blocks,
        Stream::new(0, Purpose::SensorNoise),
    )
    .0
}

fn block(x: f64, y: f64) -> Block {
    Block::new(DVec2::new(x, y), 30.0)
}

#[test]
fn tactile_feelers_touch_blocks_at_their_tip() {
    let (cfg, w) = world();
    // (slot, heading, feeler angle, block centre, detects). Robot at (100, 100).
    // Slot 0 (front-left corner (15,-15)) at heading 0 sits at (115, 85); a feeler at angle 0
    // reaches (140, 85), so a block whose left edge is at x = 140 is just touched.
    type Row = (usize, f64, u16, (f64, f64), bool);
    let table: &[Row] = &[
        (0, 0.0, 0, (155.0, 85.0), true),
        (0, 0.0, 0, (155.01, 85.0), false),
        (0, 0.0, 0, (155.0, 85.0 - 15.0), true), // touches the block's bottom-left corner
        (0, 0.0, 0, (155.0, 85.0 - 15.01), false), // passes just below it
        (1, 0.0, 0, (155.0, 115.0), true),       // front-right corner (115, 115)
        (1, 0.0, 90, (115.0, 155.0), true),      // pointing right (= +y at heading 0)
        (1, 0.0, 90, (115.0, 155.01), false),
        (2, 0.0, 180, (45.0, 115.0), true), // back-right corner (85, 115), pointing back
        (2, 0.0, 180, (44.99, 115.0), false),
        (3, 0.0, 270, (85.0, 45.0), true), // back-left corner (85, 85), pointing left
        (3, 0.0, 270, (85.0, 44.99), false),
        // Heading 90 (facing +y): front-left corner is at (115, 115), forward is +y.
        (0, 90.0, 0, (115.0, 155.0), true),
        (0, 90.0, 0, (115.0, 155.01), false),
        // Heading 180: the front-right corner is at (85, 85) and angle 45 points along 225
        // degrees, so the tip is 25 / sqrt(2) = 17.678 up and left of it.
        (
            1,
            180.0,
            45,
            (85.0 - 17.677 - 15.0, 85.0 - 17.677 - 15.0),
            true,
        ),
        (
            1,
            180.0,
            45,
            (85.0 - 17.679 - 15.0, 85.0 - 17.679 - 15.0),
            false,
        ),
    ];
    for &(slot, heading, angle, (bx, by), want) in table {
        let d = single(slot, angle, 0, 3);
        let got = reads(
            &w,
            &cfg,
            &d,
            Pose::new(100.0, 100.0, heading),
            &[block(bx, by)],
        );
        assert_eq!(
            got[slot], want,
            "slot {slot} heading {heading} angle {angle} block ({bx}, {by})"
        );
        assert_eq!(got.iter().filter(|&&b| b).count(), want as usize);
    }
}

#[test]
fn tactile_feelers_detect_walls() {
    let (cfg, w) = world();
    // Facing a wall from 40 away, the front corners are 15 closer and a forward feeler
    // reaches exactly the wall (touching counts). Headings other than 0 carry rounding from
    // sin/cos, so their edges are tested 0.01 either side.
    let table: &[(f64, f64, f64, usize, u16, bool)] = &[
        (260.0, 150.0, 0.0, 0, 0, true), // facing the right wall: tip at x = 300 exactly
        (259.99, 150.0, 0.0, 1, 0, false),
        (45.0, 150.0, 180.0, 0, 0, false),
        (39.99, 150.0, 180.0, 0, 0, true),
        (39.99, 150.0, 180.0, 1, 0, true),
        (40.01, 150.0, 180.0, 1, 0, false),
        (150.0, 39.99, 270.0, 0, 0, true), // facing the top wall
        (150.0, 40.01, 270.0, 0, 0, false),
        (150.0, 260.01, 90.0, 1, 0, true), // facing the bottom wall
        (150.0, 259.99, 90.0, 1, 0, false),
        (150.0, 150.0, 0.0, 0, 90, false), // the middle of the colony
        (150.0, 40.0, 0.0, 0, 270, true),  // heading 0, the front-left feeler points up: y 25 -> 0
    ];
    for &(x, y, heading, slot, angle, want) in table {
        let d = single(slot, angle, 0, 3);
        let got = reads(&w, &cfg, &d, Pose::new(x, y, heading), &[]);
        assert_eq!(got[slot], want, "({x}, {y}) heading {heading} slot {slot}");
    }
}

/// An independent oracle for light cones: atan2 instead of dot products.
fn cone_oracle(mount: DVec2, axis_deg: f64, light: DVec2, range: f64, half_deg: f64) -> bool {
    let v = light - mount;
    if range == 0.0 || v.length() > range {
        return false;
    }
    let a = v.y.atan2(v.x).to_degrees() - axis_deg;
    let a = (a + 540.0).rem_euclid(360.0) - 180.0;
    a.abs() <= half_deg
}

#[test]
fn light_cones_match_an_atan2_oracle_for_every_mount_and_heading() {
    let (cfg, w) = world();
    let goal = DVec2::from(cfg.colony.goal);
    let ir = DVec2::from(cfg.colony.ir_light);
    let s = Stream::new(42, Purpose::Evaluation);
    let mut checked = [0u32; 2];
    for i in 0..20_000u64 {
        let slot = 4 + (i % 8) as usize;
        let angle = (s.below(5 * i, 360)) as u16;
        let range = s.below(5 * i + 1, 32) as u8;
        let pose = Pose::new(
            s.uniform(5 * i + 2, 25.0, 275.0),
            s.uniform(5 * i + 3, 25.0, 275.0),
            s.uniform(5 * i + 4, 0.0, 360.0),
        );
        let d = single(slot, angle, range, 1);
        let got = reads(&w, &cfg, &d, pose, &[])[slot];
        let mount = pose.arena_from_robot(hexevo::sim::sensor::mount(slot, 30.0));
        let light = if SensorKind::of_slot(slot) == SensorKind::Ir {
            ir
        } else {
            goal
        };
        let want = cone_oracle(
            mount,
            pose.heading + angle as f64,
            light,
            14.0 * range as f64,
            15.0,
        );
        assert_eq!(
            got, want,
            "slot {slot} angle {angle} range {range} pose {pose:?}"
        );
        checked[want as usize] += 1;
    }
    assert!(
        checked[1] > 200,
        "too few detections to be a test: {checked:?}"
    );
}

#[test]
fn light_cones_at_the_range_and_spread_edges() {
    let (cfg, w) = world();
    let goal = DVec2::from(cfg.colony.goal);
    // UV sensor on the front mount (slot 8) at angle 0, robot heading 0 on the goal's line:
    // the mount is 15 ahead of the centre. Range gene 5 = 70 units.
    let at = |dx: f64, dy: f64, heading: f64, angle: u16, range: u8| {
        let d = single(8, angle, range, 1);
        // Place the mount at goal - (dx, dy) for heading 0.
        let pose = Pose::new(goal.x - dx - 15.0, goal.y - dy, heading);
        reads(&w, &cfg, &d, pose, &[])[8]
    };
    assert!(at(70.0, 0.0, 0.0, 0, 5), "exactly at the range");
    assert!(!at(70.001, 0.0, 0.0, 0, 5), "just past the range");
    assert!(!at(10.0, 0.0, 0.0, 0, 0), "range 0 never detects");
    let t = 15f64.to_radians().tan();
    assert!(
        at(50.0, 50.0 * t * 0.9999, 0.0, 0, 5),
        "just inside the +15 degree edge"
    );
    assert!(
        !at(50.0, 50.0 * t * 1.0001, 0.0, 0, 5),
        "just outside the +15 degree edge"
    );
    assert!(
        at(50.0, -50.0 * t * 0.9999, 0.0, 0, 5),
        "just inside the -15 degree edge"
    );
    assert!(
        !at(50.0, -50.0 * t * 1.0001, 0.0, 0, 5),
        "just outside the -15 degree edge"
    );
    // Angle 180 looks backwards: the light ahead is not seen.
    assert!(!at(50.0, 0.0, 0.0, 180, 5));
    // A light behind the robot's back mount (slot 10) with angle 0 is unseen, with 180 seen.
    let back = |angle: u16| {
        let d = single(10, angle, 31, 1);
        reads(&w, &cfg, &d, Pose::new(goal.x + 60.0, goal.y, 0.0), &[])[10]
    };
    assert!(!back(0));
    assert!(back(180));
    // UV sensors never see the IR light and vice versa: IR slot 4 pointing at the goal.
    let d = single(4, 0, 31, 1);
    assert!(!reads(&w, &cfg, &d, Pose::new(goal.x - 100.0, goal.y, 0.0), &[])[4]);
}

/// Where a forward UV sensor (slot 8, angle 0, range gene 8 = 112) sees the goal, for robot
/// positions on a 20-unit grid facing +x. `#` detects, `.` does not, `G` is the goal cell.
#[test]
fn uv_cone_seen_from_a_grid_ascii() {
    let (cfg, w) = world();
    let d = single(8, 0, 8, 1);
    let mut art = String::new();
    for gy in 0..7 {
        let y = 90.0 + 20.0 * gy as f64;
        for gx in 0..9 {
            let x = 130.0 + 20.0 * gx as f64;
            let hit = reads(&w, &cfg, &d, Pose::new(x, y, 0.0), &[])[8];
            let goal = (x - 270.0).abs() < 10.0 && (y - 150.0).abs() < 10.0;
            art.push(if goal {
                'G'
            } else if hit {
                '#'
            } else {
                '.'
            });
        }
        art.push('\n');
    }
    // The robot sees the goal from x = 150 (its mount at 165, 110.6 from the goal) up to
    // x = 250; 20 units off the axis it needs 74.6 <= distance <= 110.2 (tan 15 = 0.268),
    // which only x = 170 meets; at x = 270 the mount is past the goal.
    let want = "\
.........
.........
..#......
.######G.
..#......
.........
.........
";
    assert_eq!(art, want, "\n{art}");
}

#[test]
fn disabled_sensors_read_false_and_the_lowest_slot_wins() {
    let (cfg, w) = world();
    let goal = DVec2::from(cfg.colony.goal);
    let mut d = single(8, 0, 31, 7);
    d.sensors[9] = SensorGene {
        enabled: true,
        angle_deg: 270,
        range_code: 31,
        gait: 9,
    };
    d.sensors[10] = SensorGene {
        enabled: false,
        angle_deg: 180,
        range_code: 31,
        gait: 4,
    };
    let profile = cfg.noise_profile("paper").unwrap().clone();
    let sense = |rig: &Rig, pose: Pose| {
        rig.sense_all(
            pose.pos,
            pose.forward(),
            &w,
            &[],
            Stream::new(0, Purpose::SensorNoise),
        )
    };
    let rig = Rig::new(&d, &w, &profile, Stream::new(0, Purpose::SensorCalibration));
    // Facing the goal from 100 to its left: slot 8 sees it; slot 9 (right side) points at
    // heading + 270, straight up, and does not.
    let pose = Pose::new(goal.x - 100.0, goal.y, 0.0);
    let (det, rule, gait) = sense(&rig, pose);
    assert!(det[8]);
    assert!(!det[10], "disabled");
    assert_eq!((rule, gait), (8, 7));
    // 100 below the goal at heading 0, slot 9's cone points up at the goal.
    let pose = Pose::new(goal.x, goal.y + 100.0, 0.0);
    let (det, rule, gait) = sense(&rig, pose);
    assert!(!det[8] && det[9]);
    assert_eq!((rule, gait), (9, 9));
    // Nobody detects: the default rule.
    let pose = Pose::new(goal.x, goal.y + 100.0, 90.0);
    let (det, rule, _) = sense(&rig, pose);
    assert!(det.iter().all(|b| !b));
    assert_eq!(rule, 12);
    // Both on: the lower slot wins even when both detect.
    let mut both = single(8, 0, 31, 7);
    both.sensors[11] = SensorGene {
        enabled: true,
        angle_deg: 0,
        range_code: 31,
        gait: 2,
    };
    let rig = Rig::new(
        &both,
        &w,
        &profile,
        Stream::new(0, Purpose::SensorCalibration),
    );
    let pose = Pose::new(goal.x - 100.0, goal.y, 0.0);
    let (det, rule, _) = sense(&rig, pose);
    assert!(det[8] && det[11]);
    assert_eq!(rule, 8);
    // decide() agrees with sense_all().
    assert_eq!(
        rig.decide(
            pose.pos,
            pose.forward(),
            &w,
            &[],
            Stream::new(0, Purpose::SensorNoise)
        ),
        (8, 7)
    );
}

// ---------------------------------------------------------------------------------------
// The noisy profiles, measured: `reality-gap` (shipped) and `test` (a config file,
// tests/fixtures/pinned/config.toml). Every rate is estimated from many independent draws
// and compared with the profile's number within 5 standard errors; the draws are keyed, so
// each estimate is the same on every run.

/// The profiles with sensor noise, with their config.
fn noisy_profiles() -> Vec<(ExperimentConfig, hexevo::sim::NoiseProfile, &'static str)> {
    let shipped = ExperimentConfig::shipped();
    let file = ExperimentConfig::load(Some(std::path::Path::new(
        "tests/fixtures/pinned/config.toml",
    )))
    .unwrap();
    vec![
        (
            shipped.clone(),
            shipped.noise_profile("reality-gap").unwrap().clone(),
            "reality-gap",
        ),
        (
            file.clone(),
            file.noise_profile("test").unwrap().clone(),
            "test",
        ),
    ]
}

/// Fraction of `n` keyed draws (calibration k, noise k) in which `slot` reads true.
fn rate(
    w: &World,
    profile: &hexevo::sim::NoiseProfile,
    d: &Design,
    pose: Pose,
    blocks: &[Block],
    slot: usize,
    n: u64,
) -> f64 {
    let hits = (0..n)
        .filter(|&k| {
            let rig = Rig::new(d, w, profile, Stream::new(k, Purpose::SensorCalibration));
            rig.sense_all(
                pose.pos,
                pose.forward(),
                w,
                blocks,
                Stream::new(7, Purpose::SensorNoise).child(k),
            )
            .0[slot]
        })
        .count();
    hits as f64 / n as f64
}

fn assert_rate(what: &str, measured: f64, p: f64, n: u64) {
    let se = (p * (1.0 - p) / n as f64).sqrt().max(1e-9);
    assert!(
        (measured - p).abs() <= 5.0 * se,
        "{what}: measured {measured:.4}, profile says {p} (5 se = {:.4})",
        5.0 * se
    );
}

#[test]
fn noisy_profiles_miss_and_false_detection_rates_hold() {
    let n = 20_000;
    for (cfg, profile, name) in noisy_profiles() {
        let w = cfg.world();
        assert!(profile.has_sensor_noise(), "{name}");
        // A feeler in free space (tip at (190, 135), far from walls) reads true at
        // tactile_false; touching a block, at tactile_hit.
        let d = single(0, 0, 0, 1);
        let pose = Pose::new(150.0, 150.0, 0.0);
        let free = rate(&w, &profile, &d, pose, &[], 0, n);
        assert_rate(
            &format!("{name}: tactile_false"),
            free,
            profile.tactile_false,
            n,
        );
        let touching = [block(200.0, 135.0)];
        let hit = rate(&w, &profile, &d, pose, &touching, 0, n);
        assert_rate(&format!("{name}: tactile_hit"), hit, profile.tactile_hit, n);
        // A UV cone pointing straight at the goal 85 units away (well inside any
        // calibrated range) misses at light_miss; one pointing away never reads true.
        let uv = single(8, 0, 31, 0);
        let at_goal = Pose::new(w.goal.x - 100.0, w.goal.y, 0.0);
        let seen = rate(&w, &profile, &uv, at_goal, &[], 8, n);
        assert_rate(
            &format!("{name}: 1 - light_miss"),
            seen,
            1.0 - profile.light_miss,
            n,
        );
        let away = Pose::new(w.goal.x - 100.0, w.goal.y, 180.0);
        assert_eq!(rate(&w, &profile, &uv, away, &[], 8, 2000), 0.0, "{name}");
    }
}

/// The per-trial calibration: a light sensor's range is its nominal range times
/// U[light_range_factor], its full spread U[light_spread_deg]. With misses switched off, a
/// light at distance f * range is seen by the fraction of calibrations whose factor exceeds
/// f; one at angle a off the axis by those whose half spread exceeds a.
#[test]
fn noisy_profiles_calibrate_light_range_and_spread_uniformly() {
    let n = 8000;
    for (cfg, mut profile, name) in noisy_profiles() {
        profile.light_miss = 0.0;
        let w = cfg.world();
        // UV slot 8 (front mount (15, 0)), range gene 10: 140 units nominal.
        let uv = single(8, 0, 10, 0);
        let nominal = 14.0 * 10.0;
        let [flo, fhi] = profile.light_range_factor;
        for q in [-0.02, 0.25, 0.5, 0.75, 1.02] {
            let f = flo + q * (fhi - flo);
            let dist = f * nominal;
            // The goal straight ahead of the mount at `dist`.
            let pose = Pose::new(w.goal.x - 15.0 - dist, w.goal.y, 0.0);
            let seen = rate(&w, &profile, &uv, pose, &[], 8, n);
            let expect = (1.0 - q).clamp(0.0, 1.0);
            assert_rate(&format!("{name}: range factor at {f:.3}"), seen, expect, n);
        }
        let [slo, shi] = profile.light_spread_deg;
        for q in [-0.02, 0.25, 0.5, 0.75, 1.02] {
            let half = 0.5 * (slo + q * (shi - slo));
            // The goal 60 units from the mount, `half` degrees off the axis: turn the robot
            // by -half about the mount. Pose heading h puts the mount at pos + 15 * dir(h).
            let h = -half;
            let (s, c) = h.to_radians().sin_cos();
            let mount = w.goal - 60.0 * DVec2::new(1.0, 0.0);
            let pos = mount - 15.0 * DVec2::new(c, s);
            let pose = Pose::new(pos.x, pos.y, h.rem_euclid(360.0));
            let seen = rate(&w, &profile, &uv, pose, &[], 8, n);
            let expect = (1.0 - q).clamp(0.0, 1.0);
            assert_rate(
                &format!("{name}: half spread at {half:.3}"),
                seen,
                expect,
                n,
            );
        }
    }
}

/// Labels, mount names and mount points of all 12 slots (docs/model.md, "Sensors"), and the design's
/// sensor and rule counts.
#[test]
fn slot_labels_mounts_and_counts() {
    use hexevo::sim::sensor::{mount, mount_name, sensor_label};
    let want: [(&str, &str, (f64, f64)); 12] = [
        ("tactile#0", "front-left corner", (15.0, -15.0)),
        ("tactile#1", "front-right corner", (15.0, 15.0)),
        ("tactile#2", "back-right corner", (-15.0, 15.0)),
        ("tactile#3", "back-left corner", (-15.0, -15.0)),
        ("ir#4", "front side", (15.0, 0.0)),
        ("ir#5", "right side", (0.0, 15.0)),
        ("ir#6", "back side", (-15.0, 0.0)),
        ("ir#7", "left side", (0.0, -15.0)),
        ("uv#8", "front side", (15.0, 0.0)),
        ("uv#9", "right side", (0.0, 15.0)),
        ("uv#10", "back side", (-15.0, 0.0)),
        ("uv#11", "left side", (0.0, -15.0)),
    ];
    for (slot, (label, name, (x, y))) in want.iter().enumerate() {
        assert_eq!(sensor_label(slot), *label);
        assert_eq!(mount_name(slot), *name, "slot {slot}");
        assert_eq!(mount(slot, 30.0), DVec2::new(*x, *y), "slot {slot}");
    }
    let d = single(5, 0, 3, 0);
    assert_eq!(
        (d.sensors_on(), d.rules_used(), d.sensors_off()),
        (1, 2, 11)
    );
    let mut c = Chromosome::default();
    for s in [0, 3, 8, 11] {
        c.set_bit(s, true);
    }
    let d = c.decode();
    assert_eq!((d.sensors_on(), d.rules_used(), d.sensors_off()), (4, 5, 8));
    assert_eq!(
        d.sensors_on_names(),
        ["tactile#0", "tactile#3", "uv#8", "uv#11"]
    );
}
