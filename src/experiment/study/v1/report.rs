//! The v1 study's report: `report.md`, its CSVs and `calibrated.toml`.

use std::fmt::Write as _;
use std::path::Path;

use super::{influence, StudyPlan, StudyResults, WorldResult};
use crate::error::Result;
use crate::experiment::claims::{CLAIMS, REPRODUCES};
use crate::experiment::fsutil::write_atomic;
use crate::experiment::study::choice::Setting;

/// The CPU the report was written on (Linux's `/proc/cpuinfo`), for the compute line.
pub(in crate::experiment::study) fn machine() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|m| m.trim().to_string())
        })
        .unwrap_or_else(|| "an unknown CPU".into())
}

pub(in crate::experiment::study) fn pct(p: Option<f64>) -> String {
    p.map_or("n/a".into(), |p| format!("{:.0}%", 100.0 * p))
}

fn mark(p: Option<f64>) -> String {
    match p {
        Some(v) if v >= REPRODUCES => format!("**{}**", pct(p)),
        _ => pct(p),
    }
}

pub(in crate::experiment::study) fn yes(h: Option<bool>) -> &'static str {
    match h {
        Some(true) => "holds",
        Some(false) => "fails",
        None => "n/a",
    }
}

fn value_label(plan: &StudyPlan, s: &Setting) -> String {
    if s.values.is_empty() {
        return "the defaults".into();
    }
    s.values
        .iter()
        .map(|(k, v)| format!("{k} = {v} (default {})", plan.choice(k).default))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The calibrated world as a configuration file (`assets/profiles/calibrated.toml`): its
/// values tagged `[calibrated]` with the study's reason for each.
pub fn calibrated_toml(r: &StudyResults) -> String {
    let c = &r.calibrated;
    let mut s = String::from(
        "# hexevo: the calibrated world, chosen by the replication study (`hexevo study`,\n\
         # docs/replication.md). Use it with `--config calibrated` (or this file).\n\
         # Tag [calibrated]: set by the study; it changes no [paper] value.\n",
    );
    let _ = writeln!(
        s,
        "# Chosen on seeds {} (claims reproduced: {} of 6; the defaults: {}), confirmed on fresh\n# seeds {} (calibrated {} of 6, defaults {} of 6).",
        c.seeds,
        c.probs.reproduced(),
        r.default.probs.reproduced(),
        r.calibrated_fresh.seeds,
        r.calibrated_fresh.probs.reproduced(),
        r.default_fresh.probs.reproduced()
    );
    if c.setting.values.is_empty() {
        s.push_str("# No setting tried reproduced more claims than the defaults: the calibrated world is the\n# default world.\n");
        return s;
    }
    for (k, v) in &c.setting.values {
        let screen = r.screen.iter().find(|w| w.setting.values == vec![(*k, *v)]);
        let why = screen.map_or(String::new(), |w| {
            let moved: Vec<String> = (0..6)
                .filter(|&i| {
                    (w.probs.probability[i].unwrap_or(0.0)
                        - r.default_screen.probs.probability[i].unwrap_or(0.0))
                    .abs()
                        >= 0.005
                })
                .map(|i| {
                    format!(
                        "claim {} {} -> {}",
                        i + 1,
                        pct(r.default_screen.probs.probability[i]),
                        pct(w.probs.probability[i])
                    )
                })
                .collect();
            format!(
                "alone on seeds {}: {}",
                w.seeds,
                if moved.is_empty() {
                    "no claim moved".into()
                } else {
                    moved.join(", ")
                }
            )
        });
        let _ = writeln!(
            s,
            "# {k} = {v} [calibrated] (default {}): {why}",
            r.plan.choice(k).default
        );
    }
    let body = toml::to_string(&c.setting.table(&r.plan.base_config)).expect("a table serialises");
    s.push_str(&body);
    s
}

/// Writes `report.md` and its CSVs into `out`; `figures` are the PNG files (relative to
/// `out`) the report embeds.
pub fn write_report(r: &StudyResults, out: &Path, figures: &StudyFigures) -> Result<()> {
    let worlds = headline_worlds(r);
    // claims.csv: every world setting judged.
    let mut all: Vec<(&str, &WorldResult)> = worlds.to_vec();
    all.push(("defaults, screen seeds", &r.default_screen));
    all.extend(r.screen.iter().map(|w| ("screen", w)));
    all.extend(r.grid.iter().map(|w| ("grid", w)));
    all.extend(r.candidates.iter().map(|w| ("candidate", w)));
    write_atomic(&out.join("claims.csv"), claims_csv(&all).as_bytes())?;
    write_atomic(&out.join("quantities.csv"), quantities_csv(&all).as_bytes())?;
    write_atomic(&out.join("sensitivity.csv"), sensitivity_csv(r).as_bytes())?;

    let mut md = String::new();
    intro(&mut md, r)?;
    claims_section(&mut md, r, &worlds, figures);
    for (name, w) in [
        ("defaults", &r.default),
        ("calibrated world", &r.calibrated),
    ] {
        quantities_section(&mut md, name, w);
    }
    sensitivity_section(&mut md, r, figures);
    calibration_section(&mut md, r, figures);
    write_atomic(&out.join("report.md"), md.as_bytes())?;
    write_atomic(&out.join("calibrated.toml"), calibrated_toml(r).as_bytes())
}

/// The four worlds of the headline table: the defaults and the calibrated world, each on
/// seeds 1..N and on the fresh seeds.
fn headline_worlds(r: &StudyResults) -> [(&'static str, &WorldResult); 4] {
    [
        ("defaults", &r.default),
        ("defaults, fresh seeds", &r.default_fresh),
        ("calibrated", &r.calibrated),
        ("calibrated, fresh seeds", &r.calibrated_fresh),
    ]
}

/// `claims.csv`: every world setting's probability of each claim.
fn claims_csv(all: &[(&str, &WorldResult)]) -> String {
    let mut claims_csv = String::from("world,setting,seeds,claim,probability,plain_seeds_1_5\n");
    for (world, w) in all {
        for k in 0..6 {
            let _ = writeln!(
                claims_csv,
                "{world},{},{},{},{},{}",
                w.setting.id(),
                w.seeds,
                k + 1,
                w.probs.probability[k].map_or(String::new(), |v| v.to_string()),
                yes(w.probs.plain[k])
            );
        }
    }
    claims_csv
}

/// `quantities.csv`: every world setting's quantities behind the claims, per environment.
fn quantities_csv(all: &[(&str, &WorldResult)]) -> String {
    let mut q_csv = String::from("world,setting,seeds,environment,quantity,plain,mean,lo95,hi95\n");
    for (world, w) in all {
        for (env, qs) in &w.probs.quantities {
            for (name, s) in qs {
                let _ = writeln!(
                    q_csv,
                    "{world},{},{},{env},{name},{},{},{},{}",
                    w.setting.id(),
                    w.seeds,
                    s.plain,
                    s.mean,
                    s.lo,
                    s.hi
                );
            }
        }
    }
    q_csv
}

/// `sensitivity.csv`: the screen's and the grid's settings beside the defaults.
fn sensitivity_csv(r: &StudyResults) -> String {
    let p = &r.plan;
    let mut sens_csv = String::from("stage,choice,value,tag,setting,seeds,claim_1,claim_2,claim_3,claim_4,claim_5,claim_6,reproduced,influence\n");
    for (stage, w) in r
        .screen
        .iter()
        .map(|w| ("screen", w))
        .chain(r.grid.iter().map(|w| ("grid", w)))
        .chain(std::iter::once(("default", &r.default_screen)))
    {
        let (choice, value, tag) = match w.setting.values.as_slice() {
            [] => ("default".to_string(), "".to_string(), "".to_string()),
            [(k, v)] => (k.to_string(), v.to_string(), p.choice(k).tag.to_string()),
            many => (
                many.iter().map(|m| m.0).collect::<Vec<_>>().join("+"),
                many.iter()
                    .map(|m| m.1.to_string())
                    .collect::<Vec<_>>()
                    .join("+"),
                "".into(),
            ),
        };
        let probs: Vec<String> = w
            .probs
            .probability
            .iter()
            .map(|v| v.map_or(String::new(), |v| v.to_string()))
            .collect();
        let _ = writeln!(
            sens_csv,
            "{stage},{choice},{value},{tag},{},{},{},{},{}",
            w.setting.id(),
            w.seeds,
            probs.join(","),
            w.probs.reproduced(),
            influence(&w.probs, &r.default_screen.probs)
        );
    }
    sens_csv
}

/// The report's title, what a probability is, the compute line and how each claim is tested.
fn intro(md: &mut String, r: &StudyResults) -> Result<()> {
    let p = &r.plan;
    let _ = writeln!(
        md,
        "# hexevo replication study{}\n\nWhich of the paper's six claims hold in hexevo's world, how likely, and which unpublished choices decide them. \
         A claim's *probability* is the fraction of {} bootstrap experiments (5 seeds per environment, drawn with replacement from the world's seeds) in which its test holds; \
         it *reproduces* at >= {:.0}% (bold). \"seeds 1..5\" is the plain experiment the paper ran. How each claim is tested: docs/replication.md, \"How each claim is tested\".\n",
        if p.quick { " (--quick: a structure check, not a result)" } else { "" },
        p.experiments,
        100.0 * REPRODUCES
    );
    let _ = writeln!(
        md,
        "Compute: {} runs ({} generations, population {}), {:.3e} robot-steps, {:.0} s of wall time in the runs' sweeps, on {} with {} threads (each run one thread, as many at once).\n",
        r.runs,
        r.default.curves.first().map_or(0, |c| c.1.len()),
        p.config(&Setting::defaults())?.ga.population,
        r.robot_steps as f64,
        r.wall_s,
        machine(),
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    md.push_str(&how_tested());
    Ok(())
}

/// The claims in both worlds: the headline table, its figure and the findings.
fn claims_section(
    md: &mut String,
    r: &StudyResults,
    worlds: &[(&str, &WorldResult); 4],
    figures: &StudyFigures,
) {
    let p = &r.plan;
    md.push_str("## The claims in both worlds\n\n");
    let _ = writeln!(
        md,
        "The calibrated world: {}.{}\n",
        value_label(p, &r.calibrated.setting),
        if r.calibrated_wins() {
            " On the fresh seeds it reproduces strictly more claims than the defaults, so it should be the default world."
        } else {
            " On the fresh seeds it does not reproduce more claims than the defaults, so the defaults stay the default world."
        }
    );
    md.push_str("| # | claim |");
    for (name, w) in worlds {
        let _ = write!(md, " {name} ({}) | seeds 1..5 |", w.seeds);
    }
    md.push_str("\n|---|---|");
    md.push_str(&"---|---|".repeat(worlds.len()));
    md.push('\n');
    for (k, claim) in CLAIMS.iter().enumerate() {
        let _ = write!(md, "| {} | {claim} |", k + 1);
        for (_, w) in worlds {
            let plain = if w.seeds.starts_with("1..") {
                yes(w.probs.plain[k])
            } else {
                "-"
            };
            let _ = write!(md, " {} | {} |", mark(w.probs.probability[k]), plain);
        }
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "| | claims reproduced | {} | | {} | | {} | | {} | |\n",
        r.default.probs.reproduced(),
        r.default_fresh.probs.reproduced(),
        r.calibrated.probs.reproduced(),
        r.calibrated_fresh.probs.reproduced()
    );
    if let Some(f) = &figures.claims {
        let _ = writeln!(md, "![Claim probabilities in both worlds]({f})\n");
    }
    md.push_str(&findings(r));
}

/// One world's quantities behind the claims, per environment.
fn quantities_section(md: &mut String, name: &str, w: &WorldResult) {
    let _ = writeln!(
        md,
        "## The quantities behind the claims: {name}, seeds {}\n\nPer environment, the plain seeds-1..5 value and the 95% interval over the bootstrap experiments. \
         Converged: runs of 5 whose final best succeeds in >= 80% of fresh trials. Half gain: the generation at which the mean curve M reaches half its total gain (claim 1 asks <= {}). \
         B slope: fitness per generation over the second half, with the lower end of its interval over runs (claim 1 asks > 0). \
         Design: the environment's best run's final best (highest fresh success, ties to the lowest seed).\n",
        w.seeds,
        crate::experiment::claims::windows(w.curves.first().map_or(0, |c| c.1.len())).0
    );
    md.push_str("| environment | converged | half gain (gen) | B slope | mean sensors on | design sensors (IR) | IR-decided steps | design success | on the robot | success elsewhere |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for (env, qs) in &w.probs.quantities {
        let g = |n: &str| {
            qs.iter()
                .find(|q| q.0 == n)
                .map(|q| q.1)
                .expect("a quantity")
        };
        let iv = |n: &str, f: &dyn Fn(f64) -> String| {
            let s = g(n);
            if s.plain.is_nan() && s.mean.is_nan() {
                "-".to_string()
            } else {
                format!("{} [{}, {}]", f(s.plain), f(s.lo), f(s.hi))
            }
        };
        let int = |v: f64| {
            if v.is_nan() {
                "-".into()
            } else {
                format!("{v:.0}")
            }
        };
        let one = |v: f64| {
            if v.is_nan() {
                "-".into()
            } else {
                format!("{v:.1}")
            }
        };
        let two = |v: f64| {
            if v.is_nan() {
                "-".into()
            } else {
                format!("{v:.2}")
            }
        };
        let per = |v: f64| {
            if v.is_nan() {
                "-".into()
            } else {
                format!("{:.0}%", 100.0 * v)
            }
        };
        let per1 = |v: f64| {
            if v.is_nan() {
                "-".into()
            } else {
                format!("{:.1}%", 100.0 * v)
            }
        };
        let _ = writeln!(
            md,
            "| {env} | {} | {} | {} | {} | {} ({}) | {} | {} | {} | {} |",
            iv("converged_of_5", &int),
            iv("half_gain_generation", &int),
            iv("best_slope", &two),
            iv("mean_sensors_on", &one),
            iv("design_sensors_on", &int),
            int(g("design_ir_on").plain),
            iv("design_ir_step_fraction", &per1),
            iv("design_success", &per),
            iv("design_transfer_success", &per),
            iv("design_success_elsewhere", &per),
        );
    }
    md.push('\n');
}

/// Sensitivity: each choice alone, its figures, and the grid.
fn sensitivity_section(md: &mut String, r: &StudyResults, figures: &StudyFigures) {
    let p = &r.plan;
    let _ = writeln!(
        md,
        "## Sensitivity: which unpublished choices decide the claims\n\nEach choice alone at values around its default, on seeds 1..{} (the defaults on the same seeds beside them). \
         Influence: the sum over claims of the change in probability. [paper] choices are screened, never calibrated.\n",
        p.screen
    );
    md.push_str("| choice | tag | value | claim 1 | claim 2 | claim 3 | claim 4 | claim 5 | claim 6 | reproduced | influence |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    let row = |md: &mut String, label: &str, tag: &str, value: &str, w: &WorldResult| {
        let _ = write!(md, "| {label} | {tag} | {value} |");
        for k in 0..6 {
            let _ = write!(md, " {} |", mark(w.probs.probability[k]));
        }
        let _ = writeln!(
            md,
            " {} | {:.2} |",
            w.probs.reproduced(),
            influence(&w.probs, &r.default_screen.probs)
        );
    };
    row(md, "(defaults)", "", "", &r.default_screen);
    for c in &p.choices {
        for w in r.screen.iter().filter(|w| w.setting.values[0].0 == c.key) {
            row(
                md,
                c.label,
                c.tag,
                &format!("{} (default {})", w.setting.values[0].1, c.default),
                w,
            );
        }
    }
    md.push('\n');
    for (k, f) in figures.sensitivity.iter().enumerate() {
        let _ = writeln!(
            md,
            "![Claim {}: {} — choices ranked by how far they move it]({f})\n",
            k + 1,
            CLAIMS[k]
        );
    }
    if !r.grid.is_empty() {
        let _ = writeln!(
            md,
            "### The grid over the choices that moved the claims most (seeds 1..{})\n",
            p.screen
        );
        md.push_str("| setting | | | claim 1 | claim 2 | claim 3 | claim 4 | claim 5 | claim 6 | reproduced | influence |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
        for w in &r.grid {
            row(md, &w.setting.id(), "", "", w);
        }
        md.push('\n');
    }
}

/// Calibration: the candidates, the chosen world, the curves' and specialisation figures
/// and the data files.
fn calibration_section(md: &mut String, r: &StudyResults, figures: &StudyFigures) {
    let p = &r.plan;
    let _ = writeln!(
        md,
        "## Calibration\n\nThe calibratable settings that reproduce the most claims on seeds 1..{} (ties: the higher sum of probabilities), extended to seeds 1..{}:\n",
        p.screen, p.seeds
    );
    md.push_str(
        "| setting | seeds | claims reproduced | sum of probabilities |\n|---|---|---|---|\n",
    );
    for w in std::iter::once(&r.default).chain(&r.candidates) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.2} |",
            w.setting.id(),
            w.seeds,
            w.probs.reproduced(),
            w.probs.total()
        );
    }
    let _ = writeln!(
        md,
        "\nChosen: **{}**. Its file: `calibrated.toml` (shipped as `assets/profiles/calibrated.toml`).\n",
        r.calibrated.setting.id()
    );
    if let Some(f) = &figures.curves_default {
        let _ = writeln!(md, "## Learning curves\n\nMean and best fitness per generation averaged over seeds {}, with 95% bootstrap bands.\n\n![Learning curves, defaults]({f})\n", r.default.seeds);
    }
    if let Some(f) = &figures.curves_calibrated {
        let _ = writeln!(md, "![Learning curves, calibrated world]({f})\n");
    }
    if let Some(f) = &figures.specialisation {
        let _ = writeln!(md, "## Specialisation\n\nMean fresh success of each environment's runs' final bests (rows) in each robot environment (columns), seeds {}.\n\n![Specialisation heatmaps]({f})\n", r.default.seeds);
    }
    md.push_str("Data: `claims.csv` (every setting), `quantities.csv`, `sensitivity.csv`, `calibrated.toml`; run folders under `sweeps/<setting>/s<a>-<b>/`.\n");
}

/// What the numbers say, claim by claim: where it reproduces, and which choice moves it
/// most (all read from the results; nothing here is written by hand).
fn findings(r: &StudyResults) -> String {
    let mut all: Vec<&WorldResult> = vec![
        &r.default,
        &r.default_fresh,
        &r.calibrated,
        &r.calibrated_fresh,
        &r.default_screen,
    ];
    all.extend(&r.screen);
    all.extend(&r.grid);
    all.extend(&r.candidates);
    let mut md = String::from("### Findings\n\n");
    let mut never = Vec::new();
    for (k, claim) in CLAIMS.iter().enumerate() {
        let at = |w: &WorldResult| w.probs.probability[k].unwrap_or(0.0);
        let best = all
            .iter()
            .max_by(|a, b| at(a).total_cmp(&at(b)))
            .expect("at least the defaults");
        let mover = r.screen.iter().max_by(|a, b| {
            (at(a) - at(&r.default_screen))
                .abs()
                .total_cmp(&(at(b) - at(&r.default_screen)).abs())
        });
        let verdict = match (
            at(&r.default_fresh) >= REPRODUCES,
            at(&r.calibrated_fresh) >= REPRODUCES,
        ) {
            (true, true) => "reproduces in both worlds",
            (true, false) => "reproduces in the default world only",
            (false, true) => "reproduces in the calibrated world only",
            (false, false) if at(best) >= REPRODUCES => {
                "reproduces in neither world, but in a setting tried"
            }
            (false, false) => "reproduces in no world tried",
        };
        if at(best) < REPRODUCES {
            never.push(format!("{}", k + 1));
        }
        let _ = write!(
            md,
            "- **Claim {}** ({claim}): {verdict} (fresh seeds: defaults {}, calibrated {}). Highest in any setting: {} in {} (seeds {}).",
            k + 1,
            pct(Some(at(&r.default_fresh))),
            pct(Some(at(&r.calibrated_fresh))),
            pct(Some(at(best))),
            best.setting.id(),
            best.seeds
        );
        if let Some(m) = mover {
            let _ = write!(
                md,
                " The choice that moves it most alone: {} ({} -> {}).",
                m.setting.id(),
                pct(Some(at(&r.default_screen))),
                pct(Some(at(m)))
            );
        }
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "\nClaims that reproduce in no world tried: {}.\n",
        if never.is_empty() {
            "none".to_string()
        } else {
            never.join(", ")
        }
    );
    md
}

/// The claim tests, as every report states them (fixed before any result was seen).
/// The "How each claim is tested" section of a report: the definitions, the claim tests of
/// [`crate::experiment::claims::CLAIM_TESTS`] and how a probability is read.
pub(in crate::experiment::study) fn how_tested() -> String {
    use crate::experiment::claims::{CLAIM_TESTS, DESIGN_RULE};
    let mut md = format!("## How each claim is tested\n\n\
An *experiment* is what the paper ran: the 7 environments x 5 runs (seeds), 512 generations, then 100 fresh trials per evaluation. \
A run *converged* when its final best design succeeds in >= 80% of 100 fresh trials in its own environment. \
The *environment's design* is {DESIGN_RULE}. \
The *six* are the environments other than random-two (the paper's robot environments). \
`B(g)`, `M(g)`: best and mean fitness of generation g, averaged over the 5 runs.\n\n\
| # | the paper reports | the claim holds when |\n|---|---|---|\n");
    for (k, (reports, holds)) in CLAIM_TESTS.iter().enumerate() {
        let _ = writeln!(md, "| {} | {reports} | {holds} |", k + 1);
    }
    md.push_str("\n\
A claim's *probability*: from N seeds per environment, draw experiments of 5 seeds each (with replacement, per environment), judge each, and count the fraction in which the claim holds; \
the plain seeds-1..5 result is beside it. A claim *reproduces* when its probability is >= 50%. Every world setting is resampled with the same seed indices, so differences between settings are not resampling noise. \
For fewer than 512 generations (`--quick`) the windows scale: half the gain by generation n/10, the slope over n/2..n-1.\n\n");
    md
}

/// The figures a report embeds (paths relative to the study folder; `None`: not drawn).
#[derive(Clone, Debug, Default)]
pub struct StudyFigures {
    /// Claim probabilities in both worlds.
    pub claims: Option<String>,
    /// Per claim, the choices ranked by how far they move it.
    pub sensitivity: Vec<String>,
    /// Learning curves with bands, defaults.
    pub curves_default: Option<String>,
    /// Learning curves with bands, calibrated world.
    pub curves_calibrated: Option<String>,
    /// Specialisation heatmaps of both worlds.
    pub specialisation: Option<String>,
}
