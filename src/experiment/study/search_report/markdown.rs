//! The report's markdown text, one function per section, in the report's order.

use std::fmt::Write as _;

use super::cells::{cell, robust, world_name, COMMIT, DATA_FILES};
use crate::experiment::claims::{CLAIMS, REPRODUCES, RESCORE_EVERY, SUPPLEMENTARY};
use crate::experiment::study::search::SearchResults;
use crate::experiment::study::v1::{how_tested, influence, machine, pct, WorldResult};

/// The report's text (`figures`: `(caption, path relative to the report)`).
pub fn report(r: &SearchResults, figures: &[(String, String)]) -> String {
    let mut md = String::new();
    heading(&mut md, r);
    worlds(&mut md, r);
    let conf: Vec<&WorldResult> = r.confirmation.iter().map(|j| &j.world).collect();
    findings(&mut md, r, &conf);
    let (curves, others): (Vec<_>, Vec<_>) =
        figures.iter().partition(|f| f.1.contains("true-curves"));
    for (caption, path) in others {
        let _ = writeln!(md, "![{caption}]({path})\n");
    }
    supplementary_section(&mut md, r, &conf);
    for (caption, path) in curves {
        let _ = writeln!(md, "![{caption}]({path})\n");
    }
    intervals(&mut md, r);
    selection(&mut md, r);
    search(&mut md, r);
    sensitivity(&mut md, r);
    quantities(&mut md, r, &conf);
    data_list(&mut md);
    md
}

/// The title, what the study is and how it was made, and its compute.
fn heading(md: &mut String, r: &SearchResults) {
    let st = &r.study;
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
}

/// The three worlds the study compares.
fn worlds(md: &mut String, r: &SearchResults) {
    let st = &r.study;
    let p = &st.plan;
    md.push_str("## The worlds\n\n");
    let _ = writeln!(
        md,
        "- **default**: the shipped configuration (`assets/experiment.toml`, straight step s = 3, the world v1's calibration chose); its random-two is `envs generate --seed 2`.\n\
         - **origin**: the default with random-two chosen by the plan's rule: `envs generate --seed {}`, the first seed from {} whose shortest footprint path is >= {}x the straight line (this one: {:.2}x).\n\
         - **winner**: the search's best on the selection seeds: `{}`.\n\
         - v1's base, the *original s = 5 world* (`--config original`), is not part of this study.\n",
        st.layout, p.random_two.from, p.random_two.min_detour, st.layout_detour, r.winner.id()
    );
}

/// The findings: the confirmation's table of claims and the adoption decision.
fn findings(md: &mut String, r: &SearchResults, conf: &[&WorldResult]) {
    let p = &r.study.plan;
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
    for w in conf {
        let _ = write!(md, " {} |", world_name(r, &w.setting));
    }
    md.push_str("\n|---|---|");
    md.push_str(&"---|".repeat(conf.len()));
    md.push('\n');
    for (k, claim) in CLAIMS.iter().enumerate() {
        let _ = write!(md, "| {} | {claim} |", k + 1);
        for w in conf {
            let _ = write!(md, " {} |", cell(w, k));
        }
        md.push('\n');
    }
    md.push_str("| | claims reproduced |");
    for w in conf {
        let _ = write!(md, " {} |", w.probs.reproduced());
    }
    md.push_str("\n| | reproduced robustly |");
    for w in conf {
        let _ = write!(md, " {} |", robust(w));
    }
    md.push_str("\n\n");
    let _ = writeln!(
        md,
        "**Adoption** (the plan's rule: strictly more claims than the default on these seeds, and each added claim's lower end above the default's probability): {}: {}.\n",
        if r.adopted { "the winner replaces the default" } else { "the default stays" },
        r.adoption
    );
}

/// How the claims are tested, and what the intervals are.
fn intervals(md: &mut String, r: &SearchResults) {
    let p = &r.study.plan;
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
}

/// The selection stage's table.
fn selection(md: &mut String, r: &SearchResults) {
    let p = &r.study.plan;
    let sel = &p.selection;
    let _ = writeln!(
        md,
        "## The selection (seeds {}, evaluation seed {})\n\nThe search's last settings on seeds no other stage used; the best by the objective (claims reproduced, then the sum of the probabilities) is the winner.\n",
        sel.label(),
        sel.evaluation_seed
    );
    table_of(md, r.selection.iter().map(|j| &j.world), true);
}

/// The search: successive halving, one table per rung (screen).
fn search(md: &mut String, r: &SearchResults) {
    let p = &r.study.plan;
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
        table_of(md, rung.iter().map(|j| &j.world), false);
    }
}

/// The sensitivity screen: each value alone over the origin.
fn sensitivity(md: &mut String, r: &SearchResults) {
    let p = &r.study.plan;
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
}

/// The quantities behind the claims, per confirmation world and environment.
fn quantities(md: &mut String, r: &SearchResults, conf: &[&WorldResult]) {
    md.push_str("## The quantities behind the claims (confirmation)\n\n");
    for w in conf {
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
}

/// The list of data files beside the report.
fn data_list(md: &mut String) {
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
