//! `hexevo render --animate replay|timelapse`: animated GIF and APNG files with the frames
//! asked for, at the size asked for, that the `image` crate decodes; the frames are the
//! renderer's own (the APNG pixel for pixel), built by the scene builder of the studio's
//! replay; bad flags are one line and exit 2, and write nothing. The GPU tests run on
//! whatever adapter wgpu finds (lavapipe in CI) and fail, not skip, when there is none.

mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::cli::hexevo_xdg;
use hexevo::experiment::RunDir;
use hexevo::render::animation::{
    even_indices, render_frame, replay_frames, timelapse_frames, AnimationStyle, TimelapseTrials,
};
use hexevo::render::build::PathColoring;
use hexevo::render::figures::{record_trials, DesignView};
use hexevo::render::{GpuContext, Offscreen};
use image::{AnimationDecoder, RgbaImage};

/// Generations of the shared run: more than the time-lapse tests' frame caps.
const GENERATIONS: u32 = 12;

/// A 12-generation run of the small config, made once for the whole file (under Cargo's
/// temporary folder for integration tests, remade on each run of this file).
fn run_dir() -> &'static Path {
    static RUN: OnceLock<PathBuf> = OnceLock::new();
    RUN.get_or_init(|| {
        let p = Path::new(env!("CARGO_TARGET_TMPDIR")).join("render_anim-run");
        let _ = std::fs::remove_dir_all(&p);
        let generations = GENERATIONS.to_string();
        common::run::evolve(
            &p,
            &[
                "--env",
                "central-mountain",
                "--config",
                "tests/fixtures/small.toml",
                "--generations",
                &generations,
            ],
        );
        p
    })
}

fn gif_frames(path: &Path) -> Vec<image::Frame> {
    let f = std::fs::File::open(path).unwrap();
    image::codecs::gif::GifDecoder::new(std::io::BufReader::new(f))
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .into_frames()
        .collect_frames()
        .unwrap()
}

fn apng_frames(path: &Path) -> Vec<image::Frame> {
    let f = std::fs::File::open(path).unwrap();
    let dec = image::codecs::png::PngDecoder::new(std::io::BufReader::new(f))
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(dec.is_apng().unwrap(), "{} is not animated", path.display());
    dec.apng().unwrap().into_frames().collect_frames().unwrap()
}

/// Pixels (of the RGB channels) that differ by more than `tol` between two images.
fn differing(a: &RgbaImage, b: &RgbaImage, tol: u8) -> usize {
    a.pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|i| p.0[i].abs_diff(q.0[i]) > tol))
        .count()
}

fn delay_ms(f: &image::Frame) -> f64 {
    let (n, d) = f.delay().numer_denom_ms();
    n as f64 / d as f64
}

/// Frames, size and timing of a replay GIF; the robot moves, so the first and last frames
/// differ in far more than the caption.
#[test]
fn replay_gif_has_the_frames_size_and_rate_asked_for() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("replay.gif");
    hexevo_xdg()
        .args(["render", "--run"])
        .arg(run_dir())
        .args(["--animate", "replay", "--frames", "12", "--size", "200"])
        .args(["--fps", "10", "--trial", "1", "--out"])
        .arg(&out)
        .assert()
        .success();
    let frames = gif_frames(&out);
    assert_eq!(frames.len(), 12);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f.buffer().dimensions(), (200, 200), "frame {i}");
        let want = if i == 11 { 1000.0 } else { 100.0 };
        assert_eq!(delay_ms(f), want, "frame {i}");
    }
    let (first, last) = (frames[0].buffer(), frames[11].buffer());
    let d = differing(first, last, 40);
    assert!(d > 200, "first and last frames differ in only {d} pixels");
    // Neighbouring frames differ too: every frame is a new step.
    for (i, w) in frames.windows(2).enumerate() {
        assert!(
            differing(w[0].buffer(), w[1].buffer(), 40) > 20,
            "frames {i} and {} are alike",
            i + 1
        );
    }
    // Nothing but the file in the folder (no temporary left).
    let names: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
    assert_eq!(names.len(), 1);
}

/// A time-lapse APNG holds one frame per generation up to the cap, and each decoded frame
/// is, pixel for pixel, the frame the library renders for that generation: lossless, and
/// the same scene builder and renderer as every other image.
#[test]
fn timelapse_apng_frames_are_the_renderers_frames() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("timelapse.png");
    hexevo_xdg()
        .args(["render", "--run"])
        .arg(run_dir())
        .args(["--animate", "timelapse", "--frames", "5", "--size", "160"])
        .args(["--theme", "dark", "--out"])
        .arg(&out)
        .assert()
        .success();
    let frames = apng_frames(&out);
    assert_eq!(frames.len(), 5);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f.buffer().dimensions(), (160, 160), "frame {i}");
        let want = if i == 4 { 1000.0 } else { 1000.0 / 12.0 };
        assert!(
            (delay_ms(f) - want).abs() < 1e-6,
            "frame {i}: {}",
            delay_ms(f)
        );
    }
    assert!(differing(frames[0].buffer(), frames[4].buffer(), 40) > 200);

    let rd = RunDir::open(run_dir()).unwrap();
    let inputs = rd.inputs().unwrap();
    let rows = rd.curves().unwrap();
    let v = DesignView {
        config: &inputs.config,
        env: &inputs.env,
        chromosome: rows.last().unwrap().chromosome,
        caption: String::new(),
        coloring: PathColoring::Time,
    };
    let profile = inputs.config.noise_profile(&inputs.config.profile).unwrap();
    let fresh = TimelapseTrials {
        profile,
        seed: inputs.config.evaluation.seed,
        trials: 3,
    };
    let style = AnimationStyle {
        size: 160,
        dark: true,
        coloring: PathColoring::Time,
    };
    let specs = timelapse_frames(&v, &rows, &fresh, 5, &style);
    // The generations shown: spread evenly, first and last.
    let shown: Vec<u32> = even_indices(rows.len(), 5)
        .iter()
        .map(|&i| rows[i].generation)
        .collect();
    assert_eq!(shown, vec![0, 3, 6, 8, GENERATIONS - 1]);
    for (s, g) in specs.iter().zip(&shown) {
        assert!(
            s.caption
                .contains(&format!("generation {g}/{}", GENERATIONS - 1)),
            "{}",
            s.caption
        );
    }
    let ctx = GpuContext::headless().expect("a GPU adapter (lavapipe in CI)");
    let mut off = Offscreen::new(&ctx);
    for (i, (spec, f)) in specs.iter().zip(&frames).enumerate() {
        let img = render_frame(&mut off, spec, &style).unwrap();
        assert!(&img == f.buffer(), "frame {i} is not the rendered frame");
    }
}

/// The replay's frames are the trial's steps, evenly subsampled: the robot of frame i
/// stands where the trajectory is at that step, with the design's sensors, as the studio's
/// replay draws it (the same `build_scene`).
#[test]
fn replay_frames_follow_the_trial_step_by_step() {
    let rd = RunDir::open(run_dir()).unwrap();
    let inputs = rd.inputs().unwrap();
    let best = rd.best().unwrap();
    let v = DesignView {
        config: &inputs.config,
        env: &inputs.env,
        chromosome: best,
        caption: String::new(),
        coloring: PathColoring::Time,
    };
    let profile = inputs.config.noise_profile(&inputs.config.profile).unwrap();
    let trials = record_trials(&v, profile, 7, 2, true);
    let style = AnimationStyle {
        size: 200,
        dark: false,
        coloring: PathColoring::Gait,
    };
    let t = &trials[1];
    let frames = replay_frames(&v, &trials, 1, 9, &style);
    let steps = even_indices(t.frames.len(), 9);
    assert_eq!(frames.len(), 9.min(t.frames.len()));
    let sensors = best.decode().sensors_on() as usize;
    for (f, &k) in frames.iter().zip(&steps) {
        assert_eq!(f.scene.robots.len(), 1);
        let r = &f.scene.robots[0];
        assert_eq!(r.pose, t.frames[k].pose, "step {k}");
        assert!(r.sensors.len() <= sensors);
        assert!(
            f.caption
                .contains(&format!("trial 1, step {}/", t.frames[k].t)),
            "{}",
            f.caption
        );
        // Both trials' paths are drawn in every frame (the replayed one by gait).
        assert!(f.scene.paths.len() >= 2);
    }
    assert_eq!(*steps.last().unwrap(), t.frames.len() - 1);
    // Issue 21 item 30: the replayed path is split at the robot: the part travelled drawn
    // as usual, ending at the robot, and the part to come faint and thin, starting there;
    // at the last step the whole path is travelled.
    let first = &frames[0].scene;
    let n = first.paths.len();
    let (future, done) = (&first.paths[n - 2], &first.paths[n - 1]);
    assert_eq!(
        future.points.len(),
        t.frames.len(),
        "all of it to come at step 0"
    );
    assert_eq!(done.points.len(), 1);
    assert!(
        future.colors.iter().all(|c| c.a <= 0.31),
        "the part to come is faint"
    );
    assert!(done.colors.iter().all(|c| c.a > 0.99));
    let mid = &frames[4].scene;
    let k = steps[4];
    let m = mid.paths.len();
    assert_eq!(
        mid.paths[m - 1].points.len(),
        k + 1,
        "travelled to step {k}"
    );
    assert_eq!(
        mid.paths[m - 2].points[0],
        mid.paths[m - 1].points[k],
        "joined at the robot"
    );
    let last = &frames.last().unwrap().scene;
    assert_eq!(last.paths.len(), n - 1, "nothing to come at the end");
    // The middle frame drawn, for a look (Cargo's temporary folder).
    let ctx = GpuContext::headless().expect("a GPU adapter (lavapipe in CI)");
    let mut off = Offscreen::new(&ctx);
    let img = render_frame(&mut off, &frames[4], &style).unwrap();
    img.save(Path::new(env!("CARGO_TARGET_TMPDIR")).join("replay-frame-4.png"))
        .unwrap();
    // A trial that is not there gives no frames.
    assert!(replay_frames(&v, &trials, 2, 9, &style).is_empty());
}

/// A bad-input failure: exit 2, one line on stderr containing every needle, no panic, and
/// nothing written next to `out`.
fn one_line_error(dir: &Path, args: &[&str], needles: &[&str]) {
    let out = hexevo_xdg()
        .args(args)
        .assert()
        .code(2)
        .get_output()
        .clone();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    for n in needles {
        assert!(
            err.contains(n),
            "{args:?}: stderr {err:?} does not mention {n:?}"
        );
    }
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err:?}");
    assert!(!err.contains("panicked"), "{err}");
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n != "keep.gif")
        .collect();
    assert!(left.is_empty(), "{args:?} left {left:?}");
}

#[test]
fn bad_animation_flags_exit_2_with_one_line_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // An existing file at --out stays as it was.
    let keep = dir.join("keep.gif");
    std::fs::write(&keep, b"old").unwrap();
    let run = run_dir().to_str().unwrap().to_string();
    let gif = keep.to_str().unwrap().to_string();
    let jpg = dir.join("a.jpg").to_str().unwrap().to_string();
    let bits = common::designs::seeker().to_string();
    let r = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = ["render", "--run", &run, "--out", &gif]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (
            r(&["--animate", "slideshow"]),
            vec!["--animate", "slideshow"],
        ),
        (
            r(&["--animate", "replay", "--fps", "0"]),
            vec!["--fps 0", "1..=50"],
        ),
        (r(&["--animate", "replay", "--fps", "60"]), vec!["--fps 60"]),
        (
            r(&["--animate", "replay", "--frames", "1"]),
            vec!["--frames 1"],
        ),
        (
            r(&["--animate", "replay", "--size", "10"]),
            vec!["--size 10"],
        ),
        (
            r(&["--animate", "replay", "--size", "wide"]),
            vec!["--size"],
        ),
        (
            r(&["--animate", "replay", "--trial", "3"]),
            vec!["--trial 3", "0..=2"],
        ),
        (
            r(&["--animate", "replay", "--trials", "5", "--trial", "5"]),
            vec!["--trial 5", "0..=4"],
        ),
        (
            r(&["--animate", "replay", "--theme", "blue"]),
            vec!["--theme", "blue"],
        ),
        (
            r(&["--animate", "replay", "--width", "300"]),
            vec!["--width"],
        ),
        (
            r(&["--animate", "replay", "--figure", "7"]),
            vec!["--figure"],
        ),
        (r(&["--size", "300"]), vec!["--animate"]),
        (r(&["--fps", "10"]), vec!["--animate"]),
        (
            r(&["--animate", "timelapse", "--generation", "2"]),
            vec!["--generation"],
        ),
        (
            r(&["--animate", "timelapse", "--trial", "1"]),
            vec!["--trial"],
        ),
        (
            vec![
                "render",
                "--chromosome",
                &bits,
                "--env",
                "central-mountain",
                "--animate",
                "timelapse",
                "--out",
                &gif,
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            vec!["timelapse", "--run DIR"],
        ),
        (
            vec![
                "render",
                "--run",
                &run,
                "--animate",
                "replay",
                "--out",
                &jpg,
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            vec!["a.jpg", ".gif", ".png"],
        ),
        (
            vec![
                "render",
                "--run",
                "/no/such/run",
                "--animate",
                "replay",
                "--out",
                &gif,
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            vec!["/no/such/run"],
        ),
    ];
    for (args, needles) in &cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        one_line_error(dir, &a, needles);
        assert_eq!(std::fs::read(&keep).unwrap(), b"old", "{a:?}");
    }
}

/// With no animation flag but --animate, the file is small enough for a README: the
/// default replay (400 px, at most 60 frames) as GIF is under 3 MB.
#[test]
fn the_default_replay_gif_is_small() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("default.gif");
    hexevo_xdg()
        .args(["render", "--run"])
        .arg(run_dir())
        .args(["--animate", "replay", "--out"])
        .arg(&out)
        .assert()
        .success();
    let bytes = std::fs::metadata(&out).unwrap().len();
    assert!(bytes < 3 << 20, "{bytes} bytes");
    let frames = gif_frames(&out);
    assert!((2..=60).contains(&frames.len()), "{} frames", frames.len());
    assert_eq!(frames[0].buffer().dimensions(), (400, 400));
}

/// `render --help` says which formats there are and why there is no WebP.
#[test]
fn render_help_names_the_animation_formats() {
    let out = hexevo_xdg().args(["render", "--help"]).assert().success();
    let help = String::from_utf8_lossy(&out.get_output().stdout).into_owned();
    for needle in [
        "--animate",
        "timelapse",
        "FILE.gif",
        "APNG",
        "WebP",
        "--fps",
    ] {
        assert!(
            help.contains(needle),
            "render --help does not mention {needle}"
        );
    }
}
