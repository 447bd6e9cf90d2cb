//! The studio in a real browser: Debian's chromium, headless, driven by playwright-core
//! (`tests/web/drive.cjs`), on the site `scripts/build-web.sh` built into `dist/`, served
//! by `hexevo serve-web` on 127.0.0.1. In both renderer modes (WebGPU, and WebGL2 where
//! the browser has no WebGPU adapter) the page must show the colony and evolve
//! central-mountain seed 1 for 5 generations into the very `generations.csv` that `hexevo
//! evolve` writes; without either, it must say so in a paragraph. Nothing is skipped: a missing browser, node, playwright-core or site is
//! a failure that says how to get it (`bash scripts/web-setup.sh`, the README's test
//! command runs it).

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::SystemTime;

use assert_cmd::cargo::CommandCargoExt;

const SETUP: &str = "run `bash scripts/web-setup.sh` (the README's test command does)";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Newest modification time of the files under `dir`.
fn newest(dir: &Path) -> SystemTime {
    let mut t = SystemTime::UNIX_EPOCH;
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        let m = if p.is_dir() {
            newest(&p)
        } else {
            e.metadata().unwrap().modified().unwrap()
        };
        t = t.max(m);
    }
    t
}

/// The server, stopped when the test ends (also when it fails).
struct Server(Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts `hexevo serve-web --port 0` on the site and returns it with its address.
fn serve(dist: &Path) -> (Server, String) {
    let mut child = Command::cargo_bin("hexevo")
        .unwrap()
        .args(["serve-web", "--port", "0", "--dir"])
        .arg(dist)
        .stdout(Stdio::piped())
        .spawn()
        .expect("start hexevo serve-web");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://127.0.0.1:"))
        .unwrap_or_else(|| panic!("serve-web printed no address: {line:?}"))
        .to_string();
    (Server(child), url)
}

/// `hexevo evolve --threads 1` (the page has one thread) of central-mountain seed 1 for
/// `generations` into `out`, asserting success.
fn evolve_one_thread(out: &Path, generations: u32) {
    let done = Command::cargo_bin("hexevo")
        .unwrap()
        .args([
            "evolve",
            "--threads",
            "1",
            "--env",
            "central-mountain",
            "--seed",
            "1",
        ])
        .arg("--generations")
        .arg(generations.to_string())
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(done.status.success(), "{done:?}");
}

/// Pixels of `img` within `tol` of `want` in every channel.
fn count_near(img: &image::RgbaImage, want: [u8; 3], tol: i32) -> usize {
    img.pixels()
        .filter(|p| (0..3).all(|i| (p.0[i] as i32 - want[i] as i32).abs() <= tol))
        .count()
}

#[test]
fn the_page_evolves_the_cli_run_bit_for_bit_with_webgpu_and_with_webgl2_and_explains_without() {
    let root = root();
    let dist = root.join("dist");
    for f in ["index.html", "hexevo.js", "hexevo_bg.wasm", "worker.js"] {
        assert!(
            dist.join(f).is_file(),
            "dist/{f} is missing: the site is not built; {SETUP}"
        );
    }
    // A site older than the sources would test old code.
    let built = std::fs::metadata(dist.join("hexevo_bg.wasm"))
        .unwrap()
        .modified()
        .unwrap();
    for src in ["src", "web", "assets", "shaders"] {
        assert!(
            newest(&root.join(src)) <= built,
            "dist/ is older than {src}/: rebuild it with `bash scripts/build-web.sh`"
        );
    }
    let chromium = PathBuf::from("/usr/bin/chromium");
    assert!(
        chromium.is_file(),
        "{} is missing (Debian: apt-get install chromium); {SETUP}",
        chromium.display()
    );
    let playwright = root.join("target/web-node/node_modules/playwright-core");
    assert!(
        playwright.join("package.json").is_file(),
        "playwright-core is not installed under target/web-node; {SETUP}"
    );
    let node = Command::new("node").arg("--version").output();
    assert!(
        node.as_ref().is_ok_and(|o| o.status.success()),
        "node does not run ({node:?}); Debian: apt-get install nodejs"
    );

    // What the command line writes for the same run (on one thread: the page has one).
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    evolve_one_thread(&run, 5);
    let cli_csv = std::fs::read_to_string(run.join("generations.csv")).unwrap();
    assert_eq!(cli_csv.lines().count(), 6, "{cli_csv}");

    let (_server, url) = serve(&dist);
    let out = root.join("target/web-test");
    std::fs::create_dir_all(&out).unwrap();
    // Loads the page in chromium in `mode` and returns what the driver saw.
    let drive = |mode: &str| -> serde_json::Value {
        let _ = std::fs::remove_file(out.join(format!("{mode}.png")));
        let _ = std::fs::remove_file(out.join(format!("{mode}.csv")));
        let drive = Command::new("node")
            .arg(root.join("tests/web/drive.cjs"))
            .args([url.as_str(), mode])
            .arg(&out)
            .env("PLAYWRIGHT_CORE", &playwright)
            .env("CHROMIUM", &chromium)
            .output()
            .expect("run node");
        let stdout = String::from_utf8_lossy(&drive.stdout);
        let report = stdout.lines().last().unwrap_or("");
        assert!(
            drive.status.success(),
            "{mode}: the page failed: {report}\n{}",
            String::from_utf8_lossy(&drive.stderr)
        );
        serde_json::from_str(report).unwrap()
    };

    // A browser without WebGPU and WebGL2 gets one paragraph saying why, not a blank page.
    let seen = drive("nogpu");
    assert_eq!(seen["backend"], "none", "{seen}");
    let why = seen["no_gpu"].as_str().unwrap_or("");
    assert!(why.contains("through WebGPU or WebGL2"), "{seen}");
    assert_eq!(seen["canvas_left"], false, "{seen}");

    // The page's GA throughput over 40 generations, beside the command line's on one
    // thread (issue 24 item 2's target is >= 1/3); printed, never asserted (the machine's
    // load decides it). The 40 generations must still be the command line's, byte for byte.
    let run40 = tmp.path().join("run40");
    let t40 = std::time::Instant::now();
    evolve_one_thread(&run40, 40);
    let cli40 = 40.0 / t40.elapsed().as_secs_f64();
    let seen = drive("speed");
    assert_eq!(
        seen["ga"], "web-worker",
        "the GA runs in a Web Worker: {seen}"
    );
    assert_eq!(seen["errors"], serde_json::json!([]), "speed: {seen}");
    let page40 = seen["page_generations_per_s"].as_f64().unwrap_or(0.0);
    eprintln!(
        "speed: the page (its Web Worker) {page40:.1} generations/s over generations 1..40, `hexevo evolve --threads 1` {cli40:.1} generations/s (40 generations, start-up included): {:.2} of it",
        page40 / cli40
    );
    assert_eq!(
        std::fs::read_to_string(out.join("speed.csv")).unwrap(),
        std::fs::read_to_string(run40.join("generations.csv")).unwrap(),
        "the page's 40 generations differ from hexevo evolve's"
    );

    for (mode, backend) in [("webgpu", "BrowserWebGpu"), ("webgl", "Gl")] {
        let seen = drive(mode);
        let report = seen.to_string();
        // Printed for the record (the README quotes it); never a timed assertion.
        eprintln!(
            "{mode}: backend {}, first frame {} ms after the page's navigation ({} ms after the module started), 5 generations {} ms after navigation; frame work: {}",
            seen["backend"], seen["first_frame_since_load_ms"], seen["first_frame_ms"], seen["five_generations_ms"], seen["frame_stats"]
        );
        assert_eq!(
            seen["ga"], "web-worker",
            "{mode}: the GA runs in a Web Worker: {report}"
        );
        // No page error, panic or failed resource (a 404) in the whole visit.
        assert_eq!(seen["errors"], serde_json::json!([]), "{mode}: {report}");
        assert_eq!(seen["backend"], backend, "{mode}: wrong backend: {report}");

        let page_csv = std::fs::read_to_string(out.join(format!("{mode}.csv"))).unwrap();
        assert!(
            page_csv == cli_csv,
            "{mode}: the page's generations.csv differs from hexevo evolve's:\npage:\n{page_csv}\ncli:\n{cli_csv}"
        );

        if mode == "webgpu" {
            // Save in the design lab and in the world editor: downloads (issue 24 item 1:
            // they crashed the page), which parse back, and the page went on after them.
            assert_eq!(
                seen["saved-design.json_name"], "class-design.json",
                "{report}"
            );
            assert_eq!(
                seen["saved-world.toml_name"], "class-world.toml",
                "{report}"
            );
            let design = std::fs::read_to_string(out.join("saved-design.json")).unwrap();
            let cfg = hexevo::experiment::ExperimentConfig::shipped();
            hexevo::experiment::design_file::design_from_text(&design, "saved-design.json", &cfg)
                .unwrap_or_else(|e| panic!("the downloaded design does not load: {e}\n{design}"));
            let world = out.join("saved-world.toml");
            let env = hexevo::experiment::load_environment(world.to_str().unwrap(), &cfg)
                .unwrap_or_else(|e| panic!("the downloaded world does not load: {e}"));
            let shipped = hexevo::experiment::load_environment("central-mountain", &cfg).unwrap();
            assert_eq!(env.blocks, shipped.blocks, "the unedited world, saved");
            // Compare and Trace in the page ran in steps between frames (issue 21): the
            // page showed their progress lines before their results.
            let lines = |k: &str| -> Vec<String> {
                seen[k]
                    .as_array()
                    .unwrap_or_else(|| panic!("{k}: {report}"))
                    .iter()
                    .map(|l| l.as_str().unwrap_or_default().to_string())
                    .collect()
            };
            let (compare, trace) = (lines("compare_lines"), lines("trace_lines"));
            eprintln!("page Compare: {compare:?}; Trace: {trace:?}");
            assert!(
                compare
                    .iter()
                    .any(|l| l.starts_with("comparing: ") && l.ends_with(" of 7 environments"))
                    && compare
                        .last()
                        .is_some_and(|l| l.starts_with("compared: 7 rows in ")),
                "{compare:?}"
            );
            assert!(
                trace.iter().any(|l| l.starts_with("tracing: generation"))
                    && trace
                        .last()
                        .is_some_and(|l| l.starts_with("traced generation 4 in ")),
                "{trace:?}"
            );
            // A lesson opened while the run has generations asks first (issue 24 item 4).
            assert_eq!(seen["asking"], "discard", "{report}");
            // Fresh screenshots in both themes at 1280 x 800 and 1024 x 600.
            for f in [
                "dark-1280x800",
                "light-1280x800",
                "dark-1024x600",
                "light-1024x600",
            ] {
                let img = image::open(out.join(format!("page-{f}.png"))).unwrap();
                let want: Vec<u32> = f
                    .rsplit('-')
                    .next()
                    .unwrap()
                    .split('x')
                    .map(|v| v.parse().unwrap())
                    .collect();
                assert_eq!(
                    [img.width(), img.height()],
                    [want[0], want[1]],
                    "page-{f}.png"
                );
            }
            // view.png is the figure the desktop's Save PNG writes (1024 px square), not a
            // screenshot of the window (issue 24 item 10).
            assert_eq!(seen["view.png_name"], "view.png", "{report}");
            let fig = image::open(out.join("view.png")).unwrap().to_rgba8();
            assert_eq!((fig.width(), fig.height()), (1024, 1024), "view.png's size");
            let colours: std::collections::HashSet<[u8; 4]> =
                fig.pixels().step_by(37).map(|p| p.0).collect();
            assert!(
                colours.len() > 30,
                "view.png: {} colours: blank?",
                colours.len()
            );
        }

        let shot = image::open(out.join(format!("{mode}.png")))
            .unwrap()
            .to_rgba8();
        assert!(
            shot.width() >= 800 && shot.height() >= 500,
            "{mode}: canvas {}x{}",
            shot.width(),
            shot.height()
        );
        // The colony's blocks in the dark theme's block colour (8 blocks of several
        // hundred pixels each), and not one flat colour.
        let blocks = count_near(&shot, [0x6b, 0x72, 0x80], 14);
        assert!(blocks > 3000, "{mode}: only {blocks} block-coloured pixels");
        let colours: std::collections::HashSet<[u8; 4]> =
            shot.pixels().step_by(53).map(|p| p.0).collect();
        assert!(
            colours.len() > 50,
            "{mode}: {} colours: blank?",
            colours.len()
        );
    }
}

/// `serve-web` without a built site, or on a port it cannot have, is one line and exit 2.
#[test]
fn serve_web_refuses_a_missing_site_and_a_taken_port() {
    let tmp = tempfile::tempdir().unwrap();
    let out = Command::cargo_bin("hexevo")
        .unwrap()
        .args(["serve-web", "--port", "0", "--dir"])
        .arg(tmp.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no index.html") && err.lines().count() == 1,
        "{err}"
    );

    std::fs::write(tmp.path().join("index.html"), "<p>hi</p>").unwrap();
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let out = Command::cargo_bin("hexevo")
        .unwrap()
        .args(["serve-web", "--port", &port, "--dir"])
        .arg(tmp.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!("--port {port}")) && err.lines().count() == 1,
        "{err}"
    );
}
