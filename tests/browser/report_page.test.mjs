// Opens a report written by `revolvec report` from disk in Debian's
// Chromium (headless, playwright-core) and checks what a reader would see.
// Usage:
//   node report_page.test.mjs REPORT.html SCREENSHOT.png
// The run behind it has one individual with a playable video and one with
// a broken video file, and the LLM rows of report_browser_test.sh's
// llm_rows (16 calls, 1 failed; 9 of 12 proposals checked on the first
// reply, all 12 after repair). Exits non-zero with a message at the first failed
// check.
import { chromium } from "playwright-core";
import { pathToFileURL } from "node:url";
import assert from "node:assert/strict";

const [report, shot] = process.argv.slice(2);
const errors = [];

// Scrolls every plot into view (they draw when near the screen), then waits
// until each has drawn points.
async function plotsDrawn(page) {
  const count = await page.locator(".plot").count();
  for (let k = 0; k < count; k++) await page.locator(".plot").nth(k).scrollIntoViewIfNeeded();
  await page.waitForFunction(() => [...document.querySelectorAll(".plot")].every((p) => Number(p.dataset.marks) > 0),
    null, { timeout: 20000 });
  // The canvases hold more than the background: sample their pixels.
  const inked = await page.evaluate(() => [...document.querySelectorAll(".plot canvas")].map((c) => {
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 3; i < d.length; i += 4) n += d[i] > 0;
    return n;
  }));
  assert.ok(inked.length >= count && inked.every((n) => n > 100), `every plot canvas has ink: ${inked}`);
  return count;
}

// The LLM parts: the compile-rate plot is there with its two lines over the
// three generations, and the overview gives the calls, tokens and cost.
async function llmParts(page) {
  const marks = await page.locator("#plot-compile").getAttribute("data-marks", { timeout: 5000 });
  assert.equal(marks, "6", "the compile-rate plot draws two lines of three generations");
  const rows = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll("#overview-table tr")]
    .map((tr) => [tr.querySelector("th").textContent, tr.querySelector("td").textContent])));
  assert.equal(rows["LLM"], "16 calls (1 failed), 16980 tokens, cost 0.0238", "the overview's LLM use");
  assert.equal(rows["programs that checked"], "9 of 12 on the first reply (75%), 12 after repair (100%)",
    "the overview's compile rates");
}

async function lineageLinks(page) {
  const links = await page.evaluate(() => [...document.querySelectorAll("#lineage-graph svg a")].map((a) =>
    a.getAttribute("xlink:href") || a.getAttribute("href")));
  const sections = await page.evaluate(() => document.querySelectorAll(".individual").length);
  assert.equal(links.length, sections, "one lineage node per individual");
  for (const href of links) {
    assert.match(href, /^#individual-\d+$/);
    assert.ok(await page.$(href), `${href} leads to a section`);
  }
  await page.locator("#lineage-graph svg a").last().click();
  assert.equal(await page.evaluate(() => location.hash), links[links.length - 1], "a node click goes to its individual");
  return links.length;
}

async function videos(page) {
  await page.locator("video").first().scrollIntoViewIfNeeded();
  await page.waitForFunction(() => [...document.querySelectorAll("video")].some((v) => v.readyState >= 2), null,
    { timeout: 20000 });
  await page.waitForFunction(() => [...document.querySelectorAll("video")].some((v) => v.dataset.state === "error"),
    null, { timeout: 20000 });
  const marked = await page.locator(".video-error", { hasText: "failed to load" }).count();
  assert.ok(marked >= 1, "the broken video is marked in the page");
}

// The screenshot is more than one colour: decoded back in the page, most
// pixels differ from the corner's and there are many colours.
async function notBlank(page, png) {
  const stats = await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width; c.height = img.height;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    let differ = 0;
    for (let i = 0; i < d.length; i += 4 * 7) {
      colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      differ += Math.abs(d[i] - d[0]) + Math.abs(d[i + 1] - d[1]) + Math.abs(d[i + 2] - d[2]) > 30;
    }
    return { colours: colours.size, differ: differ / (d.length / 28) };
  }, png.toString("base64"));
  assert.ok(stats.colours > 50 && stats.differ > 0.03, `the screenshot is not blank: ${JSON.stringify(stats)}`);
  return stats;
}

const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: ["--no-sandbox"] });
try {
  const page = await browser.newPage({ viewport: { width: 1366, height: 900 } });
  page.on("pageerror", (e) => errors.push("page error: " + e.message));
  page.on("console", (m) => { if (m.type() === "error") errors.push("console: " + m.text()); });
  await page.goto(pathToFileURL(report).href);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 20000 });
  const png = await page.screenshot({ path: shot });
  const stats = await notBlank(page, png);
  const plots = await plotsDrawn(page);
  await llmParts(page);
  const nodes = await lineageLinks(page);
  await videos(page);
  assert.deepEqual(errors, [], "no console errors");
  console.log(`report page: ${plots} plots drawn (compile rates among them), LLM overview, ${nodes} lineage links, a video plays, the broken one is marked, ` +
    `screenshot ${JSON.stringify(stats)}`);
} finally {
  await browser.close();
}
