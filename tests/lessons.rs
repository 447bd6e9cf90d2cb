//! Lessons, headless: `hexevo lessons` lists them, `hexevo lessons show` prints one, a bad
//! lesson file is a one-line error (exit 2), and every shipped design is what the command
//! in its lesson's `made_by` makes.

use std::path::Path;

use assert_cmd::Command;

use hexevo::experiment::lessons::{lesson, shipped_lessons, SHIPPED_LESSONS};

mod common;
use common::cli::hexevo;

fn stdout(c: &mut Command) -> String {
    let out = c.assert().success().get_output().clone();
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

#[test]
fn lessons_lists_every_shipped_lesson() {
    let text = stdout(hexevo().arg("lessons"));
    let all = shipped_lessons().expect("the shipped lessons load");
    assert!((4..=6).contains(&all.len()), "{} lessons", all.len());
    for l in &all {
        let line = text
            .lines()
            .find(|r| r.split_whitespace().next() == Some(&l.name))
            .unwrap_or_else(|| panic!("{} not listed:\n{text}", l.name));
        assert!(line.contains(&l.env) && line.contains(&l.title), "{line}");
    }
    assert_eq!(stdout(hexevo().args(["lessons", "list"])), text);
}

#[test]
fn lessons_show_prints_the_text_and_the_preset() {
    for (name, _) in SHIPPED_LESSONS {
        let l = lesson(name).expect("loads");
        let text = stdout(hexevo().args(["lessons", "show", name]));
        assert!(text.starts_with(&format!("{}\n", l.title)), "{text}");
        let first_para = l.text.split("\n\n").next().expect("a paragraph");
        assert!(text.contains(first_para), "{name}: the text is missing");
        for t in l.try_.iter().chain(&l.watch) {
            assert!(text.contains(t.as_str()), "{name}: {t:?} missing");
        }
        assert!(text.contains(&format!("Preset world: {}\n", l.env)));
        let bits = std::fs::read_to_string(format!("assets/lessons/{}", l.design_file))
            .expect("the design file");
        assert!(
            text.contains(&format!("): {}\n", bits.trim())),
            "{name}: the design's bits are not the shipped file's"
        );
        let where_ = if l.made_by.contains("--out DIR") {
            " (the design: DIR/best.txt)"
        } else {
            ""
        };
        assert!(text.contains(&format!("Made by: {}{where_}\n", l.made_by)));
        // A recipe that encodes a design in words prints that design (issue 21 item 28).
        if let Some(file) = l.made_by.strip_prefix("hexevo encode ") {
            let words = std::fs::read_to_string(format!("assets/lessons/{file}"))
                .expect("the design in words, beside the lesson");
            for line in words.lines().filter(|w| !w.trim().is_empty()) {
                assert!(
                    text.contains(&format!("    {line}\n")),
                    "{name}: {line:?} of {file} is not printed"
                );
            }
        }
    }
    // A closed pipe ends it quietly.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .args(["lessons", "show", "uv-homing"])
        .stdout(std::process::Stdio::null())
        .output()
        .expect("run");
    assert!(out.status.success());
}

/// Writes a lesson file (and a design beside it) and returns `hexevo lessons show FILE`'s
/// exit code and stderr.
fn show_file(dir: &Path, name: &str, toml: &str) -> (Option<i32>, String) {
    let p = dir.join(name);
    std::fs::write(&p, toml).expect("write");
    let out = hexevo()
        .args(["lessons", "show"])
        .arg(&p)
        .output()
        .expect("run");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn lessons_a_bad_file_is_a_one_line_error() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let bits = std::fs::read_to_string("assets/lessons/uv-homing.txt").expect("bits");
    std::fs::write(tmp.path().join("d.txt"), &bits).expect("write");
    let good = std::fs::read_to_string("assets/lessons/uv-homing.toml")
        .expect("lesson")
        .replace("\"uv-homing.txt\"", "\"d.txt\"");
    // The good file, from a folder of its own, loads (its design read beside it).
    let ok = hexevo()
        .args(["lessons", "show"])
        .arg(tmp.path().join("none.toml"))
        .output()
        .expect("run");
    assert_eq!(ok.status.code(), Some(2), "a missing file");
    std::fs::write(tmp.path().join("good.toml"), &good).expect("write");
    let text = stdout(
        hexevo()
            .args(["lessons", "show"])
            .arg(tmp.path().join("good.toml")),
    );
    assert!(text.contains(bits.trim()));

    std::fs::write(tmp.path().join("short.txt"), "0101\n").expect("write");
    let cases = [
        (
            "env.toml",
            good.replace("env = \"open\"", "env = \"moon\""),
            "field `env`",
        ),
        (
            "design.toml",
            good.replace("\"d.txt\"", "\"missing.txt\""),
            "field `design`",
        ),
        (
            "bits.toml",
            good.replace("\"d.txt\"", "\"short.txt\""),
            "field `design`",
        ),
        ("extra.toml", format!("colour = \"red\"\n{good}"), "colour"),
        (
            "notry.toml",
            good.replace("try = [", "try = [] \nignored = ["),
            "ignored",
        ),
        (
            "empty-try.toml",
            {
                let i = good.find("try = [").expect("try");
                let j = good[i..].find(']').expect("end") + i + 1;
                format!("{}try = []{}", &good[..i], &good[j..])
            },
            "field `try`",
        ),
        (
            "profile.toml",
            good.replace("env = \"open\"", "env = \"open\"\nprofile = \"lunar\""),
            "field `profile`",
        ),
        (
            "trial.toml",
            good.replace("env = \"open\"", "env = \"open\"\ntrial = 3"),
            "field `trial`",
        ),
        (
            "syntax.toml",
            good.replace("title = ", "title "),
            "syntax.toml:2:",
        ),
    ];
    for (name, toml, needle) in cases {
        let (code, err) = show_file(tmp.path(), name, &toml);
        assert_eq!(code, Some(2), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: not one line: {err}");
        assert!(
            err.contains(name) && err.contains(needle),
            "{name}: {err:?} should name the file and {needle:?}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    let out = hexevo()
        .args(["lessons", "show", "no-such-lesson"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("uv-homing") && err.lines().count() == 1,
        "{err}"
    );
}

/// Every shipped design is what its lesson's `made_by` command makes: `hexevo encode FILE`
/// prints the bits; `hexevo evolve ... --out DIR` writes them to `DIR/best.txt`.
#[test]
fn lessons_designs_are_made_by_their_commands() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut done = std::collections::HashMap::new();
    for l in shipped_lessons().expect("load") {
        let shipped = std::fs::read_to_string(format!("assets/lessons/{}", l.design_file))
            .expect("the design file");
        let made = done.entry(l.made_by.clone()).or_insert_with(|| {
            let words: Vec<&str> = l.made_by.split_whitespace().collect();
            assert_eq!(words[0], "hexevo", "{}: {}", l.name, l.made_by);
            let out_dir = tmp.path().join(&l.name);
            let args: Vec<String> = words[1..]
                .iter()
                .map(|w| match *w {
                    "DIR" => out_dir.display().to_string(),
                    w => w.to_string(),
                })
                .collect();
            // `evolve` reports its progress on stderr; only the exit status matters here.
            // Run outside the checkout: a recipe must work from any folder (issue 21 item
            // 28: the shipped design in words is embedded).
            let out = hexevo()
                .current_dir(tmp.path())
                .args(&args)
                .assert()
                .success()
                .get_output()
                .clone();
            let text = String::from_utf8(out.stdout).expect("utf-8");
            match words[1] {
                "encode" => text,
                "evolve" => {
                    assert!(words.contains(&"DIR"), "{}: --out DIR", l.made_by);
                    std::fs::read_to_string(out_dir.join("best.txt")).expect("best.txt")
                }
                other => panic!(
                    "{}: a design is made by encode or evolve, not {other}",
                    l.name
                ),
            }
        });
        assert_eq!(
            made.trim(),
            shipped.trim(),
            "{}: `{}` does not make assets/lessons/{}",
            l.name,
            l.made_by,
            l.design_file
        );
        assert_eq!(l.design.to_string(), shipped.trim());
    }
}

/// `hexevo evaluate --json`'s success count over the config's 100 fresh trials.
fn successes(bits: &str, env: &str, profile: Option<&str>) -> u64 {
    let mut c = hexevo();
    c.args(["evaluate", "--json", "--chromosome", bits, "--env", env]);
    if let Some(p) = profile {
        c.args(["--profile", p]);
    }
    let v: serde_json::Value = serde_json::from_str(&stdout(&mut c)).expect("JSON");
    assert_eq!(v["trials"], 100);
    v["successes"].as_u64().expect("successes")
}

/// What the lessons' texts say about their designs, measured as they say it is measured
/// (`hexevo evaluate`, 100 fresh trials): if the model changes, the text must too.
#[test]
fn lessons_what_the_texts_say_holds() {
    let bits = |name: &str| lesson(name).expect("lesson").design.to_string();
    let say = |name: &str, what: &str| {
        let l = lesson(name).expect("lesson");
        assert!(l.text.replace('\n', " ").contains(what), "{name}: {what:?}");
    };
    let uv = bits("uv-homing");
    assert!(
        successes(&uv, "open", None) >= 90,
        "uv-homing homes in the open"
    );
    assert_eq!(successes(&uv, "single-left-ridge", None), 0);
    say(
        "feeler-at-ridge",
        "reaches the goal in none of 100 fresh trials here",
    );

    let feeler = bits("feeler-at-ridge");
    assert_eq!(successes(&feeler, "single-left-ridge", None), 90);
    let mut d = lesson("feeler-at-ridge").expect("lesson").design.decode();
    assert_eq!(
        hexevo::sim::SensorKind::of_slot(1),
        hexevo::sim::SensorKind::Tactile
    );
    assert!(d.sensors[1].enabled, "slot 1 (front-right feeler) is on");
    d.sensors[1].enabled = false;
    let off = hexevo::ga::Chromosome::encode(&d).to_string();
    assert_eq!(successes(&off, "single-left-ridge", None), 0);
    say(
        "feeler-at-ridge",
        "in none of 100 fresh trials; with it, in 90 of 100",
    );

    let cm = bits("wrong-world");
    assert_eq!(successes(&cm, "central-mountain", None), 100);
    assert_eq!(successes(&cm, "double-ridge", None), 11);
    say("wrong-world", "100 of 100");
    say("wrong-world", "in 11 of 100");
    assert_eq!(successes(&cm, "central-mountain", Some("reality-gap")), 63);
    say("reality-gap", "in 63 of 100");

    let dr = bits("double-ridge-evolved");
    assert_eq!(successes(&dr, "double-ridge", None), 60);
    say("double-ridge-evolved", "60 of 100");
    let on: Vec<usize> = (0..12)
        .filter(|&s| {
            lesson("double-ridge-evolved")
                .expect("l")
                .design
                .decode()
                .sensors[s]
                .enabled
        })
        .collect();
    assert_eq!(on.len(), 5, "{on:?}");
    say("double-ridge-evolved", "switched on 5");
}

/// "How the feeler appeared" (issue 22 item 6): every number and step its text quotes is
/// the run's own, re-measured from the run its `made_by` makes: the line of descent of its
/// design takes the feeler at generation 76 (#216, bred from #5 and #252 by crossover, the
/// enable field from #5), #252 reaches the goal in none of 100 fresh trials, #216 in 89 of
/// 100 and in none without its feeler; the line keeps it from there on; its bit goes back to
/// generation 0's #2.
#[test]
fn lessons_the_feelers_history_is_the_runs() {
    use hexevo::experiment::history;
    use hexevo::experiment::lineage::{resolve, Lineage};
    let l = lesson("feeler-appeared").expect("lesson");
    let say = |what: &str| {
        assert!(l.text.replace('\n', " ").contains(what), "{what:?}");
    };
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path().join("run");
    let args: Vec<String> = l
        .made_by
        .split_whitespace()
        .skip(1)
        .map(|w| {
            if w == "DIR" {
                dir.display().to_string()
            } else {
                w.to_string()
            }
        })
        .collect();
    hexevo().args(&args).assert().success();
    let rd = hexevo::experiment::RunDir::open(&dir).expect("the run");
    assert_eq!(
        rd.best().unwrap(),
        l.design,
        "the lesson's design is the run's best"
    );
    let h = history::read_dir(&rd, &mut |_, _| panic!("the run has its history")).unwrap();
    let lin = Lineage::of(&h, resolve(&h.pedigree, None, None).unwrap());
    let step = &lin.line[76];
    assert_eq!(step.individual.index, 216);
    assert_eq!(step.parents, [5, 252]);
    assert_eq!(step.from, Some(252), "the line comes from #252");
    assert_eq!(step.birth, "bred");
    assert!(step.mutated_bits.iter().all(|&b| b != 1), "not a mutation");
    assert!(step.from_other_parent.contains(&"enable".to_string()));
    assert_eq!(step.change_labels[..2], ["-tactile#0", "+tactile#1"]);
    assert!(!lin.line[75].sensors.contains(&"tactile#1".to_string()));
    assert!(
        lin.line[76..]
            .iter()
            .all(|s| s.sensors.contains(&"tactile#1".to_string())),
        "the line keeps the feeler from generation 76 on"
    );
    say("At generation 76 the line takes the feeler: individual #216 was bred from #5 and #252");
    let c = |g: usize| lin.line[g].chromosome.clone();
    assert_eq!(successes(&c(75), "single-left-ridge", None), 0);
    assert_eq!(successes(&c(76), "single-left-ridge", None), 89);
    let mut off = hexevo::ga::Chromosome::parse(&c(76)).unwrap();
    off.set_bit(1, false);
    assert_eq!(successes(&off.to_string(), "single-left-ridge", None), 0);
    say("without the feeler, reaches the goal in none of 100 fresh trials; #216 in 89 of 100, and with its feeler switched off in none");
    let origin = lin.sensor_origins.iter().find(|o| o.slot == 1).unwrap();
    assert_eq!(
        (origin.how, origin.origin.generation, origin.origin.index),
        ("initial", 0, 2)
    );
    say("individual #2 of the random generation 0");
    for w in &l.watch {
        if w.contains("tactile#1 on at random") {
            assert!(w.contains("generation 0 #2"));
        }
    }
}
