//! The paper's experiments: Section IV (7 environments x 5 runs x 512 generations), a
//! Section V stand-in (the `reality-gap` profile) and the specialisation matrix, with a
//! table that sets each claim of the paper beside what hexevo measured. The runs are a
//! sweep (`super::sweep`) of one cell, so they fill every core, run on Slurm and resume.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use super::claims::{
    fresh_in, judge, measure, windows, EnvQuantities, Experiment, RunMeasure, Verdict, RANDOM_TWO,
    SINGLE_LEFT_RIDGE,
};
use super::config::{load_environment, ExperimentConfig};
use super::fsutil::write_atomic;
use super::run::RunDir;
use super::sweep::{Cell, Layout, Sweep, SweepDir};
use crate::error::{Error, Result};
use crate::ga::{Chromosome, FreshEvaluation};
use crate::sim::rng::{Purpose, Stream};
use crate::sim::{Environment, NoiseProfile, SensorKind};
use rayon::prelude::*;

mod results;
pub use results::{EnvOutcome, PaperResults, Plan, RunOutcome};

/// The paper's plan as a one-cell sweep: every (environment, seed) run with the configured
/// settings and the plan's generations and population, under `runs/<env>/seed-<k>` as
/// `paper` always wrote them.
pub fn paper_sweep(cfg: &ExperimentConfig, plan: &Plan) -> Result<Sweep> {
    let envs: Vec<Environment> = plan
        .environments
        .iter()
        .map(|n| load_environment(n, cfg))
        .collect::<Result<_>>()?;
    cfg.noise_profile(&cfg.paper_experiment.transfer_profile)?;
    let mut cell_cfg = cfg.clone();
    cell_cfg.ga.generations = plan.generations;
    cell_cfg.ga.population = plan.population;
    // The report's fresh evaluations read the cell's own numbers (`--quick` has fewer).
    cell_cfg.evaluation.trials = plan.trials;
    let cell = Cell {
        id: "paper".into(),
        values: Vec::new(),
        config: cell_cfg,
    };
    Ok(Sweep::new(
        "paper".into(),
        plan.to_toml(),
        Layout::Runs,
        Vec::new(),
        vec![cell],
        envs,
        plan.seeds.clone(),
    ))
}

/// Writes (or, for a folder of this same plan whose report is not written yet, resumes)
/// the paper's sweep folder `out`. A finished paper folder is not run again.
pub fn prepare_paper(cfg: &ExperimentConfig, plan: &Plan, out: &Path) -> Result<SweepDir> {
    let sweep = paper_sweep(cfg, plan)?;
    if out.join("report.md").exists() {
        return Err(Error::input(format!(
            "--out {}: folder is not empty (a finished paper report); give a new --out, or rewrite its report with `hexevo paper --collect {}`",
            out.display(),
            out.display()
        )));
    }
    sweep.prepare(out)?;
    SweepDir::open(out)
}

/// Reads the finished runs of the paper folder `out` and writes its reports: each run's
/// best over fresh trials, each environment's best design in the transfer profile and in
/// every environment. The folder must hold this plan's runs (same config, same `--quick`).
pub fn collect_paper(
    cfg: &ExperimentConfig,
    plan: &Plan,
    out: &Path,
    t0: Instant,
) -> Result<PaperResults> {
    let sweep = paper_sweep(cfg, plan)?;
    let dir = SweepDir::open(out)?;
    if dir.list.plan_hash != sweep.list.plan_hash {
        return Err(Error::input(format!(
            "{}: holds runs of another plan (hash {}, this one {}): give the same --quick and --config as when it was run",
            out.display(),
            dir.list.plan_hash,
            sweep.list.plan_hash
        )));
    }
    let transfer_profile = cfg
        .noise_profile(&cfg.paper_experiment.transfer_profile)?
        .clone();
    let paper_profile = cfg.noise_profile(&cfg.profile)?.clone();
    // The cell's own configuration: its fresh trials are the plan's (`--quick` has fewer).
    let cell = dir.cell_config("paper")?;
    // Each environment in its own world (its own lights and start area, if it gives any).
    let fresh = |design: &Chromosome, env: &Environment, profile: &NoiseProfile| {
        let world = cfg.in_environment(env).world();
        fresh_in(&cell, &world, env, &design.decode(), profile)
    };
    let profiles = (&paper_profile, &transfer_profile);
    let outcomes = env_outcomes(plan, &sweep, &dir, out, profiles, &fresh)?;
    let verdict = judge_runs(cfg, &cell, &sweep, &dir)?;
    let results = PaperResults {
        plan: plan.clone(),
        envs: outcomes,
        verdict,
        wall_s: t0.elapsed().as_secs_f64(),
    };
    write_reports(cfg, &results, out)?;
    Ok(results)
}

/// Per environment of the plan: its finished runs, each best over `fresh` trials in the
/// paper profile, and the environment's best design in the transfer profile and (in the
/// paper profile) in every environment.
fn env_outcomes(
    plan: &Plan,
    sweep: &Sweep,
    dir: &SweepDir,
    out: &Path,
    (paper_profile, transfer_profile): (&NoiseProfile, &NoiseProfile),
    fresh: &impl Fn(&Chromosome, &Environment, &NoiseProfile) -> FreshEvaluation,
) -> Result<Vec<EnvOutcome>> {
    let mut outcomes = Vec::new();
    for env in &sweep.envs {
        let mut runs = Vec::new();
        for t in dir.list.tasks.iter().filter(|t| t.env == env.name) {
            let dir_path = dir.run_path(t);
            let rd = RunDir::open(&dir_path)?;
            let curve = rd.curves()?;
            let last = curve
                .last()
                .cloned()
                .filter(|_| curve.len() as u32 == plan.generations);
            let (Some(last), Ok(best)) = (last, rd.best()) else {
                return Err(Error::input(format!(
                    "{}: unfinished run ({} of {} generations); finish it with `hexevo sweep task {} --index {}` or re-run the paper",
                    dir_path.display(),
                    curve.len(),
                    plan.generations,
                    out.display(),
                    t.index
                )));
            };
            let first_success = curve.iter().find(|r| r.successes > 0).map(|r| r.generation);
            runs.push(RunOutcome {
                seed: t.seed,
                dir: dir_path,
                best,
                final_fitness: last.best,
                first_success,
                fresh: fresh(&best, env, paper_profile),
                curve,
            });
        }
        // The environment's design: the highest fresh success rate, ties to the lowest seed
        // (runs are in seed order), as the claim tests define it.
        let mut best_run = 0;
        for (i, r) in runs.iter().enumerate() {
            if r.fresh.success_rate > runs[best_run].fresh.success_rate {
                best_run = i;
            }
        }
        let best = runs[best_run].best;
        outcomes.push(EnvOutcome {
            transfer: fresh(&best, env, transfer_profile),
            specialisation: sweep
                .envs
                .iter()
                .map(|other| fresh(&best, other, paper_profile))
                .collect(),
            env: env.clone(),
            runs,
            best_run,
        });
    }
    Ok(outcomes)
}

/// The claim tests on every run's measures (its design in the transfer profile and in the
/// other environments too), read from the same run folders.
fn judge_runs(
    cfg: &ExperimentConfig,
    cell: &ExperimentConfig,
    sweep: &Sweep,
    dir: &SweepDir,
) -> Result<Verdict> {
    let measures: Vec<RunMeasure> = dir
        .list
        .tasks
        .par_iter()
        .map(|t| {
            let run = dir
                .read_run(t)
                .map_err(|why| Error::input(format!("{}: {why}", dir.run_path(t).display())))?;
            let env = sweep
                .envs
                .iter()
                .find(|e| e.name == t.env)
                .expect("a plan environment");
            measure(cell, env, &sweep.envs, &run)
        })
        .collect::<Result<_>>()?;
    let experiment = Experiment {
        envs: sweep
            .envs
            .iter()
            .map(|e| {
                let mut v: Vec<&RunMeasure> = measures.iter().filter(|m| m.env == e.name).collect();
                v.sort_by_key(|m| m.seed);
                (e.name.as_str(), v)
            })
            .collect(),
    };
    Ok(judge(
        &experiment,
        cfg,
        Stream::new(cfg.evaluation.seed, Purpose::Bootstrap).child(u64::MAX),
    ))
}

fn kinds_used(c: &Chromosome) -> [u32; 3] {
    let d = c.decode();
    let mut k = [0; 3];
    for (slot, s) in d.sensors.iter().enumerate() {
        if s.enabled {
            k[SensorKind::of_slot(slot) as usize] += 1;
        }
    }
    k
}

/// One claim of the paper beside the measurement.
#[derive(Clone, Debug)]
pub struct Claim {
    /// What the paper reports.
    pub paper: String,
    /// What hexevo measured.
    pub measured: String,
    /// Whether they agree.
    pub agrees: bool,
}

/// The paper's six claims, each judged by its test (docs/replication.md, "How each claim is
/// tested") on this experiment's runs, beside the quantities the test read.
pub fn claims(cfg: &ExperimentConfig, r: &PaperResults) -> Vec<Claim> {
    let q = &r.verdict.quantities;
    let get = |n: &str| q.iter().find(|(e, _)| e == n).map(|(_, v)| v);
    let six: Vec<&(String, EnvQuantities)> = q.iter().filter(|(e, _)| e != RANDOM_TWO).collect();
    let names = |f: &dyn Fn(&EnvQuantities) -> bool| -> String {
        let v: Vec<&str> = q
            .iter()
            .filter(|(_, x)| f(x))
            .map(|(e, _)| e.as_str())
            .collect();
        if v.is_empty() {
            "none".into()
        } else {
            v.join(", ")
        }
    };
    let per = |f: &dyn Fn(&EnvQuantities) -> String| -> String {
        six.iter()
            .map(|(e, x)| format!("{e} {}", f(x)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let missing = |what: &str| format!("not judged: the plan has no {what}");
    let (by, from) = windows(r.plan.generations as usize);
    let works = cfg.evaluation.transfer_success_rate;
    let paper = [
        "Learning curves rise quickly and keep improving over 512 generations in 6 of 7 environments",
        "Random Two did not converge; the six robot environments did",
        "Evolved solutions use few sensors and none uses the IR light",
        "Single Left Ridge needed the most: 4 sensors and 5 rules",
        "On the real robot (200 steps, more noise) designs succeeded in 5 environments and failed in Single Left Ridge",
        "A design evolved for one environment fails in the others (specialisation)",
    ];
    let measured = [
        format!(
            "{} of {} rise quickly (M at half its gain by generation {by}) and keep improving (B's slope over generations {from}.. above 0 with its 95% interval): {}",
            q.iter().filter(|(_, x)| x.rises_and_improves).count(),
            q.len(),
            names(&|x| x.rises_and_improves)
        ),
        match get(RANDOM_TWO) {
            Some(r2) => format!(
                "converged runs: random-two {:.0} of {} (<= 1 asked); {} (>= 3 asked)",
                r2.converged,
                r.plan.seeds.len(),
                per(&|x| format!("{:.0}", x.converged))
            ),
            None => missing(RANDOM_TWO),
        },
        format!(
            "the six designs: {:.1} sensors on average (<= 4 asked); IR-decided steps {} (< 1% asked); IR sensors on {:.0}",
            six.iter().map(|(_, x)| x.design_sensors_on).sum::<f64>() / six.len().max(1) as f64,
            per(&|x| format!("{:.1}%", 100.0 * x.design_ir_fraction)),
            six.iter().map(|(_, x)| x.design_ir_on).sum::<f64>()
        ),
        match get(SINGLE_LEFT_RIDGE) {
            Some(_) => format!("mean sensors on over the runs' final bests: {}", per(&|x| format!("{:.1}", x.mean_sensors_on))),
            None => missing(SINGLE_LEFT_RIDGE),
        },
        match get(SINGLE_LEFT_RIDGE) {
            Some(_) => format!(
                "{} profile success of each design: {} (single-left-ridge lowest and < {:.0}%, the others >= {:.0}% asked)",
                cfg.paper_experiment.transfer_profile,
                per(&|x| format!("{:.0}%", 100.0 * x.design_transfer)),
                100.0 * works,
                100.0 * works
            ),
            None => missing(SINGLE_LEFT_RIDGE),
        },
        format!(
            "mean success in the other five environments: {} (mean < 20% asked); at home: {} (each >= {:.0}% asked)",
            per(&|x| x.design_elsewhere.map_or("-".into(), |v| format!("{:.0}%", 100.0 * v))),
            per(&|x| format!("{:.0}%", 100.0 * x.design_success)),
            100.0 * cfg.evaluation.converged_success_rate
        ),
    ];
    paper
        .iter()
        .zip(measured)
        .zip(r.verdict.holds)
        .map(|((p, m), h)| Claim {
            paper: p.to_string(),
            measured: m,
            agrees: h == Some(true),
        })
        .collect()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:.1}"))
}

/// Writes `curves.csv`, `table.csv`, `transfer.csv`, `specialisation.csv`, `claims.csv` and
/// `report.md`.
pub fn write_reports(cfg: &ExperimentConfig, r: &PaperResults, out: &Path) -> Result<()> {
    write_curves(r, out)?;
    let md_rows = write_table(cfg, r, out)?;
    write_transfer(cfg, r, out)?;
    let spec_md = write_specialisation(r, out)?;
    let claims_md = write_claims(cfg, r, out)?;
    let conv = cfg.evaluation.converged_success_rate;
    let p = &r.plan;
    let md = format!(
        "# hexevo: the paper's experiments\n\n\
         Plan: {} environments x {} seeds x {} generations, population {}, {} fresh trials per evaluation \
         (evaluation seed {}). Wall time {:.1} s.\n\n\
         ## The paper's claims beside the measurements\n\n\
         Each claim is judged by its test on these runs (seeds as listed above): `docs/replication.md` in the hexevo repository says how each is tested, and how likely each is over many seeds; every rule and number of the model is in `docs/model.md`.\n\n{claims_md}\n\
         ## Section IV: per environment\n\n\
         Converged = the run's final best succeeds in >= {:.0}% of fresh trials. Sensors t/i/u = tactile/IR/UV sensors on, summed over the runs' best designs. \
         Best = the environment's best design (highest fresh success rate) in its own world; transfer = the same design in the `{}` profile.\n\n\
         | environment | final best (mean ± sd) | converged | sensors on | sensors t/i/u | rules used | first success (gen) | best | transfer |\n\
         |---|---|---|---|---|---|---|---|---|\n{md_rows}\n\
         ## Specialisation: success rate of each environment's best design in every environment\n\n{spec_md}\n\
         Data: `curves.csv`, `table.csv`, `transfer.csv`, `specialisation.csv`, `claims.csv`; run folders under `runs/`.\n",
        p.environments.len(),
        p.seeds.len(),
        p.generations,
        p.population,
        p.trials,
        cfg.evaluation.seed,
        r.wall_s,
        100.0 * conv,
        cfg.paper_experiment.transfer_profile,
    );
    write_atomic(&out.join("report.md"), md.as_bytes())
}

/// Writes `curves.csv`: each environment's averaged (mean, best) curve.
fn write_curves(r: &PaperResults, out: &Path) -> Result<()> {
    let mut curves = String::from("environment,generation,mean,best\n");
    for e in &r.envs {
        for (g, (m, b)) in e.averaged_curve().iter().enumerate() {
            let _ = writeln!(curves, "{},{g},{m},{b}", e.env.name);
        }
    }
    write_atomic(&out.join("curves.csv"), curves.as_bytes())?;
    Ok(())
}

/// Writes `table.csv` (Section IV per environment) and returns the same rows for the
/// report's table.
fn write_table(cfg: &ExperimentConfig, r: &PaperResults, out: &Path) -> Result<String> {
    let conv = cfg.evaluation.converged_success_rate;
    let mut table = String::from(
        "environment,runs,final_best_mean,final_best_sd,converged,sensors_on_mean,tactile_on,ir_on,uv_on,rules_used_mean,first_success_mean,best_seed,best_success_rate,best_chromosome\n",
    );
    let mut md_rows = String::new();
    for e in &r.envs {
        let (m, sd) = e.final_fitness_stats();
        let k = e.runs.len() as f64;
        let on = e
            .runs
            .iter()
            .map(|x| x.best.sensors_on() as f64)
            .sum::<f64>()
            / k;
        let mut kinds = [0; 3];
        for x in &e.runs {
            let u = kinds_used(&x.best);
            for i in 0..3 {
                kinds[i] += u[i];
            }
        }
        let firsts: Vec<f64> = e
            .runs
            .iter()
            .filter_map(|x| x.first_success.map(f64::from))
            .collect();
        let first = (!firsts.is_empty()).then(|| firsts.iter().sum::<f64>() / firsts.len() as f64);
        let b = e.best();
        let _ = writeln!(
            table,
            "{},{},{m},{sd},{},{on},{},{},{},{},{},{},{},{}",
            e.env.name,
            e.runs.len(),
            e.converged(conv),
            kinds[0],
            kinds[1],
            kinds[2],
            on + 1.0,
            opt(first),
            b.seed,
            b.fresh.success_rate,
            b.best
        );
        let _ = writeln!(
            md_rows,
            "| {} | {m:.0} ± {sd:.0} | {}/{} | {on:.1} | {}/{}/{} | {:.1} | {} | {:.0}% | {:.0}% |",
            e.env.name,
            e.converged(conv),
            e.runs.len(),
            kinds[0],
            kinds[1],
            kinds[2],
            on + 1.0,
            first.map_or("never".into(), |f| format!("{f:.1}")),
            100.0 * b.fresh.success_rate,
            100.0 * e.transfer.success_rate
        );
    }
    write_atomic(&out.join("table.csv"), table.as_bytes())?;
    Ok(md_rows)
}

/// Writes `transfer.csv`: each environment's best design in the transfer profile.
fn write_transfer(cfg: &ExperimentConfig, r: &PaperResults, out: &Path) -> Result<()> {
    let mut transfer = String::from(
        "environment,profile,trials,successes,success_rate,mean_steps_to_goal,mean_fitness\n",
    );
    for e in &r.envs {
        let t = &e.transfer;
        let _ = writeln!(
            transfer,
            "{},{},{},{},{},{},{}",
            e.env.name,
            cfg.paper_experiment.transfer_profile,
            t.trials,
            t.successes,
            t.success_rate,
            opt(t.mean_steps_to_goal),
            t.mean_fitness
        );
    }
    write_atomic(&out.join("transfer.csv"), transfer.as_bytes())?;
    Ok(())
}

/// Writes `specialisation.csv` and returns the same matrix for the report.
fn write_specialisation(r: &PaperResults, out: &Path) -> Result<String> {
    let names: Vec<&str> = r.envs.iter().map(|e| e.env.name.as_str()).collect();
    let mut spec = format!("design_from,{}\n", names.join(","));
    let mut spec_md = format!(
        "| design from \\ tested in | {} |\n|---|{}\n",
        names.join(" | "),
        "---|".repeat(names.len())
    );
    for e in &r.envs {
        let rates: Vec<String> = e
            .specialisation
            .iter()
            .map(|s| s.success_rate.to_string())
            .collect();
        let _ = writeln!(spec, "{},{}", e.env.name, rates.join(","));
        let pct: Vec<String> = e
            .specialisation
            .iter()
            .map(|s| format!("{:.0}%", 100.0 * s.success_rate))
            .collect();
        let _ = writeln!(spec_md, "| {} | {} |", e.env.name, pct.join(" | "));
    }
    write_atomic(&out.join("specialisation.csv"), spec.as_bytes())?;
    Ok(spec_md)
}

/// Writes `claims.csv` and returns the same table for the report.
fn write_claims(cfg: &ExperimentConfig, r: &PaperResults, out: &Path) -> Result<String> {
    let cl = claims(cfg, r);
    let mut claims_csv = String::from("claim,paper,measured,agrees\n");
    let mut claims_md =
        String::from("| # | the paper reports | hexevo measured | agrees |\n|---|---|---|---|\n");
    for (i, c) in cl.iter().enumerate() {
        let _ = writeln!(
            claims_csv,
            "{},{},{},{}",
            i + 1,
            csv_field(&c.paper),
            csv_field(&c.measured),
            c.agrees
        );
        let _ = writeln!(
            claims_md,
            "| {} | {} | {} | {} |",
            i + 1,
            c.paper,
            c.measured,
            if c.agrees { "yes" } else { "no" }
        );
    }
    write_atomic(&out.join("claims.csv"), claims_csv.as_bytes())?;
    Ok(claims_md)
}

/// Appends a Figures section that embeds `names` (PNG files in `out`) to `out/report.md`.
pub fn append_figures(out: &Path, names: &[String]) -> Result<()> {
    let p = out.join("report.md");
    let mut md = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
    md.push_str("\n## Figures\n\n");
    for n in names {
        let caption = match n.as_str() {
            "curves.png" => "Learning curves: mean and best fitness per generation, averaged over the runs",
            "fig6.png" => "Each environment's best design: its sensors and paths over fresh trials (cf. Fig. 6)",
            "fig7.png" => "The first environment's best design in the training world and in the reality-gap world (cf. Fig. 7)",
            _ => n.as_str(),
        };
        md.push_str(&format!("![{caption}]({n})\n\n"));
    }
    if !names.iter().any(|n| n == "fig6.png") {
        md.push_str(
            "Fig. 6 and Fig. 7 were skipped: no GPU adapter (see the warning on stderr).\n",
        );
    }
    write_atomic(&p, md.as_bytes())
}
