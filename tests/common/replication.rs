//! Checks that a search study's report quotes its data: every cell of the findings table
//! (the confirmation) is `claims.csv`'s probability and interval, and every row of the
//! selection table is `search.csv`'s. Used on `--quick` output (tests/study.rs) and on the
//! shipped docs/replication.md once it is a v2 report.

use std::path::Path;

/// A CSV as `(header, records)`, read strictly (every record as long as the header).
pub fn csv_table(p: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| {
            x.unwrap_or_else(|e| panic!("{}: {e}", p.display()))
                .iter()
                .map(String::from)
                .collect()
        })
        .collect();
    (header, rows)
}

/// The cells of the markdown table whose header line starts with `header`, after the first
/// line that starts with `section`: `(header cells, rows of cells)`.
pub fn md_table(md: &str, section: &str, header: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let from = md
        .find(section)
        .unwrap_or_else(|| panic!("no section {section:?}"));
    let lines: Vec<&str> = md[from..].lines().collect();
    let h = lines
        .iter()
        .position(|l| l.starts_with(header))
        .unwrap_or_else(|| panic!("no table {header:?} in {section:?}"));
    let cells = |l: &str| -> Vec<String> {
        l.trim()
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().to_string())
            .collect()
    };
    let rows = lines[h + 2..]
        .iter()
        .take_while(|l| l.starts_with('|'))
        .map(|l| cells(l))
        .collect();
    (cells(lines[h]), rows)
}

/// A probability and its interval as the report writes them: `12% [3%, 30%]`.
fn cell_text(p: &str, lo: &str, hi: &str) -> String {
    let pc = |x: &str| format!("{:.0}%", 100.0 * x.parse::<f64>().unwrap());
    format!("{} [{}, {}]", pc(p), pc(lo), pc(hi))
}

/// Every disagreement between the report `md` and the tables in `data` (empty: none).
pub fn mismatches(md: &str, data: &Path) -> Vec<String> {
    let mut bad = Vec::new();
    let (h, rows) = csv_table(&data.join("claims.csv"));
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (head, table) = md_table(md, "## Findings", "| # | claim |");
    let mut seen = 0;
    for row in &table {
        let Ok(k) = row[0].parse::<usize>() else {
            continue;
        };
        for (c, world) in head.iter().enumerate().skip(2) {
            let want = rows
                .iter()
                .find(|r| {
                    r[col("stage")] == "confirmation"
                        && &r[col("world")] == world
                        && r[col("claim")] == k.to_string()
                })
                .map(|r| cell_text(&r[col("probability")], &r[col("lo95")], &r[col("hi95")]));
            let got = row[c].replace("**", "").replace(" (robust)", "");
            seen += 1;
            if want.as_deref() != Some(got.as_str()) {
                bad.push(format!(
                    "findings, claim {k}, {world}: report {got:?}, claims.csv {want:?}"
                ));
            }
        }
    }
    if seen < 12 {
        bad.push(format!("findings: {seen} cells, expected at least 12"));
    }
    let (h, rows) = csv_table(&data.join("search.csv"));
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (_, table) = md_table(md, "## The selection", "| setting |");
    let sel: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| r[col("stage")] == "selection")
        .collect();
    if sel.len() != table.len() {
        bad.push(format!(
            "selection: {} rows in the report, {} in search.csv",
            table.len(),
            sel.len()
        ));
    }
    for (row, r) in table.iter().zip(sel) {
        let id = row[0].trim_matches('`');
        if id != r[col("setting")]
            || row[2] != r[col("reproduced")]
            || row[3] != format!("{:.2}", r[col("sum")].parse::<f64>().unwrap())
        {
            bad.push(format!(
                "selection row {id}: report {row:?}, search.csv {r:?}"
            ));
        }
    }
    bad
}
