// Drives Debian's chromium (headless) through playwright-core for tests/web.rs:
//
//   node tests/web/drive.cjs URL MODE OUT_DIR
//
// MODE is `webgpu` (WebGPU on SwiftShader's Vulkan), `speed` (the same, 40 generations,
// for the page's GA throughput), `webgl` (WebGPU off: only WebGL2 on
// SwiftShader) or `nogpu` (no 3D APIs at all: only the page's explanation, then it stops).
// Loads URL?env=central-mountain&seed=1&generations=5&autostart, waits for
// the five generations, writes OUT_DIR/MODE.png (the canvas) and OUT_DIR/MODE.csv (the
// page's generations.csv), then (webgpu) saves a design from the lab and the world from the
// editor, each of which must arrive as a download (OUT_DIR/saved-design.json,
// OUT_DIR/saved-world.toml) with the page still drawing after; prints one JSON line of
// what it saw. PLAYWRIGHT_CORE names
// the playwright-core package folder (scripts/web-setup.sh installs it under target/).
"use strict";
const fs = require("fs");
const path = require("path");
const { chromium } = require(process.env.PLAYWRIGHT_CORE);

const [url, mode, outDir] = process.argv.slice(2);
// The machine has no network: nothing may try to reach one.
const common = [
  "--no-sandbox",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--no-first-run",
  "--disable-quic",
  "--enable-unsafe-swiftshader",
];
// WebGPU on SwiftShader's Vulkan.
const webgpu = [
  "--enable-unsafe-webgpu",
  "--enable-features=Vulkan",
  "--use-vulkan=swiftshader",
  "--use-angle=swiftshader",
  "--ignore-gpu-blocklist",
  "--enable-gpu",
];
const flags = {
  // WebGPU, a 40-generation run: the page's GA throughput.
  speed: webgpu,
  webgpu,
  // navigator.gpu exists but gives no adapter: the page must fall back to WebGL2.
  webgl: [],
  // Neither WebGPU nor WebGL: the page must explain, not stay blank.
  nogpu: ["--disable-3d-apis"],
};
if (!(mode in flags)) {
  console.error(`drive.cjs: mode ${mode}: expected webgpu, webgl or nogpu`);
  process.exit(2);
}

(async () => {
  fs.mkdirSync(outDir, { recursive: true });
  const profile = fs.mkdtempSync(path.join(outDir, `profile-${mode}-`));
  const ctx = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    args: [...common, ...flags[mode]],
    viewport: { width: 1280, height: 800 },
  });
  const logs = [];
  const gens = mode === "speed" ? 40 : 5;
  let result = { mode };
  try {
    const page = ctx.pages()[0] || (await ctx.newPage());
    page.on("console", (m) => logs.push(`${m.type()}: ${m.text()}`));
    page.on("pageerror", (e) => logs.push(`pageerror: ${e}`));
    const t0 = Date.now();
    await page.goto(`${url}?env=central-mountain&seed=1&generations=${gens}&autostart`);
    await page.waitForFunction(() => document.body.dataset.backend, null, { timeout: 120000 });
    result.backend = await page.evaluate(() => document.body.dataset.backend);
    if (result.backend === "none") {
      result.no_gpu = await page.evaluate(() => document.getElementById("hexevo-no-gpu")?.textContent);
      if (mode !== "nogpu") throw new Error(`the page got no GPU context: ${result.no_gpu}`);
      result.canvas_left = await page.evaluate(() => !!document.getElementById("hexevo-canvas"));
    } else if (mode === "nogpu") {
      throw new Error(`without 3D APIs the page still got ${result.backend}`);
    } else {
      await evolve(page, t0);
      if (mode === "webgpu") await saves(page);
    }
    result.ok = true;
  } catch (e) {
    result.ok = false;
    result.error = String(e);
  } finally {
    result.logs = logs.slice(-40);
    // Every page error, panic and failed resource of the whole visit (not only the last lines).
    result.errors = logs.filter((l) => /pageerror|panicked|Failed to load resource/.test(l));
    await ctx.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(JSON.stringify(result));
  process.exit(result.ok ? 0 : 1);

  // Asks the page (its body's data-act, as its buttons would) to do `act`, which must
  // produce a download saved as OUT_DIR/`file`; then the page must still draw frames.
  async function saveVia(page, act, file) {
    const before = Number((await page.evaluate(() => document.body.dataset.acted)) || 0);
    const download = page.waitForEvent("download", { timeout: 60000 });
    await page.evaluate((a) => { document.body.dataset.act = a; }, act);
    // A frame does the act; pointer moves make frames when the run is idle.
    const nudge = setInterval(() => page.mouse.move(600 + Math.random() * 50, 400).catch(() => {}), 100);
    try {
      const d = await download;
      await d.saveAs(path.join(outDir, file));
      result[`${file}_name`] = d.suggestedFilename();
      await page.waitForFunction((n) => Number(document.body.dataset.acted || 0) > n, before, { timeout: 30000 });
    } finally {
      clearInterval(nudge);
    }
  }

  // Asks the page for `what` and waits until it has done `n` acts in all.
  async function act(page, what, n) {
    await page.evaluate((a) => { document.body.dataset.act = a; }, what);
    const nudge = setInterval(() => page.mouse.move(600 + Math.random() * 50, 400).catch(() => {}), 100);
    try {
      await page.waitForFunction((k) => Number(document.body.dataset.acted || 0) >= k, n, { timeout: 30000 });
    } finally {
      clearInterval(nudge);
    }
  }

  // Asks the page for the job `what` (its `n`th act) and collects every status line the
  // page shows (its body's data-message) until one matches `done`; returns them in order.
  async function job(page, what, n, done) {
    await page.evaluate((a) => { document.body.dataset.act = a; }, what);
    const nudge = setInterval(() => page.mouse.move(600 + Math.random() * 50, 400).catch(() => {}), 100);
    const lines = [];
    const re = new RegExp(done);
    try {
      const t0 = Date.now();
      while (Date.now() - t0 < 120000) {
        const line = await page.evaluate(() => document.body.dataset.message || "");
        if (lines[lines.length - 1] !== line) lines.push(line);
        if (re.test(line) && Number(await page.evaluate(() => document.body.dataset.acted || 0)) >= n) break;
        await page.waitForTimeout(5);
      }
    } finally {
      clearInterval(nudge);
    }
    return lines;
  }

  async function saves(page) {
    for (const f of ["saved-design.json", "saved-world.toml"]) fs.rmSync(path.join(outDir, f), { force: true });
    await page.evaluate(() => { document.body.dataset.act = "open-lab"; });
    await page.mouse.move(610, 410);
    await page.waitForFunction(() => Number(document.body.dataset.acted || 0) >= 1, null, { timeout: 30000 });
    await saveVia(page, "save-design:class-design.json", "saved-design.json");
    await page.evaluate(() => { document.body.dataset.act = "edit-world"; });
    await page.mouse.move(620, 420);
    await page.waitForFunction(() => Number(document.body.dataset.acted || 0) >= 3, null, { timeout: 30000 });
    await saveVia(page, "save-world:class-world.toml", "saved-world.toml");
    // Files' Download view.png: the shown design's figure, drawn on the page's GPU.
    fs.rmSync(path.join(outDir, "view.png"), { force: true });
    await saveVia(page, "view-png", "view.png");
    // Still alive: a frame after the saves (a panic stops eframe's frames for good).
    const shown = await page.evaluate(() => document.body.dataset.frameStats || "");
    await act(page, "open-lab", 6);
    result.after_saves_frame_stats = shown;
    // Compare and Trace run a step at a time within the page's frames (issue 21): their
    // progress lines show between frames, and the page draws on to their results.
    result.compare_lines = await job(page, "compare-everywhere", 7, "^compared: \\d+ rows in ");
    result.trace_lines = await job(page, "trace:4", 8, "^traced generation 4 in ");
    // A lesson started after the run has generations asks before leaving the run.
    await act(page, "open-lesson:uv-homing", 9);
    result.asking = await page.evaluate(() => document.body.dataset.asking || "");
    // Screenshots to look at: both themes at 1280 x 800 and at 1024 x 600, with that
    // question open over the studio (its buttons are drawn on the canvas).
    const canvas = page.locator("#hexevo-canvas");
    for (const [w, h] of [[1280, 800], [1024, 600]]) {
      await page.setViewportSize({ width: w, height: h });
      for (const theme of ["dark", "light"]) {
        await page.waitForTimeout(800);
        await canvas.screenshot({ path: path.join(outDir, `page-${theme}-${w}x${h}.png`) });
        await act(page, "toggle-theme", Number(await page.evaluate(() => document.body.dataset.acted)) + 1);
      }
    }
  }

  // Waits for the five generations, then writes the screenshot and the CSV.
  async function evolve(page, t0) {
    await page.waitForFunction(() => document.body.dataset.firstFrameMs, null, { timeout: 120000 });
    result.first_frame_ms = Number(await page.evaluate(() => document.body.dataset.firstFrameMs));
    result.first_frame_since_load_ms = Number(
      await page.evaluate(() => document.body.dataset.firstFrameSinceLoadMs),
    );
    // Throughput: generations 1..5 (generation 0 also holds the start-up), timed by the
    // page's own counter.
    await page.waitForFunction(() => Number(document.body.dataset.generations || 0) >= 1, null, {
      timeout: 400000,
      polling: 20,
    });
    const t1 = Date.now();
    await page.waitForFunction((n) => document.body.dataset.generations === String(n), gens, {
      timeout: 400000,
      polling: 20,
    });
    result.five_generations_ms = Date.now() - t0;
    result.page_generations_per_s = (1000 * (gens - 1)) / Math.max(1, Date.now() - t1);
    result.ga = await page.evaluate(() => document.body.dataset.ga || null);
    // Let the view settle on the last generation's best before the screenshot.
    await page.waitForTimeout(1500);
    await page.locator("#hexevo-canvas").screenshot({ path: path.join(outDir, `${mode}.png`) });
    const csv = await page.evaluate(() => document.getElementById("hexevo-generations-csv").textContent);
    fs.writeFileSync(path.join(outDir, `${mode}.csv`), csv);
    result.frame_stats = await page.evaluate(() => document.body.dataset.frameStats || null);
  }
})();
