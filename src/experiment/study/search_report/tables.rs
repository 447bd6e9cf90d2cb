//! The study's data files, one function per table, each written with the `csv` crate.

use std::fmt::Write as _;

use super::cells::{num, verdict, world_name};
use crate::error::{Error, Result};
use crate::experiment::claims::SUPPLEMENTARY;
use crate::experiment::study::search::{Judged, SearchResults};
use crate::experiment::study::v1::influence;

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
    Ok(vec![
        ("plan.toml", r.study.file.text.clone().into_bytes()),
        ("claims.csv", claims_csv(r)?),
        ("supplementary.csv", supplementary_csv(r)?),
        ("true_curve.csv", true_curve_csv(r)?),
        ("quantities.csv", quantities_csv(r)?),
        ("sensitivity.csv", sensitivity_csv(r)?),
        ("search.csv", search_csv(r)?),
        ("calibrated.toml", calibrated_toml(r).into_bytes()),
    ])
}

/// `claims.csv`: every world of every stage, each claim's probability, interval, verdict.
fn claims_csv(r: &SearchResults) -> Result<Vec<u8>> {
    let mut claims = Vec::new();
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
    }
    csv_bytes(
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
    )
}

/// `quantities.csv`: the quantities behind the claims, for the selection and the confirmation.
fn quantities_csv(r: &SearchResults) -> Result<Vec<u8>> {
    let mut quantities = Vec::new();
    for j in all_judged(r) {
        let w = &j.world;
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
    csv_bytes(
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
    )
}

/// `supplementary.csv`: the supplementary readings of each confirmation world.
fn supplementary_csv(r: &SearchResults) -> Result<Vec<u8>> {
    let mut supplementary = Vec::new();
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
    }
    csv_bytes(
        &[
            "stage",
            "world",
            "setting",
            "seeds",
            "reading",
            "probability",
        ],
        &supplementary,
    )
}

/// `true_curve.csv`: each confirmation world's true learning curve, per environment.
fn true_curve_csv(r: &SearchResults) -> Result<Vec<u8>> {
    let mut true_curve = Vec::new();
    for j in &r.confirmation {
        let w = &j.world;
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
    csv_bytes(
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
    )
}

/// `sensitivity.csv`: the screen, each value alone over the origin.
fn sensitivity_csv(r: &SearchResults) -> Result<Vec<u8>> {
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
    csv_bytes(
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
    )
}

/// `search.csv`: every setting the search and the selection ranked.
fn search_csv(r: &SearchResults) -> Result<Vec<u8>> {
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
    csv_bytes(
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
    )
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
