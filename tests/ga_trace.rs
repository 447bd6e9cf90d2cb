//! The GA's breeding trace (what the generation view shows) is the breeding of the run: the
//! traced children are the run's children bit for bit, and each trace's draws, parents,
//! cuts and flips explain its child.

use hexevo::experiment::{load_environment, ExperimentConfig};
use hexevo::ga::chromosome::fields;
use hexevo::ga::evolution::best_index;
use hexevo::ga::operators::{mask_of_cuts, Roulette};
use hexevo::ga::{Chromosome, ElitePolicy, Generation, Problem, BITS};

fn problem(seed: u64, elite: ElitePolicy) -> Problem {
    let mut cfg = ExperimentConfig::shipped();
    cfg.ga.population = 20;
    cfg.ga.elite = elite;
    let env = load_environment("double-ridge", &cfg).unwrap();
    Problem {
        world: cfg.world(),
        env,
        profile: cfg.noise_profile("paper").unwrap().clone(),
        fitness: cfg.fitness.clone(),
        ga: cfg.ga.clone(),
        trials: 3,
        seed,
    }
}

/// Checks generation `next` against the trace of its breeding from `prev`, for several
/// children; returns how many bits the traced children had flipped.
fn check_generation(p: &Problem, prev: &Generation, next: &Generation) -> usize {
    let n = p.ga.population;
    let asked = [1, 2, 5, 11, n - 1];
    let t = p.breed_traced(prev, next.index, &asked);
    assert_eq!(t.generation, next.index);
    let fitness: Vec<f64> = prev.evaluations.iter().map(|e| e.fitness).collect();
    assert_eq!(t.elite, best_index(&fitness));
    assert_eq!(next.population[0], prev.population[t.elite], "the elite");
    assert_eq!(t.other_rate, p.mutation_rate_after(prev));
    assert_eq!(t.gait_rate, p.ga.gait_mutation);
    let wheel = Roulette::new(&fitness);
    assert_eq!(t.wheel_total, wheel.total());
    assert_eq!(t.children.len(), asked.len());
    let mut flips = 0;
    for (c, &k) in t.children.iter().zip(&asked) {
        assert_eq!(c.child, k);
        // The traced child is the run's child, bit for bit.
        assert_eq!(
            c.result, next.population[k],
            "child {k} of generation {}",
            t.generation
        );
        // And the trace explains it: the draws pick the parents on the wheel ...
        for i in 0..2 {
            assert!((0.0..1.0).contains(&c.draws[i]));
            assert_eq!(c.parents[i], wheel.pick(c.draws[i]));
        }
        // ... the cuts lie inside their fields and splice the parents ...
        for (f, &cut) in fields().iter().zip(&c.cuts) {
            assert!(
                (1..f.len()).contains(&cut),
                "cut {cut} of a {}-bit field",
                f.len()
            );
        }
        let [a, b] = c.parents.map(|i| prev.population[i]);
        assert_eq!(
            c.crossed,
            Chromosome::splice(&a, &b, &mask_of_cuts(&c.cuts))
        );
        // ... and the child is that with exactly the flipped bits changed.
        let mut m = c.crossed;
        for &bit in &c.mutated {
            assert!(bit < BITS);
            m.flip(bit);
        }
        assert_eq!(m, c.result);
        assert!(c.mutated.windows(2).all(|w| w[0] < w[1]));
        flips += c.mutated.len();
    }
    // Children outside 1..n are not traced (0 is the elite, copied, not bred).
    let none = p.breed_traced(prev, next.index, &[0, n, n + 5]);
    assert!(none.children.is_empty());
    flips
}

#[test]
fn traced_children_are_the_runs_children_bit_for_bit() {
    for (seed, elite) in [(3, ElitePolicy::Reevaluate), (8, ElitePolicy::Keep)] {
        let p = problem(seed, elite);
        let mut prev = p.first_generation();
        let mut flips = 0;
        for _ in 0..4 {
            let next = p.next_generation(&prev);
            flips += check_generation(&p, &prev, &next);
            prev = next;
        }
        // Mutation happened in the traced children (0.06 and 0.01 per bit of 212).
        assert!(flips > 0, "seed {seed}: no flipped bit traced");
    }
}

/// A generation evolved again from generation 0 is the run's generation (so the view can
/// trace a generation of a finished run); on one thread as on several.
#[test]
fn regenerate_gives_the_runs_generation() {
    let p = problem(5, ElitePolicy::Reevaluate);
    let mut g = p.first_generation();
    for _ in 0..3 {
        g = p.next_generation(&g);
    }
    assert_eq!(p.regenerate(3), g);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    assert_eq!(one.install(|| p.regenerate(3)), g);
    assert_eq!(p.regenerate(0), p.first_generation());
}

/// A trace from the run's kept generations (the generation view's, after the run offered
/// each generation it made) is the trace from generation 0, for both elite policies, and
/// evolves again only the generations after the nearest kept one.
#[test]
fn a_trace_from_kept_generations_is_the_trace_from_generation_0() {
    use std::sync::Mutex;

    use hexevo::ga::Snapshots;

    for elite in [ElitePolicy::Reevaluate, ElitePolicy::Keep] {
        let p = problem(9, elite);
        // The run, offering each generation as the studio's worker does.
        let kept = Mutex::new(Snapshots::new(4));
        let mut g = p.first_generation();
        kept.lock().unwrap().offer(&g);
        let mut run = vec![g.clone()];
        for _ in 0..10 {
            g = p.next_generation(&g);
            kept.lock().unwrap().offer(&g);
            run.push(g.clone());
        }
        assert_eq!(kept.lock().unwrap().indices(), vec![0, 4, 8, 9, 10]);
        for t in [1, 6, 9, 10, 11] {
            assert_eq!(
                p.trace_generation_from(&kept, t),
                p.trace_generation(t),
                "generation {t}, {elite:?}"
            );
        }
        assert_eq!(p.regenerate_from(&kept, 7), run[7]);
        // The regeneration offered what it made on the spacing; nothing older off it.
        assert_eq!(kept.lock().unwrap().indices(), vec![0, 4, 8, 9, 10]);
        assert!(p.trace_generation_from(&kept, 0).is_none());
        // With nothing kept it starts from generation 0 and keeps its spacing on the way.
        let empty = Mutex::new(Snapshots::new(4));
        assert_eq!(p.regenerate_from(&empty, 9), run[9]);
        assert_eq!(empty.lock().unwrap().indices(), vec![0, 4, 8, 9]);
    }
}
