// Opens a comparison written by `revolvec report RUN1 RUN2 --compare` from
// disk in Debian's Chromium (headless, playwright-core): no console errors,
// both curve plots (against generation and against environment steps) have
// drawn marks and ink, the tables list every run. Usage: node compare_page.test.mjs COMPARE.html RUNS SCREENSHOT.png
import { chromium } from "playwright-core";
import { pathToFileURL } from "node:url";
import assert from "node:assert/strict";

const [file, runs, shot] = process.argv.slice(2);
const errors = [];
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: ["--no-sandbox"] });
try {
  const page = await browser.newPage({ viewport: { width: 1366, height: 900 } });
  page.on("pageerror", (e) => errors.push("page error: " + e.message));
  page.on("console", (m) => { if (m.type() === "error") errors.push("console: " + m.text()); });
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => document.body.dataset.ready === "true", null, { timeout: 20000 });
  const plots = ["plot-compare", "plot-compare-steps"];
  for (const id of plots) {
    await page.waitForFunction((p) => Number(document.getElementById(p).dataset.marks) > 0, id, { timeout: 20000 });
  }
  const rows = await page.locator("#run-table tr").count();
  assert.equal(rows, Number(runs) + 1, "one table row per run");
  const methods = await page.locator("#method-table tr").count();
  assert.ok(methods >= 2, "a method row");
  for (const id of plots) {
    const inked = await page.evaluate((p) => {
      const c = document.querySelector("#" + p + " canvas");
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 3; i < d.length; i += 4) n += d[i] > 0;
      return n;
    }, id);
    assert.ok(inked > 1000, `${id} has ink: ${inked}`);
  }
  await page.screenshot({ path: shot });
  assert.deepEqual(errors, [], "no console errors");
  console.log(`compare page: ${rows - 1} runs, ${methods - 1} methods, both curves drawn`);
} finally {
  await browser.close();
}
