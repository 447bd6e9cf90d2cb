//! Unit tests of `claims`.

use super::judge::{mean, resampled_mean_quantile};
use super::*;
use crate::experiment::config::ExperimentConfig;
use crate::ga::Chromosome;
use crate::sim::rng::{Purpose, Stream};

#[test]
fn the_selected_quantile_is_the_sorted_ones() {
    // Selection finds the same order statistic a full sort would (the value the study
    // quoted before selection replaced the sort).
    let v = [3.0, -1.5, 7.25, 0.0, 2.0];
    for seed in 0..20 {
        let st = Stream::new(seed, Purpose::Bootstrap);
        let mut all: Vec<f64> = (0..SLOPE_RESAMPLES as u64)
            .map(|b| {
                let s = st.child(b);
                mean((0..5).map(|j| v[s.below(j, 5) as usize]))
            })
            .collect();
        all.sort_by(f64::total_cmp);
        for p in [0.0, 0.025, 0.5, 0.975, 1.0] {
            let got = resampled_mean_quantile(&v, st, p);
            assert_eq!(
                got.to_bits(),
                quantile(&all, p).to_bits(),
                "seed {seed}, p {p}"
            );
        }
    }
}

fn run(env: &str, seed: u64, slope_up: bool, success: f64, on: u32) -> RunMeasure {
    let g = 512;
    let mean_curve: Vec<f64> = (0..g)
        .map(|i| 8000.0 + 4000.0 * (1.0 - (-(i as f64) / 10.0).exp()))
        .collect();
    let best_curve: Vec<f64> = (0..g)
        .map(|i| 11000.0 + if slope_up { i as f64 } else { -(i as f64) })
        .collect();
    RunMeasure {
        env: env.into(),
        seed,
        best_slope: slope(&best_curve, 256),
        mean_curve,
        best_curve,
        best: Chromosome::from_words([0; 4]),
        sensors_on: on,
        ir_on: 0,
        own_success: success,
        ir_step_fraction: 0.0,
        transfer_success: if env == SINGLE_LEFT_RIDGE { 0.2 } else { 0.9 },
        elsewhere: if env == RANDOM_TWO {
            vec![]
        } else {
            vec![("x".into(), 0.05); 5]
        },
        elsewhere_transfer: if env == RANDOM_TWO {
            vec![]
        } else {
            vec![("x".into(), 0.02); 5]
        },
        rescored: (0..g)
            .step_by(RESCORE_EVERY)
            .chain([g - 1])
            .map(|i| {
                (
                    i as u32,
                    9000.0 + if slope_up { i as f64 } else { -(i as f64) },
                )
            })
            .collect(),
    }
}

const ENVS: [&str; 7] = [
    "central-mountain",
    SINGLE_LEFT_RIDGE,
    "single-right-ridge",
    "double-ridge",
    "random-one",
    RANDOM_TWO,
    "random-three",
];

fn paper_like() -> Vec<RunMeasure> {
    let mut v = Vec::new();
    for e in ENVS {
        for seed in 1..=6 {
            let r2 = e == RANDOM_TWO;
            v.push(run(
                e,
                seed,
                !r2,
                if r2 { 0.1 } else { 0.95 },
                if e == SINGLE_LEFT_RIDGE { 4 } else { 2 },
            ));
        }
    }
    v
}

fn pool(v: &[RunMeasure]) -> Pool<'_> {
    ENVS.iter()
        .map(|e| (*e, v.iter().filter(|r| r.env == *e).collect()))
        .collect()
}

#[test]
fn the_supplementary_readings_hold_in_a_paper_like_world_and_each_can_fail() {
    let cfg = ExperimentConfig::shipped();
    let st = Stream::new(1, Purpose::Bootstrap);
    let v = paper_like();
    assert_eq!(
        judge(&plain(&pool(&v)), &cfg, st).supplementary,
        [Some(true); 3]
    );
    assert_eq!(
        bootstrap(&pool(&v), &cfg, 20, 7).supplementary,
        [Some(1.0); 3]
    );
    // The intervals' judgements leave them out.
    assert_eq!(
        judge_with(&plain(&pool(&v)), &cfg, st, false).supplementary,
        [None; 3]
    );
    let with = |f: &dyn Fn(&mut RunMeasure)| {
        let mut w = paper_like();
        w.iter_mut().for_each(f);
        let j = judge(&plain(&pool(&w)), &cfg, st);
        (j.holds, j.supplementary)
    };
    // The true curve falls in one more environment: the fixed claim 1 still holds (it
    // reads B), the true-curve reading does not.
    let (h, s) = with(&|r| {
        if r.env == "central-mountain" {
            r.rescored
                .iter_mut()
                .for_each(|p| p.1 = 9000.0 - p.0 as f64);
        }
    });
    assert_eq!((h[0], s[0]), (Some(true), Some(false)));
    // A tie on sensors: claim 4 (strictly) fails, the tie-counting reading holds.
    let (h, s) = with(&|r| {
        if r.env == "random-one" {
            r.sensors_on = 4
        }
    });
    assert_eq!((h[3], s[1]), (Some(false), Some(true)));
    // Designs that work elsewhere in reality-gap only: claim 6 holds, its reality-gap
    // reading does not.
    let (h, s) = with(&|r| r.elsewhere_transfer.iter_mut().for_each(|e| e.1 = 0.5));
    assert_eq!((h[5], s[2]), (Some(true), Some(false)));
}

#[test]
fn verdicts_alone_are_the_full_judgements_verdicts() {
    // The verdicts-only judgement skips claim 1's slope interval where no verdict reads
    // it; every verdict stays the full judgement's, with rising and falling slopes, a
    // curve that rises late and mixed runs.
    let cfg = ExperimentConfig::shipped();
    type Change = Box<dyn Fn(&mut RunMeasure)>;
    let worlds: Vec<Change> = vec![
        Box::new(|_| {}),
        Box::new(|r| r.best_slope = -r.best_slope),
        Box::new(|r| {
            if r.seed % 2 == 0 {
                r.best_slope *= -2.0
            }
        }),
        Box::new(|r| {
            let n = r.mean_curve.len();
            for (i, m) in r.mean_curve.iter_mut().enumerate() {
                *m = 8000.0 + 4000.0 * i as f64 / n as f64; // rises late
            }
        }),
    ];
    for (w, change) in worlds.iter().enumerate() {
        let mut v = paper_like();
        v.iter_mut().for_each(change);
        for seed in 0..5 {
            let st = Stream::new(seed, Purpose::Bootstrap);
            let x = plain(&pool(&v));
            assert_eq!(
                judge_with(&x, &cfg, st, false).holds,
                judge(&x, &cfg, st).holds,
                "world {w}, stream {seed}"
            );
        }
    }
}

#[test]
fn a_run_measure_round_trips_through_json_exactly() {
    let mut r = run("central-mountain", 3, true, 0.95, 2);
    r.mean_curve[7] = 0.1 + 0.2;
    r.best = Chromosome::from_words([0x0123_4567_89ab_cdef, 42, 7, 1]);
    let back: RunMeasure = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
    assert_eq!(back, r);
    assert_eq!(back.mean_curve[7].to_bits(), (0.1f64 + 0.2).to_bits());
}

#[test]
fn the_least_squares_slope_is_exact_on_a_line() {
    let y: Vec<f64> = (0..512).map(|i| 3.0 + 0.5 * i as f64).collect();
    assert!((slope(&y, 256) - 0.5).abs() < 1e-12);
    assert_eq!(windows(512), (51, 256));
}

#[test]
fn a_world_like_the_papers_reproduces_every_claim_and_each_test_can_fail() {
    let cfg = ExperimentConfig::shipped();
    let mut v = paper_like();
    let p = bootstrap(&pool(&v), &cfg, 50, 7);
    assert_eq!(p.plain, [Some(true); 6]);
    assert_eq!(p.probability, [Some(1.0); 6]);
    // Each claim's test, broken one at a time by the data it reads.
    let break_one = |k: usize, f: &dyn Fn(&mut RunMeasure)| {
        let mut w = paper_like();
        w.iter_mut().for_each(f);
        let j = judge(&plain(&pool(&w)), &cfg, Stream::new(1, Purpose::Bootstrap));
        assert_eq!(j.holds[k], Some(false), "claim {}", k + 1);
        for (i, h) in j.holds.iter().enumerate() {
            if i != k {
                assert_eq!(*h, Some(true), "claim {} while breaking {}", i + 1, k + 1);
            }
        }
    };
    break_one(0, &|r| {
        if r.env == "central-mountain" {
            r.best_slope = -1.0
        }
    });
    break_one(1, &|r| {
        if r.env == RANDOM_TWO && r.seed <= 2 {
            r.own_success = 0.9
        }
    });
    break_one(2, &|r| {
        if r.env == "double-ridge" {
            r.ir_step_fraction = 0.02
        }
    });
    break_one(3, &|r| {
        if r.env == "random-one" {
            r.sensors_on = 4
        }
    });
    break_one(4, &|r| {
        if r.env == SINGLE_LEFT_RIDGE {
            r.transfer_success = 0.6
        }
    });
    break_one(5, &|r| {
        r.elsewhere.iter_mut().for_each(|e| e.1 = 0.5);
    });
    // A quantity follows its runs.
    v[0].own_success = 0.0;
    v[1].own_success = 0.0;
    let q = bootstrap(&pool(&v), &cfg, 50, 7);
    assert_ne!(q.quantities[0].1[0].1.plain, p.quantities[0].1[0].1.plain);
}

#[test]
fn the_environments_design_is_the_best_fresh_success_ties_to_the_lowest_seed() {
    let a = run("x", 3, true, 0.9, 1);
    let b = run("x", 1, true, 0.9, 2);
    let c = run("x", 2, true, 0.5, 3);
    assert_eq!(design_of(&[&a, &b, &c]).seed, 1);
    assert_eq!(design_of(&[&c, &a]).seed, 3);
}

#[test]
fn the_bootstrap_does_not_depend_on_threads() {
    let cfg = ExperimentConfig::shipped();
    let v = paper_like();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let a = one.install(|| bootstrap(&pool(&v), &cfg, 64, 3));
    let b = bootstrap(&pool(&v), &cfg, 64, 3);
    assert_eq!(a.probability, b.probability);
    assert_eq!(format!("{:?}", a.quantities), format!("{:?}", b.quantities));
}
