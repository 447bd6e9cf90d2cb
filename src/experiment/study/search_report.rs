//! The search study's report (`report.md`) and its data (`claims.csv`, `quantities.csv`,
//! `sensitivity.csv`, `search.csv`, `calibrated.toml`, the plan), every table written with
//! the `csv` crate so any CSV reader reads it, and every number the report quotes taken
//! from those tables' values (tests/docs.rs checks that the shipped docs agree with them).
//!
//! Findings are the confirmation's probabilities with their intervals; search and screen
//! figures are labelled "screen" wherever they appear, never presented as findings.

use std::fmt::Write as _;
use std::path::Path;

use super::choice::Setting;
use super::search::{interval_label, Judged, SearchResults};
use super::v1::{how_tested, influence, machine, pct, WorldResult};
use crate::error::{Error, Result};
use crate::experiment::claims::{CLAIMS, REPRODUCES, RESCORE_EVERY, SUPPLEMENTARY};
use crate::experiment::fsutil::write_atomic;

/// The commit the binary was built from (build.rs).
pub const COMMIT: &str = env!("HEXEVO_COMMIT");

/// The data files of a search study, in the order the report lists them.
pub const DATA_FILES: [&str; 8] = [
    "plan.toml",
    "claims.csv",
    "supplementary.csv",
    "true_curve.csv",
    "quantities.csv",
    "sensitivity.csv",
    "search.csv",
    "calibrated.toml",
];

/// A world's plain-words name in the report.
pub fn world_name(r: &SearchResults, s: &Setting) -> &'static str {
    if s.values.is_empty() {
        "default"
    } else if *s == r.study.origin() {
        "origin"
    } else if *s == r.winner {
        "winner"
    } else {
        "setting"
    }
}

/// Whether a probability reproduces (>= 0.5) and, with its interval, robustly (lower end
/// >= 0.5).
pub fn verdict(p: Option<f64>, i: Option<(f64, f64)>) -> &'static str {
    match (p, i) {
        (Some(p), Some((lo, _))) if p >= REPRODUCES && lo >= REPRODUCES => "reproduces robustly",
        (Some(p), _) if p >= REPRODUCES => "reproduces",
        (Some(_), _) => "does not reproduce",
        _ => "n/a",
    }
}

/// Claims reproduced robustly (interval's lower end >= 0.5).
pub fn robust(w: &WorldResult) -> usize {
    (0..6)
        .filter(|&k| {
            verdict(w.probs.probability[k], w.intervals.and_then(|i| i[k])) == "reproduces robustly"
        })
        .count()
}

fn num(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v:.4}"))
}

fn cell(w: &WorldResult, k: usize) -> String {
    let p = w.probs.probability[k];
    let i = w.intervals.and_then(|i| i[k]);
    let text = format!("{} {}", pct(p), interval_label(&w.intervals, k));
    match verdict(p, i) {
        "reproduces robustly" => format!("**{text}** (robust)"),
        "reproduces" => format!("**{text}**"),
        _ => text,
    }
}

fn csv_bytes(header: &[&str], rows: &[Vec<String>]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| Error::Io(format!("writing a CSV table: {e}"));
    w.write_record(header).map_err(io)?;
    for r in rows {
        w.write_record(r).map_err(io)?;
    }
    w.into_inner()
        .map_err(|e| Error::Io(format!("writing a CSV table: {e}")))
}

/// Every world the study judged, with its stage: the screen, each rung, the selection, the
/// confirmation.
fn all_judged(r: &SearchResults) -> Vec<&Judged> {
    r.screen
        .iter()
        .chain(r.rungs.iter().flatten())
        .chain(&r.selection)
        .chain(&r.confirmation)
        .collect()
}

/// The data tables, as `(file name, bytes)`.
pub fn data(r: &SearchResults) -> Result<Vec<(&'static str, Vec<u8>)>> {
    let mut claims = Vec::new();
    let mut quantities = Vec::new();
    for j in all_judged(r) {
        let w = &j.world;
        for k in 0..6 {
            let i = w.intervals.and_then(|i| i[k]);
            claims.push(vec![
                j.stage.clone(),
                world_name(r, &w.setting).to_string(),
                w.setting.id(),
                w.seeds.clone(),
                (k + 1).to_string(),
                num(w.probs.probability[k]),
                num(i.map(|i| i.0)),
                num(i.map(|i| i.1)),
                verdict(w.probs.probability[k], i).to_string(),
            ]);
        }
        if j.stage == "confirmation" || j.stage == "selection" {
            for (env, qs) in &w.probs.quantities {
                for (name, s) in qs {
                    quantities.push(vec![
                        j.stage.clone(),
                        w.setting.id(),
                        w.seeds.clone(),
                        env.clone(),
                        name.to_string(),
                        format!("{:.6}", s.plain),
                        format!("{:.6}", s.mean),
                        format!("{:.6}", s.lo),
                        format!("{:.6}", s.hi),
                    ]);
                }
            }
        }
    }
    let mut supplementary = Vec::new();
    let mut true_curve = Vec::new();
    for j in &r.confirmation {
        let w = &j.world;
        for (k, (name, _)) in SUPPLEMENTARY.iter().enumerate() {
            supplementary.push(vec![
                j.stage.clone(),
                world_name(r, &w.setting).to_string(),
                w.setting.id(),
                w.seeds.clone(),
                name.to_string(),
                num(w.probs.supplementary[k]),
            ]);
        }
        for c in &w.true_curves {
            let row = |g: String, v: &[f64; 3]| {
                vec![
                    j.stage.clone(),
                    w.setting.id(),
                    w.seeds.clone(),
                    c.env.clone(),
                    g,
                    format!("{:.4}", v[0]),
                    format!("{:.4}", v[1]),
                    format!("{:.4}", v[2]),
                ]
            };
            for (g, v) in &c.points {
                true_curve.push(row(g.to_string(), v));
            }
            true_curve.push(row("slope".into(), &c.slope));
        }
    }
    let origin = &r.screen[1].world;
    let mut sensitivity = Vec::new();
    for j in &r.screen {
        let w = &j.world;
        let (choice, value) = match w.setting.values.as_slice() {
            [] => ("random_two_layout".to_string(), "shipped (2)".to_string()),
            [_] => ("origin".to_string(), String::new()),
            v => {
                let (k, x) = v
                    .iter()
                    .find(|(k, _)| *k != "random_two_layout")
                    .expect("one choice alone over the origin");
                (k.to_string(), x.to_string())
            }
        };
        let tag = r
            .study
            .plan
            .choices
            .iter()
            .find(|c| c.key == choice)
            .map_or("", |c| c.tag);
        let mut row = vec![
            choice,
            value,
            tag.to_string(),
            w.setting.id(),
            w.seeds.clone(),
        ];
        row.extend((0..6).map(|k| num(w.probs.probability[k])));
        row.push(w.probs.reproduced().to_string());
        row.push(format!("{:.4}", influence(&w.probs, &origin.probs)));
        sensitivity.push(row);
    }
    let mut search = Vec::new();
    for j in r.rungs.iter().flatten().chain(&r.selection) {
        let w = &j.world;
        let mut row = vec![
            j.stage.clone(),
            w.setting.id(),
            w.seeds.clone(),
            w.probs.reproduced().to_string(),
            format!("{:.4}", w.probs.total()),
        ];
        row.extend((0..6).map(|k| num(w.probs.probability[k])));
        row.push(if j.kept { "yes" } else { "no" }.to_string());
        search.push(row);
    }
    let claims_csv = csv_bytes(
        &[
            "stage",
            "world",
            "setting",
            "seeds",
            "claim",
            "probability",
            "lo95",
            "hi95",
            "verdict",
        ],
        &claims,
    )?;
    let sup_csv = csv_bytes(
        &[
            "stage",
            "world",
            "setting",
            "seeds",
            "reading",
            "probability",
        ],
        &supplementary,
    )?;
    let tc_csv = csv_bytes(
        &[
            "stage",
            "setting",
            "seeds",
            "environment",
            "generation",
            "mean",
            "lo95",
            "hi95",
        ],
        &true_curve,
    )?;
    let q_csv = csv_bytes(
        &[
            "stage",
            "setting",
            "seeds",
            "environment",
            "quantity",
            "plain",
            "mean",
            "lo95",
            "hi95",
        ],
        &quantities,
    )?;
    let s_csv = csv_bytes(
        &[
            "choice",
            "value",
            "tag",
            "setting",
            "seeds",
            "claim_1",
            "claim_2",
            "claim_3",
            "claim_4",
            "claim_5",
            "claim_6",
            "reproduced",
            "influence",
        ],
        &sensitivity,
    )?;
    let search_csv = csv_bytes(
        &[
            "stage",
            "setting",
            "seeds",
            "reproduced",
            "sum",
            "claim_1",
            "claim_2",
            "claim_3",
            "claim_4",
            "claim_5",
            "claim_6",
            "kept",
        ],
        &search,
    )?;
    Ok(vec![
        ("plan.toml", r.study.file.text.clone().into_bytes()),
        ("claims.csv", claims_csv),
        ("supplementary.csv", sup_csv),
        ("true_curve.csv", tc_csv),
        ("quantities.csv", q_csv),
        ("sensitivity.csv", s_csv),
        ("search.csv", search_csv),
        ("calibrated.toml", calibrated_toml(r).into_bytes()),
    ])
}

/// The winner as a configuration file: its keys over the base world, with why.
pub fn calibrated_toml(r: &SearchResults) -> String {
    let mut s = format!(
        "# hexevo: the replication study's winner (plan {}, SHA-256 {}),\n# chosen on the selection seeds {}, confirmed on seeds {}.\n# {}: {}.\n",
        r.study.file.origin,
        r.study.file.sha256,
        r.study.plan.selection.label(),
        r.study.plan.confirmation.label(),
        if r.adopted { "Adopted as the default" } else { "Not adopted: the default stays" },
        r.adoption
    );
    let _ = writeln!(s, "# setting: {}", r.winner.id());
    let table = r.winner.table(&r.study.file.base_config);
    s.push_str(&toml::to_string(&table).expect("a table serialises"));
    if let Some(seed) = r.winner.layout() {
        let _ = writeln!(
            s,
            "# random-two: `hexevo envs generate --seed {seed}` (the plan's layout rule)"
        );
    }
    s
}

/// Writes `report.md` and the data files into `out`.
pub fn write_search_report(
    r: &SearchResults,
    out: &Path,
    figures: &[(String, String)],
) -> Result<()> {
    for (name, bytes) in data(r)? {
        write_atomic(&out.join(name), &bytes)?;
    }
    write_atomic(&out.join("report.md"), report(r, figures).as_bytes())
}

/// The report's text (`figures`: `(caption, path relative to the report)`).
pub fn report(r: &SearchResults, figures: &[(String, String)]) -> String {
    let st = &r.study;
    let p = &st.plan;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# hexevo replication study {}{}\n",
        st.file.name,
        if st.quick {
            " (--quick: a structure check, not a result)"
        } else {
            ""
        }
    );
    let _ = writeln!(
        md,
        "Which of the paper's six claims hold in hexevo's world, how likely, and whether another world should be the default. \
         Made by `hexevo study {} --out DIR` from the plan `{}` (SHA-256 `{}`), committed before any of its runs; the binary was built at commit `{}`.\n",
        st.file.origin, st.file.origin, st.file.sha256, COMMIT
    );
    let _ = writeln!(
        md,
        "Compute: {} runs, {:.3e} robot-steps, {:.0} s of wall time in the runs' sweeps, on {} with {} threads.\n",
        r.runs,
        r.robot_steps as f64,
        r.wall_s,
        machine(),
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    md.push_str("## The worlds\n\n");
    let _ = writeln!(
        md,
        "- **default**: the shipped configuration (`assets/experiment.toml`, straight step s = 3, the world v1's calibration chose); its random-two is `envs generate --seed 2`.\n\
         - **origin**: the default with random-two chosen by the plan's rule: `envs generate --seed {}`, the first seed from {} whose shortest footprint path is >= {}x the straight line (this one: {:.2}x).\n\
         - **winner**: the search's best on the selection seeds: `{}`.\n\
         - v1's base, the *original s = 5 world* (`--config original`), is not part of this study.\n",
        st.layout, p.random_two.from, p.random_two.min_detour, st.layout_detour, r.winner.id()
    );
    let conf: Vec<&WorldResult> = r.confirmation.iter().map(|j| &j.world).collect();
    let _ = writeln!(
        md,
        "## Findings: the confirmation (seeds {}, fresh evaluation trials seed {}, fresh bootstrap draws)\n",
        p.confirmation.label(),
        p.confirmation.evaluation_seed
    );
    let _ = writeln!(
        md,
        "Each cell: the claim's probability and its 95% interval; **bold**: it reproduces (>= {:.0}%); (robust): the interval's lower end is >= {:.0}% too.\n",
        100.0 * REPRODUCES,
        100.0 * REPRODUCES
    );
    md.push_str("| # | claim |");
    for w in &conf {
        let _ = write!(md, " {} |", world_name(r, &w.setting));
    }
    md.push_str("\n|---|---|");
    md.push_str(&"---|".repeat(conf.len()));
    md.push('\n');
    for (k, claim) in CLAIMS.iter().enumerate() {
        let _ = write!(md, "| {} | {claim} |", k + 1);
        for w in &conf {
            let _ = write!(md, " {} |", cell(w, k));
        }
        md.push('\n');
    }
    md.push_str("| | claims reproduced |");
    for w in &conf {
        let _ = write!(md, " {} |", w.probs.reproduced());
    }
    md.push_str("\n| | reproduced robustly |");
    for w in &conf {
        let _ = write!(md, " {} |", robust(w));
    }
    md.push_str("\n\n");
    let _ = writeln!(
        md,
        "**Adoption** (the plan's rule: strictly more claims than the default on these seeds, and each added claim's lower end above the default's probability): {}: {}.\n",
        if r.adopted { "the winner replaces the default" } else { "the default stays" },
        r.adoption
    );
    let (curves, others): (Vec<_>, Vec<_>) =
        figures.iter().partition(|f| f.1.contains("true-curves"));
    for (caption, path) in others {
        let _ = writeln!(md, "![{caption}]({path})\n");
    }
    supplementary_section(&mut md, r, &conf);
    for (caption, path) in curves {
        let _ = writeln!(md, "![{caption}]({path})\n");
    }
    md.push_str(&how_tested());
    let _ = writeln!(
        md,
        "**Intervals.** A probability is itself an estimate from N seeds per environment. Its 95% interval: each environment's N runs resampled with replacement {} times, the probability recomputed from {} experiments on each resample, and the 2.5% and 97.5% quantiles taken (about {} judged experiments per world). A claim *reproduces* at probability >= {:.0}%, and *reproduces robustly* when its interval's lower end is >= {:.0}% as well.\n",
        p.resamples,
        p.interval_experiments,
        p.resamples * p.interval_experiments,
        100.0 * REPRODUCES,
        100.0 * REPRODUCES
    );

    let sel = &p.selection;
    let _ = writeln!(
        md,
        "## The selection (seeds {}, evaluation seed {})\n\nThe search's last settings on seeds no other stage used; the best by the objective (claims reproduced, then the sum of the probabilities) is the winner.\n",
        sel.label(),
        sel.evaluation_seed
    );
    table_of(&mut md, r.selection.iter().map(|j| &j.world), true);

    md.push_str("## The search (screen: seeds of the search only, not findings)\n\n");
    let _ = writeln!(
        md,
        "Successive halving over the grid of the [chosen] choices: rung 0 had {} settings (the origin, {} values alone, the rest drawn from the grid); each rung adds seeds and keeps the best. Screen figures are maxima over many settings on few seeds; only the confirmation above is a finding.\n",
        r.rungs.first().map_or(0, Vec::len),
        p.choices
            .iter()
            .filter(|c| c.calibratable())
            .map(|c| c.values.len() - 1)
            .sum::<usize>()
    );
    for (k, rung) in r.rungs.iter().enumerate() {
        let _ = writeln!(
            md,
            "### Rung {k}: seeds {}..{}, {} settings, {} kept (screen)\n",
            p.search.from,
            p.rungs[k].to,
            rung.len(),
            rung.iter().filter(|j| j.kept).count()
        );
        table_of(&mut md, rung.iter().map(|j| &j.world), false);
    }

    let _ = writeln!(
        md,
        "## Sensitivity (screen, seeds {}): each value alone over the origin\n\nInfluence: the sum over claims of the change in probability from the origin on the same seeds. [paper] values are screened, never searched or adopted.\n",
        p.screen.label()
    );
    let origin = &r.screen[1].world;
    md.push_str("| choice | tag | value | claim 1 | claim 2 | claim 3 | claim 4 | claim 5 | claim 6 | influence |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for j in &r.screen {
        let w = &j.world;
        let (choice, tag, value) = match w.setting.values.as_slice() {
            [] => (
                "random-two's layout".to_string(),
                "[chosen]",
                "shipped (seed 2)".to_string(),
            ),
            [_] => ("(origin)".to_string(), "", String::new()),
            v => {
                let (k, x) = v
                    .iter()
                    .find(|(k, _)| *k != "random_two_layout")
                    .expect("a choice");
                let c = p
                    .choices
                    .iter()
                    .find(|c| c.key == *k)
                    .expect("a plan choice");
                (
                    c.label.to_string(),
                    c.tag,
                    format!("{x} (default {})", c.default),
                )
            }
        };
        let _ = write!(md, "| {choice} | {tag} | {value} |");
        for k in 0..6 {
            let _ = write!(md, " {} |", pct(w.probs.probability[k]));
        }
        let _ = writeln!(md, " {:.2} |", influence(&w.probs, &origin.probs));
    }
    md.push('\n');

    md.push_str("## The quantities behind the claims (confirmation)\n\n");
    for w in &conf {
        let _ = writeln!(
            md,
            "### {} (`{}`), seeds {}\n\nPer environment, the plain first-5-seeds value and the 95% interval over the bootstrap experiments.\n",
            world_name(r, &w.setting),
            w.setting.id(),
            w.seeds
        );
        md.push_str("| environment | converged (of 5) | half gain (gen) | B slope | mean sensors on | design success | on the robot | success elsewhere |\n|---|---|---|---|---|---|---|---|\n");
        for (env, qs) in &w.probs.quantities {
            let get = |n: &str| qs.iter().find(|q| q.0 == n).map(|q| q.1);
            let f = |n: &str, pctg: bool| {
                get(n).map_or("-".to_string(), |s| {
                    if s.plain.is_nan() {
                        "-".into()
                    } else if pctg {
                        format!(
                            "{:.0}% [{:.0}%, {:.0}%]",
                            100.0 * s.plain,
                            100.0 * s.lo,
                            100.0 * s.hi
                        )
                    } else {
                        format!("{:.2} [{:.2}, {:.2}]", s.plain, s.lo, s.hi)
                    }
                })
            };
            let _ = writeln!(
                md,
                "| {env} | {} | {} | {} | {} | {} | {} | {} |",
                f("converged_of_5", false),
                f("half_gain_generation", false),
                f("best_slope", false),
                f("mean_sensors_on", false),
                f("design_success", true),
                f("design_transfer_success", true),
                f("design_success_elsewhere", true)
            );
        }
        md.push('\n');
    }

    md.push_str("## Data\n\nEverything above is in `replication/` beside this file, as small text files:\n\n");
    for f in DATA_FILES {
        let what = match f {
            "plan.toml" => "the plan, byte for byte (its SHA-256 is above)",
            "claims.csv" => "every world of every stage: each claim's probability, its interval and the verdict",
            "quantities.csv" => "the quantities behind the claims, per environment, for the selection and the confirmation",
            "sensitivity.csv" => "the screen: each value alone over the origin",
            "search.csv" => "every setting the search and the selection ranked: stage, seeds, score, kept",
            "supplementary.csv" => "the supplementary readings (claim 1 on the true curve, claim 4 with ties counted, claim 6 in reality-gap) of each confirmation world",
            "true_curve.csv" => "the true learning curve of each confirmation world, per environment: every 16th generation's best re-scored on fresh trials, its mean and 95% band",
            "calibrated.toml" => "the winner as a configuration file, with the adoption decision",
            _ => "a table of the study",
        };
        let _ = writeln!(md, "- `{f}`: {what}.");
    }
    md
}

/// A table of worlds: setting, seeds, claims reproduced, sum, the six probabilities (with
/// intervals when `intervals`).
fn table_of<'a>(md: &mut String, worlds: impl Iterator<Item = &'a WorldResult>, intervals: bool) {
    md.push_str("| setting | seeds | reproduced | sum | claim 1 | claim 2 | claim 3 | claim 4 | claim 5 | claim 6 |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for w in worlds {
        let _ = write!(
            md,
            "| `{}` | {} | {} | {:.2} |",
            w.setting.id(),
            w.seeds,
            w.probs.reproduced(),
            w.probs.total()
        );
        for k in 0..6 {
            if intervals {
                let _ = write!(md, " {} |", cell(w, k));
            } else {
                let _ = write!(md, " {} |", pct(w.probs.probability[k]));
            }
        }
        md.push('\n');
    }
    md.push('\n');
}

/// The supplementary readings and the true learning curve on the confirmation seeds.
fn supplementary_section(md: &mut String, r: &SearchResults, conf: &[&WorldResult]) {
    let _ = writeln!(
        md,
        "## Supplementary readings (confirmation seeds; not verdicts)\n\n\
         The fixed tests above stay the verdicts. Beside them, three readings of what a test measures, from the same bootstrap experiments (probability that each holds):\n"
    );
    md.push_str("| reading | what it measures |");
    for w in conf {
        let _ = write!(md, " {} |", world_name(r, &w.setting));
    }
    md.push_str("\n|---|---|");
    md.push_str(&"---|".repeat(conf.len()));
    md.push('\n');
    for (k, (name, what)) in SUPPLEMENTARY.iter().enumerate() {
        let _ = write!(md, "| {name} | {what} |");
        for w in conf {
            let _ = write!(md, " {} |", pct(w.probs.supplementary[k]));
        }
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "\n### The true learning curve\n\n\
         Every {RESCORE_EVERY}th generation's best (and the last) re-scored on the stage's fresh evaluation trials: mean over the seeds with its 95% band, per environment, and the second-half slope (fitness per generation, mean of the runs' least-squares slopes, 95% interval). Claim 1's fixed test reads `B`, the best of 256 noisy 3-trial means, whose slope is largely the noise of that maximum.\n"
    );
    for w in conf {
        let _ = writeln!(
            md,
            "**{}** (`{}`), seeds {}:\n",
            world_name(r, &w.setting),
            w.setting.id(),
            w.seeds
        );
        let Some(first) = w.true_curves.first() else {
            continue;
        };
        let n = first.points.len();
        // Five columns: the first, three between, the last.
        let cols: Vec<usize> = if n <= 5 {
            (0..n).collect()
        } else {
            (0..5).map(|i| i * (n - 1) / 4).collect()
        };
        md.push_str("| environment |");
        for &i in &cols {
            let _ = write!(md, " gen {} |", first.points[i].0);
        }
        md.push_str(" slope, 2nd half |\n|---|");
        md.push_str(&"---|".repeat(cols.len() + 1));
        md.push('\n');
        for c in &w.true_curves {
            let _ = write!(md, "| {} |", c.env);
            for &i in &cols {
                let v = c.points.get(i).map_or([f64::NAN; 3], |p| p.1);
                let _ = write!(md, " {:.0} [{:.0}, {:.0}] |", v[0], v[1], v[2]);
            }
            let _ = writeln!(
                md,
                " {:.2} [{:.2}, {:.2}] |",
                c.slope[0], c.slope[1], c.slope[2]
            );
        }
        md.push('\n');
    }
}
