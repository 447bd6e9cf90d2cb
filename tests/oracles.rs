//! Independent oracles: each test here computes what the code must do by another route than
//! the code under test (plain geometry, a second evaluation path, counting flipped bits) and
//! compares. See also tests/sensors.rs for the noisy profiles' sensor rates.

use glam::DVec2;
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::evolution::Evaluation;
use hexevo::ga::fitness::trial_fitness;
use hexevo::ga::operators::mutate;
use hexevo::ga::{Chromosome, Generation, Problem, BITS};
use hexevo::sim::rng::{Purpose, Stream};
use hexevo::sim::trial::NoObserver;
use hexevo::sim::{record_trial, run_trial, Pose, TrialKey, TrialOptions};
use proptest::prelude::*;

const ENVS: [&str; 7] = [
    "central-mountain",
    "single-left-ridge",
    "single-right-ridge",
    "double-ridge",
    "random-one",
    "random-two",
    "random-three",
];

/// Distance from `p` to the closed rectangle `[min, max]`, from the clamp formula.
fn dist_to_rect(p: DVec2, min: DVec2, max: DVec2) -> f64 {
    let q = DVec2::new(p.x.clamp(min.x, max.x), p.y.clamp(min.y, max.y));
    (p - q).length()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The footprint disk (r^2 = robot.footprint_radius_sq from the config) never overlaps
    /// a block or reaches past a wall, by plain circle-vs-rectangle geometry; not
    /// `World::collides`, the code under test.
    #[test]
    fn footprint_disk_never_overlaps_by_plain_geometry(
        words in any::<[u64; 4]>(), seed in any::<u64>(), env_i in 0usize..7, gap in any::<bool>()
    ) {
        let cfg = ExperimentConfig::shipped();
        let w = cfg.world();
        let r = cfg.robot.footprint_radius_sq.sqrt();
        let size = cfg.colony.size;
        let env = load_environment(ENVS[env_i], &cfg).unwrap();
        let design = Chromosome::from_words(words).decode();
        let profile = cfg.noise_profile(if gap { "reality-gap" } else { "paper" }).unwrap();
        let opts = TrialOptions { steps: Some(300), ..TrialOptions::training(profile) };
        let t = record_trial(&w, &env, &design, &TrialKey::fresh(seed, 0), &opts);
        let eps = 1e-9;
        for f in &t.frames {
            let p = f.pose.pos;
            prop_assert!(p.x >= r - eps && p.x <= size - r + eps && p.y >= r - eps && p.y <= size - r + eps,
                "step {}: centre {p:?} is closer than r = {r} to a wall", f.t);
            for b in &t.blocks {
                prop_assert!((b.max - b.min - DVec2::splat(cfg.colony.block_size)).length() < 1e-9);
                let d = dist_to_rect(p, b.min, b.max);
                prop_assert!(d >= r - eps, "step {}: centre {p:?} is {d} from block {b:?}, r = {r}", f.t);
            }
            prop_assert!((0.0..360.0).contains(&f.pose.heading));
        }
    }
}

fn problem(ga: impl FnOnce(&mut hexevo::ga::GaParams)) -> Problem {
    let mut cfg = ExperimentConfig::shipped();
    cfg.ga.population = 24;
    ga(&mut cfg.ga);
    Problem {
        world: cfg.world(),
        env: load_environment("central-mountain", &cfg).unwrap(),
        profile: cfg.noise_profile("paper").unwrap().clone(),
        fitness: cfg.fitness.clone(),
        ga: cfg.ga.clone(),
        trials: 3,
        seed: 11,
    }
}

/// A fresh evaluation of `c` as individual `i` of generation `g`, one trial at a time with
/// `run_trial` (the GA evaluates in lockstep with `run_trials`).
fn fresh(p: &Problem, g: u32, i: usize, c: &Chromosome) -> Evaluation {
    let design = c.decode();
    let opts = TrialOptions::training(&p.profile);
    let (mut sum, mut successes, mut steps) = (0.0, 0, 0);
    for trial in 0..p.trials {
        let key = TrialKey {
            seed: p.seed,
            generation: g as u64,
            individual: i as u64,
            trial: trial as u64,
        };
        let out = run_trial(
            &p.world,
            &p.env,
            &design,
            &key,
            &opts,
            &mut Vec::new(),
            &mut NoObserver,
        );
        sum += trial_fitness(&p.fitness, design.sensors_off(), &out);
        successes += out.reached_at.is_some() as u32;
        steps += out.steps as u64;
    }
    Evaluation {
        fitness: sum / p.trials as f64,
        successes,
        robot_steps: steps,
    }
}

/// The elite carried into generation g is re-evaluated on generation g's trials: its
/// fitness is a fresh evaluation with the trial keys (seed, g, 0, k), not a copy of what it
/// scored before. Every other individual likewise.
#[test]
fn elite_fitness_is_a_fresh_evaluation_with_its_generations_keys() {
    let p = problem(|_| {});
    let mut g = p.first_generation();
    let mut copied = 0;
    for _ in 0..4 {
        let prev = g.clone();
        let s = p.summarize(&prev);
        g = p.next_generation(&prev);
        assert_eq!(g.population[0], prev.population[s.best_index]);
        assert_eq!(
            g.evaluations[0],
            fresh(&p, g.index, 0, &g.population[0]),
            "generation {}: the elite's evaluation",
            g.index
        );
        copied += (g.evaluations[0] == prev.evaluations[s.best_index]) as u32;
        for i in [1, 7, 23] {
            assert_eq!(g.evaluations[i], fresh(&p, g.index, i, &g.population[i]));
        }
    }
    assert!(
        copied < 4,
        "the elite kept its old evaluation every generation"
    );
}

/// A generation of `n` all-zero chromosomes (so crossover gives all-zero children and every
/// set bit of a child is a mutation), with or without a success.
fn zeros(n: usize, success: bool) -> Generation {
    let e = Evaluation {
        fitness: 1.0,
        successes: 0,
        robot_steps: 0,
    };
    let mut evaluations = vec![e; n];
    if success {
        evaluations[n / 2].successes = 1;
    }
    Generation {
        index: 3,
        population: vec![Chromosome::default(); n],
        evaluations,
    }
}

/// Flip rates of the gait bits [160, 212) and the other bits [0, 160) over the children.
fn flip_rates(children: &[Chromosome]) -> (f64, f64) {
    let (mut gait, mut other) = (0u64, 0u64);
    for c in children {
        for p in 0..BITS {
            if c.bit(p) {
                if p >= 160 {
                    gait += 1
                } else {
                    other += 1
                }
            }
        }
    }
    let n = children.len() as f64;
    (gait as f64 / (n * 52.0), other as f64 / (n * 160.0))
}

/// `breed` mutates the gait bits at `ga.gait_mutation` and the other bits at
/// `ga.mutation_after_success` after a generation with a success, `ga.mutation_no_success`
/// after one without; three distinct configured rates make a swap visible.
#[test]
fn breed_passes_the_configured_rates() {
    let p = problem(|ga| {
        ga.population = 600;
        ga.gait_mutation = 0.2;
        ga.mutation_after_success = 0.05;
        ga.mutation_no_success = 0.4;
    });
    let within = |what: &str, got: f64, want: f64, bits: f64| {
        let se = (want * (1.0 - want) / (599.0 * bits)).sqrt();
        assert!(
            (got - want).abs() < 5.0 * se,
            "{what}: flip rate {got:.4}, configured {want}"
        );
    };
    for success in [true, false] {
        let prev = zeros(600, success);
        assert_eq!(
            p.mutation_rate_after(&prev),
            if success { 0.05 } else { 0.4 }
        );
        let next = p.breed(&prev, 4);
        assert_eq!(next[0], Chromosome::default(), "the elite is not mutated");
        let (gait, other) = flip_rates(&next[1..]);
        within(&format!("gait bits, success {success}"), gait, 0.2, 52.0);
        let want = if success { 0.05 } else { 0.4 };
        within(
            &format!("other bits, success {success}"),
            other,
            want,
            160.0,
        );
    }
}

/// Per-bit-position flip counts of `mutate` over many draws: every position at its own rate
/// (gait bits 160..212 at the gait rate, the rest at the other rate), each within 5 standard
/// deviations, and a chi-square over the positions of each group below its 1e-4 tail. A
/// gait bit that never mutates, or a gait/other boundary off by one, fails.
#[test]
fn mutation_counts_per_bit_position_fit_their_rates() {
    let n = 40_000u64;
    let (gait_rate, other_rate) = (0.01, 0.06);
    let mut counts = [0u64; BITS];
    let root = Stream::new(9, Purpose::Mutation);
    for k in 0..n {
        let mut c = Chromosome::default();
        mutate(&mut c, gait_rate, other_rate, root.child(k));
        for (p, count) in counts.iter_mut().enumerate() {
            *count += c.bit(p) as u64;
        }
    }
    let mut chi = [0.0f64; 2];
    for (p, &o) in counts.iter().enumerate() {
        let rate = if p >= 160 { gait_rate } else { other_rate };
        let e = n as f64 * rate;
        let var = e * (1.0 - rate);
        let z = (o as f64 - e) / var.sqrt();
        assert!(
            z.abs() < 5.0,
            "bit {p}: {o} flips in {n}, expected {e:.0} (rate {rate}), z = {z:.1}"
        );
        chi[(p >= 160) as usize] += z * z;
    }
    // Chi-square with 160 and 52 degrees of freedom: the 1e-4 upper tails are about 235
    // and 101.
    assert!(
        chi[0] < 235.0,
        "other bits: chi-square {:.1} over 160 positions",
        chi[0]
    );
    assert!(
        chi[1] < 101.0,
        "gait bits: chi-square {:.1} over 52 positions",
        chi[1]
    );
}

/// The reality-gap profile's step limit and gait noise, measured from trials: T = 200, and
/// walking straight in the open the per-step displacement is 5 + U[-2, 2] and the turn
/// U[-3, 3] degrees (variances 4/3 and 3); `paper` is 300 steps with +/-0.2.
#[test]
fn gait_noise_and_step_limits_measured_from_trials() {
    let cfg = ExperimentConfig::shipped();
    let w = cfg.world();
    let open = load_environment("open", &cfg).unwrap();
    let straight = Chromosome::default().decode();
    for (name, limit, ds_max, dt_max) in [("reality-gap", 200, 2.0, 3.0), ("paper", 300, 0.2, 0.2)]
    {
        let profile = cfg.noise_profile(name).unwrap();
        // No sensors: it walks straight until the step limit (never reaching the goal).
        let opts = TrialOptions::training(profile);
        let t = run_trial(
            &w,
            &open,
            &straight,
            &TrialKey::fresh(3, 0),
            &opts,
            &mut Vec::new(),
            &mut NoObserver,
        );
        assert_eq!(
            (t.steps, t.limit, t.reached_at),
            (limit, limit, None),
            "{name}"
        );
        // 15 steps from the centre cannot reach a wall (15 * 7 < 150 - 21.2).
        let (mut ds, mut dt) = (Vec::new(), Vec::new());
        for k in 0..400u64 {
            let start = Pose::new(150.0, 150.0, (k * 37 % 360) as f64);
            let opts = TrialOptions {
                start: Some(start),
                steps: Some(15),
                ..TrialOptions::training(profile)
            };
            let tr = record_trial(&w, &open, &straight, &TrialKey::fresh(5, k), &opts);
            for f in tr.frames.windows(2) {
                ds.push((f[1].pose.pos - f[0].pose.pos).length() - w.gaits.step(0).0);
                let mut d = f[1].pose.heading - f[0].pose.heading;
                if d > 180.0 {
                    d -= 360.0
                } else if d < -180.0 {
                    d += 360.0
                }
                dt.push(d);
            }
        }
        for (what, v, max) in [("displacement", &ds, ds_max), ("turn", &dt, dt_max)] {
            let n = v.len() as f64;
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let mean = v.iter().sum::<f64>() / n;
            let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
            let want = max * max / 3.0;
            assert!(
                lo >= -max - 1e-9 && hi <= max + 1e-9 && lo < -0.98 * max && hi > 0.98 * max,
                "{name} {what} noise spans [{lo:.4}, {hi:.4}], expected [-{max}, {max}]"
            );
            assert!(
                mean.abs() < 5.0 * (want / n).sqrt() && (var / want - 1.0).abs() < 0.06,
                "{name} {what} noise: mean {mean:.4}, variance {var:.4}, expected 0 and {want:.4}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// Checks added for mutants that survived `cargo mutants` on src/ga and src/sim (see the
// closing note of issue 13): each pins a behaviour no other test looked at.

/// Each new generation is numbered one past its parent (its trials are keyed by it).
#[test]
fn next_generation_numbers_one_past_its_parent() {
    let p = problem(|_| {});
    let mut g = p.first_generation();
    assert_eq!(g.index, 0);
    for want in 1..4 {
        g = p.next_generation(&g);
        assert_eq!(g.index, want);
        assert_eq!(
            g.evaluations[3],
            fresh(&p, want, 3, &g.population[3]),
            "keyed by generation {want}"
        );
    }
}

/// The maximum fitness adds the goal bonus (zero in the shipped config, so set one here).
#[test]
fn max_fitness_adds_every_term() {
    let mut f = ExperimentConfig::shipped().fitness;
    f.goal_bonus = 100.0;
    f.sensor_off_weight = 7.0;
    f.time_weight = 3.0;
    assert_eq!(
        hexevo::ga::fitness::max_fitness(&f, 200),
        7.0 * 12.0 + 3.0 * 200.0 + 100.0
    );
}

/// `ga.population` accepts 2 and rejects 1.
#[test]
fn population_bounds_are_inclusive_at_two() {
    let mut ga = ExperimentConfig::shipped().ga;
    ga.population = 2;
    assert_eq!(ga.validate(), Ok(()));
    ga.population = 1;
    assert!(ga.validate().unwrap_err().contains("ga.population = 1"));
}

/// `str::parse` is `Chromosome::parse`.
#[test]
fn chromosome_from_str_parses() {
    let c = Chromosome::from_words([0xdead_beef, 7, 1 << 40, 0xfff]);
    let text = c.to_string();
    assert_eq!(text.parse::<Chromosome>().unwrap(), c);
    assert!("01".parse::<Chromosome>().is_err());
}

/// A segment ending exactly on a square's edge touches it (closed square, t0 == t1).
#[test]
fn segment_touching_a_square_at_one_point_touches() {
    let b = hexevo::sim::Block::new(DVec2::new(15.0, 5.0), 10.0); // [10, 20] x [0, 10]
    assert!(b.touches_segment(DVec2::new(0.0, 5.0), DVec2::new(10.0, 0.0)));
    assert!(!b.touches_segment(DVec2::new(0.0, 5.0), DVec2::new(9.999, 0.0)));
    // Ending on the corner (10, 10) along a diagonal.
    assert!(b.touches_segment(DVec2::new(0.0, 20.0), DVec2::new(10.0, -10.0)));
    assert!(!b.touches_segment(DVec2::new(0.0, 20.0), DVec2::new(9.99, -9.99)));
}

/// `record_fresh` records `trials` trials keyed `TrialKey::fresh(seed, k)`.
#[test]
fn record_fresh_records_each_fresh_trial() {
    let cfg = ExperimentConfig::shipped();
    let w = cfg.world();
    let env = load_environment("double-ridge", &cfg).unwrap();
    let d = Chromosome::from_words([11, 22, 33, 44]).decode();
    let opts = TrialOptions::training(cfg.noise_profile("paper").unwrap());
    let rec = hexevo::sim::trial::record_fresh(&w, &env, &d, &opts, 9, 3);
    assert_eq!(rec.len(), 3);
    for (k, t) in rec.iter().enumerate() {
        assert_eq!(
            *t,
            record_trial(&w, &env, &d, &TrialKey::fresh(9, k as u64), &opts)
        );
    }
}

/// Touching any of the four walls is free; a hair past collides.
#[test]
fn footprint_touching_each_wall_is_free() {
    let cfg = ExperimentConfig::shipped();
    let w = cfg.world();
    let r = cfg.robot.footprint_radius_sq.sqrt();
    let s = cfg.colony.size;
    for (x, y, dx, dy) in [
        (r, 150.0, -1.0, 0.0),
        (s - r, 150.0, 1.0, 0.0),
        (150.0, r, 0.0, -1.0),
        (150.0, s - r, 0.0, 1.0),
    ] {
        assert!(!w.collides(DVec2::new(x, y), &[]), "({x}, {y})");
        assert!(w.collides(DVec2::new(x + dx * 1e-9, y + dy * 1e-9), &[]));
    }
}

/// A feeler at full reach, its tip 3e-7 inside a block's corner, detects it in a trial: the
/// per-step block prefilter (`World::near_radius_sq`) keeps a block whose centre lies
/// exactly at the farthest distance a feeler can touch (corner mount 15 sqrt(2) + feeler
/// 25 + half diagonal 15 sqrt(2)), including its rounding margin.
#[test]
fn feeler_at_full_reach_detects_in_a_trial() {
    let cfg = ExperimentConfig::shipped();
    let w = cfg.world();
    let mut c = Chromosome::default();
    c.set_bit(1, true); // tactile#1, front-right corner (15, 15)
    c.set_value(12 + 9, 21 + 9, 45);
    let d = c.decode();
    let start = Pose::new(100.0, 100.0, 0.0);
    let a = 45f64.to_radians();
    let tip = DVec2::new(115.0, 115.0) + cfg.sensors.tactile_length * DVec2::new(a.cos(), a.sin());
    let half = cfg.colony.block_size / 2.0;
    for (inside, detects) in [(3e-7, true), (-3e-7, false)] {
        let centre = tip - DVec2::splat(inside) + DVec2::splat(half);
        let env = hexevo::sim::Environment {
            name: "reach".into(),
            blocks: vec![[centre.x, centre.y]],
        };
        let opts = TrialOptions {
            jitter: false,
            start: Some(start),
            steps: Some(1),
            ..TrialOptions::training(cfg.noise_profile("paper").unwrap())
        };
        let t = record_trial(&w, &env, &d, &TrialKey::fresh(1, 0), &opts);
        assert_eq!(t.blocks[0].center, centre);
        assert_eq!(
            t.frames[1].detections[1], detects,
            "block corner {inside} inside the feeler tip at {tip:?}"
        );
    }
}
