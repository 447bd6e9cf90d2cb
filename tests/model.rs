//! Gaits, collisions, start poses, the chromosome, fitness and the GA operators.

use glam::DVec2;
use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::chromosome::{fields, FieldKind};
use hexevo::ga::fitness::{max_fitness, trial_fitness};
use hexevo::ga::operators::{crossover, Roulette};
use hexevo::ga::{Chromosome, ElitePolicy, Problem, TrialCombine, BITS};
use hexevo::sim::rng::{Purpose, Stream};
use hexevo::sim::trial::{random_start, run_trials};
use hexevo::sim::{run_trial, Block, Pose, TrialKey, TrialOptions, TrialOutcome, World};
use proptest::prelude::*;

fn world() -> World {
    ExperimentConfig::shipped().world()
}

fn close(a: DVec2, b: DVec2) -> bool {
    (a - b).length() < 1e-9
}

#[test]
fn gaits_move_along_the_mid_step_heading() {
    let w = world();
    let p = Pose::new(100.0, 100.0, 0.0);
    // straight: s along +x.
    let (s, d) = w.gaits.step(0);
    assert!(s > 0.0 && d == 0.0);
    let q = w.step(p, s, d, &[]);
    assert!(close(q.pos, DVec2::new(100.0 + s, 100.0)) && q.heading == 0.0);
    // right-7 (index 14): s = s0 / 8, +42 degrees, moving along +21 degrees (clockwise on
    // screen = +y).
    let (s7, d) = w.gaits.step(14);
    assert_eq!((s7, d), (s / 8.0, 42.0));
    let q = w.step(p, s7, d, &[]);
    let a = 21f64.to_radians();
    assert!(close(
        q.pos,
        DVec2::new(100.0 + s7 * a.cos(), 100.0 + s7 * a.sin())
    ));
    assert_eq!(q.heading, 42.0);
    // left-1 from heading 3 wraps below zero.
    let (s, d) = w.gaits.step(1);
    let q = w.step(Pose::new(100.0, 100.0, 3.0), s, d, &[]);
    assert!((q.heading - 357.0).abs() < 1e-9);
    // reverse walks backwards.
    let s0 = w.gaits.step(0).0;
    let (s, d) = w.gaits.step(15);
    assert!(close(
        w.step(p, s, d, &[]).pos,
        DVec2::new(100.0 - s0, 100.0)
    ));
    // The table's names and values.
    assert_eq!(w.gaits.name(0), "straight");
    assert_eq!(w.gaits.name(7), "left-7");
    assert_eq!(w.gaits.name(8), "right-1");
    assert_eq!(w.gaits.name(15), "reverse");
    for k in 1..=7u8 {
        assert_eq!(
            w.gaits.step(k),
            (s0 * (1.0 - k as f64 / 8.0), -6.0 * k as f64)
        );
        assert_eq!(
            w.gaits.step(k + 7),
            (s0 * (1.0 - k as f64 / 8.0), 6.0 * k as f64)
        );
    }
}

#[test]
fn collisions_step_slide_or_turn_in_place() {
    let w = world();
    let r = w.footprint_r;
    // Touching a wall is free; reaching past it collides.
    assert!(!w.collides(DVec2::new(r, 150.0), &[]));
    assert!(w.collides(DVec2::new(r - 1e-9, 150.0), &[]));
    let b = Block::new(DVec2::new(150.0, 150.0), 30.0);
    assert!(!w.collides(DVec2::new(150.0 - 15.0 - r, 150.0), &[b]));
    assert!(w.collides(DVec2::new(150.0 - 15.0 - r + 1e-6, 150.0), &[b]));
    // Full step when free.
    let p = Pose::new(100.0, 100.0, 45.0);
    let q = w.step(p, 5.0, 0.0, &[]);
    assert!(close(
        q.pos,
        p.pos + 5.0 * DVec2::new(0.5f64.sqrt(), 0.5f64.sqrt())
    ));
    // Into the right wall at 30 degrees: x is the larger component but blocked, so it
    // slides along y.
    let x = 300.0 - r - 0.1;
    let p = Pose::new(x, 150.0, 30.0);
    let q = w.step(p, 5.0, 0.0, &[]);
    assert_eq!(q.pos.x, x);
    assert!((q.pos.y - (150.0 + 5.0 * 0.5)).abs() < 1e-9);
    // At 60 degrees into the bottom wall: y larger, blocked; slides along x.
    let y = 300.0 - r - 0.1;
    let q = w.step(Pose::new(150.0, y, 60.0), 5.0, 0.0, &[]);
    assert_eq!(q.pos.y, y);
    assert!((q.pos.x - (150.0 + 2.5)).abs() < 1e-9);
    // Into the larger component's slide when only the full step collides: a block corner.
    let blk = Block::new(DVec2::new(150.0, 150.0), 30.0);
    let start = DVec2::new(150.0 - 15.0 - r - 0.5, 150.0 - 15.0 - r - 0.5);
    // Heading 45 towards the block's corner region; only slides apply.
    let q = w.step(
        Pose {
            pos: start,
            heading: 45.0,
        },
        5.0,
        0.0,
        &[blk],
    );
    assert!(!w.collides(q.pos, &[blk]));
    // Into a corner of the colony: nothing is free, it turns in place.
    let p = Pose::new(r, r, 225.0);
    let q = w.step(p, 5.0, 10.0, &[]);
    assert_eq!(q.pos, p.pos);
    assert_eq!(q.heading, 235.0);
}

#[test]
fn start_poses_are_free_and_headings_wrap() {
    let cfg = ExperimentConfig::shipped();
    let w = cfg.world();
    for name in [
        "central-mountain",
        "single-left-ridge",
        "single-right-ridge",
        "double-ridge",
        "random-one",
        "random-two",
        "random-three",
    ] {
        let env = load_environment(name, &cfg).unwrap();
        let mut blocks = Vec::new();
        for t in 0..500u64 {
            let key = TrialKey {
                seed: 3,
                generation: 0,
                individual: t,
                trial: 0,
            };
            hexevo::sim::trial::place_blocks(&w, &env, &key, true, &mut blocks);
            let p = random_start(&w, key.stream(Purpose::StartPose));
            assert!(!w.collides(p.pos, &blocks), "{name}: start {p:?} collides");
            assert!((30.0..=50.0).contains(&p.pos.x) && (140.0..=160.0).contains(&p.pos.y));
            assert!((0.0..360.0).contains(&p.heading));
            for b in &blocks {
                assert!(b.min.x >= 0.0 && b.min.y >= 0.0 && b.max.x <= 300.0 && b.max.y <= 300.0);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// decode(encode(d)) == d, and encode(decode(c)) equals c up to the 9-bit angle wrap.
    #[test]
    fn chromosome_round_trip(words in any::<[u64; 4]>()) {
        let c = Chromosome::from_words(words);
        let d = c.decode();
        let c2 = Chromosome::encode(&d);
        prop_assert_eq!(c2.decode(), d);
        for p in 0..BITS {
            let in_angle = (12..120).contains(&p);
            if !in_angle { prop_assert_eq!(c.bit(p), c2.bit(p), "bit {}", p); }
        }
        let text = c.to_string();
        prop_assert_eq!(text.len(), 212);
        prop_assert_eq!(Chromosome::parse(&text).unwrap(), c);
    }
}

#[test]
fn chromosome_layout_msb_first_and_angle_wrap() {
    let mut c = Chromosome::default();
    c.set_bit(12, true); // MSB of sensor 0's angle: 256
    assert_eq!(c.decode().sensors[0].angle_deg, 256);
    c.set_value(12, 21, 360);
    assert_eq!(c.decode().sensors[0].angle_deg, 0, "360 points like 0");
    c.set_value(12, 21, 511);
    assert_eq!(c.decode().sensors[0].angle_deg, 151);
    c.set_value(12, 21, 359);
    assert_eq!(c.decode().sensors[0].angle_deg, 359);
    // Sensor 11's angle is the last 9 of [12, 120).
    c.set_value(111, 120, 7);
    assert_eq!(c.decode().sensors[11].angle_deg, 7);
    // Ranges: 8 fields for slots 4..11; MSB first.
    c.set_bit(120, true);
    assert_eq!(c.decode().sensors[4].range_code, 16);
    c.set_value(155, 160, 31);
    assert_eq!(c.decode().sensors[11].range_code, 31);
    // Gaits: rule 0 at [160, 164), the default at [208, 212).
    c.set_value(160, 164, 9);
    c.set_value(208, 212, 15);
    let d = c.decode();
    assert_eq!((d.sensors[0].gait, d.default_gait), (9, 15));
    assert_eq!(c.to_string().chars().nth(12), Some('1'));
    // 34 fields tile the 212 bits.
    let f = fields();
    assert_eq!(f.len(), 34);
    assert_eq!(f.iter().map(|f| f.len()).sum::<usize>(), 212);
    assert!(f.windows(2).all(|w| w[0].to == w[1].from));
    assert_eq!(
        f.iter()
            .filter(|f| matches!(f.kind, FieldKind::Range(_)))
            .count(),
        8
    );
}

#[test]
fn chromosome_text_errors_name_length_character_and_position() {
    let good = "0".repeat(212);
    assert!(Chromosome::parse(&good).is_ok());
    let e = Chromosome::parse(&"0".repeat(211)).unwrap_err().to_string();
    assert!(e.contains("211") && e.contains("212"), "{e}");
    let mut bad = good.clone();
    bad.replace_range(17..18, "x");
    let e = Chromosome::parse(&bad).unwrap_err().to_string();
    assert!(e.contains("'x'") && e.contains("position 17"), "{e}");
}

fn outcome(reached_at: Option<u32>, limit: u32, d: f64) -> TrialOutcome {
    TrialOutcome {
        reached_at,
        steps: reached_at.unwrap_or(limit),
        limit,
        end: Pose::new(0.0, 0.0, 0.0),
        final_distance: d,
    }
}

#[test]
fn fitness_branches_maximum_and_failure_constant() {
    let cfg = ExperimentConfig::shipped();
    let f = &cfg.fitness;
    assert_eq!(max_fitness(f, 300), 15600.0);
    assert_eq!(trial_fitness(f, 12, &outcome(Some(0), 300, 0.0)), 15600.0);
    assert_eq!(
        trial_fitness(f, 10, &outcome(Some(50), 300, 3.0)),
        50.0 * 10.0 + 50.0 * 250.0
    );
    assert_eq!(
        trial_fitness(f, 10, &outcome(Some(50), 200, 3.0)),
        50.0 * 10.0 + 50.0 * 150.0
    );
    assert_eq!(
        trial_fitness(f, 3, &outcome(None, 300, 100.0)),
        6276.0 - 2000.0
    );
    assert_eq!(f.failure_constant, 6276.0);
    // The farthest point from the goal is the top-left corner, 313.78 away: failure fitness >= 0.
    let far = DVec2::from(cfg.colony.goal).length();
    assert!((far - 313.8).abs() < 0.05);
    assert!(trial_fitness(f, 0, &outcome(None, 300, far)) >= 0.0);
}

#[test]
fn crossover_cuts_inside_every_field_and_never_mixes_fields() {
    let ones = Chromosome::from_words([u64::MAX; 4]);
    let zeros = Chromosome::default();
    let root = Stream::new(5, Purpose::Crossover);
    let mut cut_seen = vec![std::collections::BTreeSet::new(); 34];
    for k in 0..2000 {
        let child = crossover(&ones, &zeros, root.child(k));
        for (i, f) in fields().iter().enumerate() {
            let bits: Vec<bool> = (f.from..f.to).map(|p| child.bit(p)).collect();
            let cut = bits.iter().take_while(|&&b| b).count();
            assert!(
                bits[cut..].iter().all(|&b| !b),
                "field {i} is not prefix-of-a then suffix-of-b"
            );
            assert!(
                (1..f.len()).contains(&cut),
                "cut {cut} of field {i} outside 1..{}",
                f.len()
            );
            cut_seen[i].insert(cut);
        }
    }
    for (i, f) in fields().iter().enumerate() {
        assert_eq!(
            cut_seen[i].len(),
            f.len() - 1,
            "field {i}: every cut 1..len-1 occurs"
        );
    }
}

// The mutation rates per bit position, and the rates `breed` passes, are checked against
// counted flips in tests/oracles.rs.

#[test]
fn roulette_picks_by_running_sum_and_clamps_negative_fitness() {
    let w = Roulette::new(&[1.0, -5.0, 3.0]);
    assert_eq!(w.total(), 4.0);
    assert_eq!(w.pick(0.0), 0);
    assert_eq!(w.pick(0.2499), 0);
    assert_eq!(w.pick(0.25), 2, "index 1 has zero weight");
    assert_eq!(w.pick(0.9999), 2);
    let z = Roulette::new(&[0.0, 0.0, 0.0, 0.0]);
    assert_eq!(z.pick(0.6), 2, "uniform when the total is 0");
}

fn small_problem() -> Problem {
    let mut cfg = ExperimentConfig::shipped();
    cfg.ga.population = 24;
    let env = load_environment("central-mountain", &cfg).unwrap();
    Problem {
        world: cfg.world(),
        env,
        profile: cfg.noise_profile("paper").unwrap().clone(),
        fitness: cfg.fitness.clone(),
        ga: cfg.ga.clone(),
        trials: 3,
        seed: 11,
    }
}

#[test]
fn elitism_keeps_the_best_at_index_zero_and_the_mutation_rate_follows_success() {
    let p = small_problem();
    let g0 = p.first_generation();
    let s0 = p.summarize(&g0);
    let next = p.breed(&g0, 1);
    assert_eq!(next.len(), 24);
    assert_eq!(next[0], g0.population[s0.best_index]);
    let any = g0.evaluations.iter().any(|e| e.successes > 0);
    assert_eq!(p.mutation_rate_after(&g0), if any { 0.01 } else { 0.06 });
    // Evaluation is a pure function of its key; that the elite is re-evaluated with
    // generation 1's keys is checked against a second evaluation path in tests/oracles.rs.
    let g1 = p.evaluate(1, next);
    let again = p.evaluate_one(0, s0.best_index, &g0.population[s0.best_index]);
    assert_eq!(
        again, g0.evaluations[s0.best_index],
        "evaluation is a pure function of its key"
    );
    assert_eq!(g1.population[0], g0.population[s0.best_index]);
    // Summaries: best is the max (lowest index on ties), mean between min and best.
    let s1 = p.summarize(&g1);
    assert!(s1.min <= s1.mean && s1.mean <= s1.best);
    assert!(g1.evaluations.iter().all(|e| e.fitness <= s1.best));
    assert!(g1.evaluations[..s1.best_index]
        .iter()
        .all(|e| e.fitness < s1.best));
}

#[test]
fn a_kept_elite_carries_its_evaluation_and_a_min_fitness_is_the_worst_trial() {
    let mut p = small_problem();
    let g0 = p.first_generation();
    let s0 = p.summarize(&g0);
    let reevaluated = p.next_generation(&g0);
    p.ga.elite = ElitePolicy::Keep;
    let kept = p.next_generation(&g0);
    assert_eq!(
        kept.population, reevaluated.population,
        "breeding is the same"
    );
    let e = g0.evaluations[s0.best_index];
    assert_eq!(kept.evaluations[0].fitness, e.fitness);
    assert_eq!(kept.evaluations[0].successes, e.successes);
    assert_eq!(
        kept.evaluations[0].robot_steps, 0,
        "the kept elite is not simulated"
    );
    assert_eq!(kept.evaluations[1..], reevaluated.evaluations[1..]);
    assert_eq!(
        reevaluated.evaluations[0],
        p.evaluate_one(1, 0, &kept.population[0]),
        "re-evaluated on generation 1's own keys"
    );

    // min: the worst of the three trials; never above the mean, and below it whenever the
    // trials differ.
    let mut q = small_problem();
    q.fitness.combine = TrialCombine::Min;
    let c = g0.population[3];
    let design = c.decode();
    let keys: Vec<TrialKey> = (0..3).map(|t| q.trial_key(0, 3, t)).collect();
    let outs = run_trials(&q.world, &q.env, &design, &keys, &q.trial_options());
    let fit: Vec<f64> = outs
        .iter()
        .map(|o| trial_fitness(&q.fitness, design.sensors_off(), o))
        .collect();
    let worst = fit.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(q.evaluate_one(0, 3, &c).fitness, worst);
    assert_eq!(
        g0.evaluations[3].fitness,
        (fit[0] + fit[1] + fit[2]) / 3.0,
        "the default is the mean, summed in trial order"
    );
    assert_eq!(TrialCombine::Min.combine([3.0, -1.0, 2.0]), -1.0);
    assert_eq!(TrialCombine::Mean.combine([3.0, -1.0, 2.0]), 4.0 / 3.0);
}

#[test]
fn evaluation_is_identical_on_one_and_two_threads() {
    let p = small_problem();
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let run = |n| {
        pool(n).install(|| {
            let mut g = p.first_generation();
            let mut rows = vec![p.summarize(&g)];
            for _ in 0..4 {
                g = p.next_generation(&g);
                rows.push(p.summarize(&g));
            }
            (g, rows)
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn lockstep_trials_equal_trials_run_one_by_one() {
    let cfg = ExperimentConfig::shipped();
    let w = cfg.world();
    let env = load_environment("double-ridge", &cfg).unwrap();
    for profile in ["paper", "reality-gap"] {
        let profile = cfg.noise_profile(profile).unwrap().clone();
        let opts = TrialOptions::training(&profile);
        for i in 0..40u64 {
            let s = Stream::new(i, Purpose::InitialPopulation);
            let design =
                Chromosome::from_words([s.bits(0), s.bits(1), s.bits(2), s.bits(3)]).decode();
            let keys: Vec<TrialKey> = (0..3)
                .map(|t| TrialKey {
                    seed: 9,
                    generation: i,
                    individual: 2,
                    trial: t,
                })
                .collect();
            let lockstep = hexevo::sim::trial::run_trials(&w, &env, &design, &keys, &opts);
            let single: Vec<TrialOutcome> = keys
                .iter()
                .map(|k| {
                    run_trial(
                        &w,
                        &env,
                        &design,
                        k,
                        &opts,
                        &mut Vec::new(),
                        &mut hexevo::sim::trial::NoObserver,
                    )
                })
                .collect();
            assert_eq!(lockstep, single);
            // The recorded trial ends the same way as well.
            let rec = hexevo::sim::record_trial(&w, &env, &design, &keys[0], &opts);
            assert_eq!(rec.outcome, single[0]);
            assert_eq!(rec.frames.len() as u32, single[0].steps + 1);
        }
    }
}
