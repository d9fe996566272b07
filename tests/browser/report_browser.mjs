// report_browser.mjs: the report in a real browser (Debian's headless Chromium,
// driven by playwright-core; no browser is downloaded).
//
//   node tests/browser/report_browser.mjs REPORT_DIR [SCREENSHOT_DIR]
//
// Opens index.html and the case pages from file:// and checks: no console
// errors, no page errors, no failed or non-file requests, every <img> decoded
// with naturalWidth > 0, a full-page screenshot that is not blank, markup in a
// title shown as text, and the animation player (play advances, pause stops,
// the slider scrubs, the step buttons step).  Exit 0 pass, 1 fail, 77 skip
// (only when chromium or playwright-core is missing).
import { existsSync, mkdirSync, mkdtempSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

const SKIP = 77;
// --any: a real report of any content (the pipeline's): index and every page it links
const anyMode = process.argv.includes("--any");
const argv = process.argv.filter((a) => a !== "--any");
const reportDir = resolve(argv[2] || "");
const shotDir = argv[3] ? resolve(argv[3]) : join(reportDir, "..", "screens");
const chromiumPath = process.env.CHROMIUM || "/usr/bin/chromium";

function skip(why) {
  console.log("*".repeat(72));
  console.log(`SKIPPED test_report_browser: ${why}`);
  console.log("The report was NOT checked in a browser. Run scripts/setup.sh.");
  console.log("*".repeat(72));
  process.exit(SKIP);
}

if (!existsSync(chromiumPath)) skip(`${chromiumPath} not found (Debian package chromium)`);
let chromium;
try {
  ({ chromium } = await import("playwright-core"));
} catch (e) {
  skip(`playwright-core is not installed in tests/browser/node_modules (${e.message.split("\n")[0]})`);
}
if (!existsSync(join(reportDir, "index.html"))) {
  console.error(`FAIL: no report at ${reportDir}/index.html`);
  process.exit(1);
}

const failures = [];
function fail(page, msg) {
  failures.push(`${page}: ${msg}`);
  console.error(`FAIL ${page}: ${msg}`);
}

const userDataDir = mkdtempSync(join(tmpdir(), "cartpend-chromium-"));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: chromiumPath,
  headless: true,
  viewport: { width: 1280, height: 900 },
  args: [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
  ],
});
mkdirSync(shotDir, { recursive: true });

// A screenshot is blank when (almost) every pixel has one colour.
async function blankness(png) {
  const probe = await context.newPage();
  try {
    return await probe.evaluate(async (b64) => {
      const img = new Image();
      img.src = "data:image/png;base64," + b64;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.naturalWidth;
      c.height = img.naturalHeight;
      const g = c.getContext("2d");
      g.drawImage(img, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      const counts = new Map();
      for (let i = 0; i < d.length; i += 16) {
        const key = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
        counts.set(key, (counts.get(key) || 0) + 1);
      }
      let top = 0, total = 0;
      for (const v of counts.values()) { total += v; if (v > top) top = v; }
      return { width: c.width, height: c.height, colours: counts.size, dominant: top / total };
    }, png.toString("base64"));
  } finally {
    await probe.close();
  }
}

// Open one page and run the checks every page gets; returns the page.
async function openChecked(file) {
  const page = await context.newPage();
  const url = pathToFileURL(join(reportDir, file)).href;
  page.on("console", (m) => { if (m.type() === "error") fail(file, `console error: ${m.text()}`); });
  page.on("pageerror", (e) => fail(file, `page error: ${e.message}`));
  page.on("requestfailed", (r) => fail(file, `failed load: ${r.url()} (${r.failure()?.errorText})`));
  page.on("request", (r) => {
    const u = r.url();
    if (!u.startsWith("file://") && !u.startsWith("data:")) fail(file, `request outside the folder: ${u}`);
  });
  page.on("dialog", async (d) => { fail(file, `dialog opened: ${d.message()}`); await d.dismiss(); });
  const resp = await page.goto(url, { waitUntil: "load" });
  if (!resp) fail(file, "no response");
  // every image decoded
  const bad = await page.evaluate(async () => {
    const imgs = Array.from(document.images);
    // figures load lazily (loading="lazy"): fetch them all now, every one must decode
    imgs.forEach((i) => { i.loading = "eager"; });
    await Promise.all(imgs.map((i) => (i.complete ? null : i.decode().catch(() => null))));
    return { n: imgs.length, bad: imgs.filter((i) => !(i.complete && i.naturalWidth > 0)).map((i) => i.src) };
  });
  for (const src of bad.bad) fail(file, `image not decoded: ${src}`);
  // the stylesheet applied (offline: it is the only one)
  const styled = await page.evaluate(() => document.styleSheets.length === 1 &&
    getComputedStyle(document.body).fontFamily.includes("DejaVu"));
  if (!styled) fail(file, "style.css not applied");
  const png = await page.screenshot({ fullPage: true, path: join(shotDir, file.replace(/\.html$/, ".png")) });
  const b = await blankness(png);
  if (b.dominant > 0.97 || b.colours < 20) fail(file, `screenshot looks blank: ${JSON.stringify(b)}`);
  console.log(`ok ${file}: ${bad.n} images, screenshot ${b.width}x${b.height}, ${b.colours} colours`);
  return page;
}

if (anyMode) {
  try {
    const index = await openChecked("index.html");
    const hrefs = await index.locator("article.card h2 a").evaluateAll((as) => as.map((a) => a.getAttribute("href")));
    if (hrefs.length < 1) fail("index.html", "no case cards");
    await index.close();
    for (const h of hrefs) {
      const file = decodeURIComponent(h);
      const p = await openChecked(file);
      // a page with an animation: play advances the frame
      if ((await p.locator(".player-play").count()) > 0) {
        const src0 = await p.evaluate(() => document.querySelector(".player-frame").src);
        await p.locator(".player-play").click();
        await p.waitForFunction((s0) => document.querySelector(".player-frame").src !== s0, src0, { timeout: 5000 })
          .catch(() => fail(file, "play did not advance the frame"));
        await p.locator(".player-play").click();
      }
      await p.close();
    }
  } finally {
    await context.close();
    rmSync(userDataDir, { recursive: true, force: true });
  }
  if (failures.length) {
    console.error(`${failures.length} failure(s)`);
    process.exit(1);
  }
  console.log("report in the browser: all pages ok");
  process.exit(0);
}

try {
  const index = await openChecked("index.html");
  const cards = await index.locator("article.card").count();
  if (cards < 3) fail("index.html", `only ${cards} case cards`);
  const failedCards = await index.locator("article.card.failed").count();
  if (failedCards < 1) fail("index.html", "no failed case shown");
  // follow the first card's link to its page
  const firstHref = await index.locator("article.card h2 a").first().getAttribute("href");
  await index.locator("article.card h2 a").first().click();
  await index.waitForLoadState("load");
  if (!index.url().endsWith(firstHref)) fail("index.html", `link went to ${index.url()}`);
  await index.close();

  // markup in a title is text, and no script ran from it
  const xss = await openChecked("script-title.html");
  const h1 = await xss.locator("h1").textContent();
  if (!h1.includes("<script>alert('x')</script> & friends")) fail("script-title.html", `h1 is "${h1}"`);
  if ((await xss.locator("main script").count()) > 0) fail("script-title.html", "a <script> element in main");
  await xss.close();

  await (await openChecked("fig3-omega2=2.3.html")).close();

  // the animation player
  const p = await openChecked("fig2.html");
  const state = () => p.evaluate(() => {
    const img = document.querySelector(".player-frame");
    return {
      src: img.getAttribute("src"),
      ok: img.complete && img.naturalWidth > 0,
      counter: document.querySelector(".player-counter").textContent,
      slider: document.querySelector(".player-slider").value,
      button: document.querySelector(".player-play").textContent,
    };
  });
  const frameOf = (s) => parseInt(s.counter.match(/frame (\d+)/)[1], 10);
  const s0 = await state();
  const n = await p.locator(".frame-list a").count();
  if (frameOf(s0) !== 1 || !s0.counter.includes(`/ ${n}`)) fail("fig2.html", `initial counter "${s0.counter}"`);
  if (!s0.src.endsWith("frame_00000.png")) fail("fig2.html", `initial frame ${s0.src}`);

  await p.locator(".player-play").click();
  await p.waitForFunction(() => !/frame 1 \//.test(document.querySelector(".player-counter").textContent),
    null, { timeout: 5000 }).catch(() => fail("fig2.html", "play did not advance the frame"));
  const s1 = await state();
  if (s1.button !== "Pause") fail("fig2.html", `button says "${s1.button}" while playing`);
  if (s1.src === s0.src) fail("fig2.html", "image src unchanged while playing");
  if (String(frameOf(s1) - 1) !== s1.slider) fail("fig2.html", `slider ${s1.slider} vs counter ${s1.counter}`);
  await p.locator(".player-play").click();
  const s2 = await state();
  await p.waitForTimeout(400);
  const s3 = await state();
  if (s3.button !== "Play" || s3.counter !== s2.counter) fail("fig2.html", "pause did not stop the player");

  // scrub with the slider
  const target = Math.min(7, n - 1);
  await p.locator(".player-slider").fill(String(target));
  await p.waitForFunction(() => { const i = document.querySelector(".player-frame"); return i.complete && i.naturalWidth > 0; });
  const s4 = await state();
  const want = `frame_${String(target).padStart(5, "0")}.png`;
  if (frameOf(s4) !== target + 1 || !s4.src.endsWith(want) || !s4.ok)
    fail("fig2.html", `slider to ${target}: counter "${s4.counter}", src ${s4.src}, decoded ${s4.ok}`);
  // step forward and back
  await p.locator(".player-step[data-step='1']").click();
  if (frameOf(await state()) !== target + 2) fail("fig2.html", "next-frame button");
  await p.locator(".player-step[data-step='-1']").click();
  await p.locator(".player-step[data-step='-1']").click();
  if (frameOf(await state()) !== target) fail("fig2.html", "previous-frame button");
  await p.locator(".player").screenshot({ path: join(shotDir, "player.png") });
  console.log(`ok player: ${n} frames, play/pause/scrub/step`);
  await p.close();
} catch (e) {
  fail("test", e.stack || String(e));
} finally {
  await context.close();
  rmSync(userDataDir, { recursive: true, force: true });
}

writeFileSync(join(shotDir, "result.txt"), failures.length ? failures.join("\n") + "\n" : "ok\n");
if (failures.length) {
  console.error(`${failures.length} browser check(s) failed`);
  process.exit(1);
}
console.log("all browser checks passed");
