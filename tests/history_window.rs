//! The studio's History window (issue 22): it reads a browsed run's history, draws the
//! morphology strips with the generation on show marked (a click shows that generation's
//! best), lists the line of descent of the shown generation's best as `hexevo lineage`
//! gives it (a click shows the ancestor in the design lab), plays the line, and says where
//! each sensor came from. Golden images in both themes guard its look (lavapipe in CI).

use std::path::{Path, PathBuf};

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;

mod common;

use common::studio::{check_both_themes, gpu_harness, has_text, step_until, studio_at};

use hexevo::app::{Action, Studio};
use hexevo::experiment::history;
use hexevo::experiment::lineage::{resolve, Lineage};
use hexevo::experiment::RunDir;

fn studio(out: &Path) -> Studio {
    let mut s = studio_at(out);
    s.connect(|| {}).expect("worker");
    s
}

/// A 12-generation CLI run of the small config, in `dir`.
fn cli_run(dir: &Path) -> PathBuf {
    common::run::small_run(dir, 12)
}

fn harness(studio: Studio) -> Harness<'static, Studio> {
    Harness::builder()
        .with_size([1400.0, 900.0])
        .build_ui_state(|ui, s: &mut Studio| s.ui(ui, None), studio)
}

#[test]
fn the_history_window_shows_the_runs_lineage_and_morphology() {
    let tmp = tempfile::tempdir().unwrap();
    let run = cli_run(tmp.path());
    let mut h = harness(studio(&tmp.path().join("live")));
    h.state_mut().open_run(&run).expect("open run");
    h.state_mut()
        .apply(hexevo::app::Action::ShowGeneration(9), None);
    h.step();
    h.get_by_label("History").click();
    h.step();
    h.step();
    h.step();
    h.get_by_label("Load history").click();
    h.step();
    step_until(&mut h, "the history", |s| {
        s.history().loaded.is_some() && s.history().job.is_none()
    });
    h.step();

    // The lineage is the CLI's: generation 9's best, back to generation 0.
    let rd = RunDir::open(&run).unwrap();
    let hist = history::read_dir(&rd, &mut |_, _| {}).unwrap();
    let want = Lineage::of(&hist, resolve(&hist.pedigree, Some(9), None).unwrap());
    let got = h.state().history().loaded.as_ref().unwrap().lineage.clone();
    assert_eq!(got, want);
    let last = &want.line[want.key_steps.last().unwrap().at];
    assert!(
        has_text(
            &h,
            &format!("Line of descent of generation 9 #{}", want.individual.index)
        ),
        "the window names the individual"
    );
    assert!(has_text(
        &h,
        &format!("g9 #{}  fitness", last.individual.index)
    ));
    for o in &want.sensor_origins {
        assert!(has_text(&h, &o.sensor), "{} is listed", o.sensor);
    }

    // A click on an ancestor shows it in the design lab.
    let first = &want.line[0];
    let label = format!("g0 #{}  fitness", first.individual.index);
    h.query_all_by(|n| n.label().is_some_and(|l| l.starts_with(&label)))
        .next()
        .expect("the first step is listed")
        .click();
    h.step();
    h.step();
    let s = h.state();
    assert!(s.lab().open, "the ancestor is shown in the design lab");
    assert_eq!(s.lab().chromosome.to_string(), first.chromosome);
    assert_eq!(s.history().step, 0);

    // The other parent of a bred step (the tree's other branch) is shown the same way.
    let bred = want
        .key_steps
        .iter()
        .map(|k| &want.line[k.at])
        .find(|s| s.birth == "bred" && s.parents[0] != s.parents[1])
        .expect("a bred step with two parents");
    let other = *bred
        .parents
        .iter()
        .find(|&&p| Some(p) != bred.from)
        .unwrap();
    let who = hexevo::ga::Individual {
        generation: bred.individual.generation - 1,
        index: other,
    };
    h.state_mut().apply(Action::ShowIndividual(who), None);
    h.step();
    assert_eq!(h.state().lab().chromosome, hist.pedigree.chromosome(who));
    assert!(
        h.query_all_by(|n| n.label().is_some_and(|l| l == format!("#{other}")))
            .next()
            .is_some(),
        "the other parent's button is listed"
    );

    // Play the line of descent: it walks the key steps in order, then stops at the last.
    h.state_mut().apply(Action::PlayDescent(true), None);
    let n = want.key_steps.len();
    let mut seen = vec![h.state().history().step];
    step_until(&mut h, "the line to play to its end", |s| {
        s.history().playing.is_none()
    });
    seen.push(h.state().history().step);
    assert_eq!(*seen.last().unwrap(), n - 1);
    assert_eq!(h.state().lab().chromosome.to_string(), last.chromosome);

    // Export: the pictures the commands make, pixel for pixel.
    let export = tmp.path().join("export");
    h.state_mut().apply(
        hexevo::app::Action::History(hexevo::app::action::HistoryAction::SetExportDir(
            export.display().to_string(),
        )),
        None,
    );
    h.step();
    // The button is there (below the fold of the scrolled window); its action:
    let _ = h.get_by_label("Export PNGs and GIF");
    h.state_mut().apply(Action::ExportHistory, None);
    h.step();
    step_until(&mut h, "the export", |s| s.history().export_job.is_none());
    let said = h.state().message().map(str::to_string).unwrap_or_default();
    assert!(said.starts_with("wrote "), "{said}");
    // In the studio's theme.
    let theme: &[&str] = if h.state().dark() { &["--dark"] } else { &[] };
    let cli = tmp.path().join("cli-lineage.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .args(["lineage", "--generation", "9", "--run"])
        .arg(&run)
        .arg("--out")
        .arg(&cli)
        .args(theme)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = |p: &Path| image::open(p).unwrap().to_rgba8();
    assert!(
        img(&export.join("lineage.png")) == img(&cli),
        "the studio's lineage.png is hexevo lineage --out's"
    );
    let chart = tmp.path().join("cli-morphology.png");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_hexevo"))
        .args(["plot", "--morphology", "--run"])
        .arg(&run)
        .arg("--out")
        .arg(&chart)
        .args(theme)
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(img(&export.join("morphology.png")) == img(&chart));
    let gif = std::fs::read(export.join("descent.gif")).unwrap();
    assert!(gif.starts_with(b"GIF89a"));

    // Another generation's lineage (the lab closed: the view shows the run again).
    h.state_mut().apply(Action::OpenLab(false), None);
    h.state_mut()
        .apply(hexevo::app::Action::ShowGeneration(4), None);
    h.step();
    h.get_by_label("Lineage of generation 4").click();
    h.step();
    step_until(&mut h, "the lineage of generation 4", |s| {
        s.history().job.is_none()
            && s.history()
                .loaded
                .as_ref()
                .is_some_and(|l| l.lineage.individual.generation == 4)
    });
}

/// A folder older than its history files: the window evolves the run again (saying how
/// far while it does) and shows the same lineage.
#[test]
fn the_history_window_evolves_an_older_folder_again() {
    let tmp = tempfile::tempdir().unwrap();
    let run = cli_run(tmp.path());
    let rd = RunDir::open(&run).unwrap();
    let recorded = history::read_dir(&rd, &mut |_, _| {}).unwrap();
    for f in [history::LINEAGE_FILE, history::MORPHOLOGY_FILE] {
        std::fs::remove_file(run.join(f)).unwrap();
    }
    let mut h = harness(studio(&tmp.path().join("live")));
    h.state_mut().open_run(&run).expect("open run");
    h.state_mut().apply(
        hexevo::app::Action::History(hexevo::app::action::HistoryAction::Open(true)),
        None,
    );
    h.step();
    h.state_mut().apply(Action::LoadHistory, None);
    step_until(&mut h, "the history", |s| {
        s.history().loaded.is_some() && s.history().job.is_none()
    });
    let l = h.state().history().loaded.as_ref().unwrap();
    assert!(l.history.recomputed);
    assert_eq!(l.history.lineage, recorded.lineage);
    let said = h.state().message().map(str::to_string).unwrap_or_default();
    assert!(
        said.contains("evolved again: the folder has no lineage.csv"),
        "{said}"
    );
}

#[test]
fn the_history_window_in_both_themes() {
    let tmp = tempfile::tempdir().unwrap();
    // The browsed folder's path is on screen: the same on every machine.
    let fixed = std::env::temp_dir().join("hexevo-history-window-golden");
    let _ = std::fs::remove_dir_all(&fixed);
    let run = cli_run(&fixed);
    let mut h = gpu_harness(studio(&tmp.path().join("live")), [1280.0, 800.0]);
    h.state_mut().open_run(&run).expect("open run");
    h.state_mut()
        .apply(hexevo::app::Action::ShowGeneration(11), None);
    h.state_mut().apply(
        hexevo::app::Action::History(hexevo::app::action::HistoryAction::Open(true)),
        None,
    );
    h.step();
    h.state_mut().apply(Action::LoadHistory, None);
    step_until(&mut h, "the history", |s| {
        s.history().loaded.is_some() && s.history().job.is_none()
    });
    common::studio::hold_at_end(&mut h);
    // The status line says how long the load took: not part of the look.
    h.state_mut()
        .apply(hexevo::app::Action::SetMessage(None), None);
    h.remove_cursor();
    check_both_themes(&mut h, "studio_history");
    drop(h);
    let _ = std::fs::remove_dir_all(&fixed);
}
