//! `hexevo trace`: how a generation of a run was bred, in words or JSON: the headless
//! form of the studio's generation view (the same trace of the GA's own breeding code).

use std::path::PathBuf;

use clap::Args;

use super::args::print_json;
use crate::error::{Error, Result};
use crate::experiment::run::problem as problem_of;
use crate::experiment::RunDir;

/// `hexevo trace`.
#[derive(Debug, Args)]
pub struct TraceArgs {
    /// A run folder.
    #[arg(long, value_name = "DIR")]
    pub run: PathBuf,
    /// The generation whose breeding is shown (1.., bred from the one before).
    #[arg(long, value_name = "G")]
    pub generation: u32,
    /// The children shown (1..population-1; default: all), comma-separated.
    #[arg(long, value_name = "K,...", value_delimiter = ',')]
    pub child: Vec<usize>,
    /// Print JSON lines: the generation first, then one line per child.
    #[arg(long)]
    pub json: bool,
}

#[derive(serde::Serialize)]
struct Head {
    generation: u32,
    bred_from: u32,
    elite: usize,
    elite_fitness: f64,
    wheel_total: f64,
    gait_rate: f64,
    other_rate: f64,
}

#[derive(serde::Serialize)]
struct ChildLine<'a> {
    child: usize,
    draws: [f64; 2],
    parents: [usize; 2],
    parent_fitness: [f64; 2],
    cuts: &'a [usize],
    mutated: &'a [usize],
    chromosome: String,
}

/// Runs `hexevo trace`.
pub fn run(a: TraceArgs) -> Result<()> {
    let rd = RunDir::open(&a.run)?;
    let done = rd.curves()?.len() as u32;
    if a.generation == 0 || a.generation >= done {
        return Err(Error::input(format!(
            "--generation {}: expected 1..={} (generation 0 is random, not bred; the run has {done} generations done)",
            a.generation,
            done.saturating_sub(1)
        )));
    }
    let problem = problem_of(&rd.inputs()?)?;
    let n = problem.ga.population;
    if let Some(k) = a.child.iter().find(|&&k| k == 0 || k >= n) {
        return Err(Error::input(format!(
            "--child {k}: expected 1..={} (child 0 is the elite, copied, not bred)",
            n - 1
        )));
    }
    let t = problem
        .trace_generation(a.generation)
        .expect("generation >= 1 is bred");
    let fit = |i: usize| t.prev.evaluations[i].fitness;
    let tr = &t.trace;
    let head = Head {
        generation: tr.generation,
        bred_from: tr.generation - 1,
        elite: tr.elite,
        elite_fitness: fit(tr.elite),
        wheel_total: tr.wheel_total,
        gait_rate: tr.gait_rate,
        other_rate: tr.other_rate,
    };
    if a.json {
        print_json(&head);
    } else {
        outln!(
            "generation {} bred from {}: elite #{} (fitness {:.1}) carried over as #0; wheel total {:.1}; mutation rates gait {}, other {}",
            head.generation, head.bred_from, head.elite, head.elite_fitness, head.wheel_total, head.gait_rate, head.other_rate
        );
    }
    for c in tr
        .children
        .iter()
        .filter(|c| a.child.is_empty() || a.child.contains(&c.child))
    {
        if a.json {
            print_json(&ChildLine {
                child: c.child,
                draws: c.draws,
                parents: c.parents,
                parent_fitness: c.parents.map(fit),
                cuts: &c.cuts,
                mutated: &c.mutated,
                chromosome: c.result.to_string(),
            });
        } else {
            let flips: Vec<String> = c.mutated.iter().map(usize::to_string).collect();
            outln!(
                "child {}: parents #{} (draw {:.4}) and #{} (draw {:.4}); cuts {:?}; mutated bits [{}]; {}",
                c.child,
                c.parents[0],
                c.draws[0],
                c.parents[1],
                c.draws[1],
                c.cuts,
                flips.join(", "),
                c.result
            );
        }
    }
    Ok(())
}
