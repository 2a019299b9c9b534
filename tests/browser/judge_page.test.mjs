// Drives the evaluation and admin pages in Debian's Chromium (headless,
// playwright-core, no browser download). Usage:
//   node judge_page.test.mjs JUDGE_URL ADMIN_URL SCREENSHOT_DIR REVOLVEC RUN
// Exits non-zero with a message at the first failed check.
import { chromium } from "playwright-core";
import { execFileSync } from "node:child_process";
import assert from "node:assert/strict";

const [judgeUrl, adminUrl, shots, revolvec, run] = process.argv.slice(2);
const status = () => JSON.parse(execFileSync(revolvec, ["feedback", "status", run, "--json"], { encoding: "utf8" }));

// Both videos have data and their clocks move.
async function bothPlay(page) {
  await page.waitForFunction(() => ["video-left", "video-right"].every((id) => document.getElementById(id).readyState >= 2),
    null, { timeout: 30000 });
  const t0 = await page.evaluate(() => ["video-left", "video-right"].map((id) => document.getElementById(id).currentTime));
  await page.waitForFunction((t) => ["video-left", "video-right"].every((id, k) => document.getElementById(id).currentTime > t[k] + 0.2),
    t0, { timeout: 30000 });
  return page.evaluate(() => ["video-left", "video-right"].map((id) => {
    const v = document.getElementById(id);
    return { readyState: v.readyState, currentTime: v.currentTime, duration: v.duration, paused: v.paused };
  }));
}

const pressed = (page, side) => page.getAttribute(`#choose-${side}`, "aria-pressed");

async function judgeFirstPair(page) {
  await page.waitForSelector("#pair:not([hidden])", { timeout: 30000 });
  const videos = await bothPlay(page);
  console.log("videos playing:", JSON.stringify(videos));
  await page.screenshot({ path: `${shots}/judge_pair_1.png` });
  await page.click("#choose-right");                 // the mouse
  assert.equal(await pressed(page, "right"), "true");
  await page.keyboard.press("1");                    // the keyboard overrides it
  assert.equal(await pressed(page, "left"), "true");
  assert.equal(await pressed(page, "right"), "false");
  await page.check("#left-satisfactory-0");
  await page.check("#right-needs_improvement-2");
  await page.check("#right-satisfactory-2");         // ticking one verdict clears the other
  assert.equal(await page.isChecked("#right-needs_improvement-2"), false);
  await page.check("#right-needs_improvement-2");
  const first = await page.evaluate(() => document.body.dataset.assignment);
  await page.screenshot({ path: `${shots}/judge_choice.png` });
  await page.keyboard.press("Enter");                // submit by keyboard
  await page.waitForFunction((a) => document.body.dataset.assignment !== a || document.getElementById("pair").hidden,
    first, { timeout: 30000 });
  return first;
}

async function judgeSecondPair(page) {
  await page.waitForSelector("#pair:not([hidden])", { timeout: 30000 });
  await bothPlay(page);
  await page.keyboard.press("ArrowDown");            // a tie, by arrow key
  assert.equal(await pressed(page, "tie"), "true");
  await page.click("#choose-left");                  // then the mouse, and submit by mouse
  await page.click("#submit");
  await page.waitForFunction(() => document.getElementById("pair").hidden, null, { timeout: 30000 });
  await page.screenshot({ path: `${shots}/judge_done.png` });
}

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium", headless: true,
  args: ["--autoplay-policy=no-user-gesture-required", "--no-sandbox"],
});
try {
  const page = await browser.newPage({ viewport: { width: 1366, height: 768 } });  // a laptop screen
  page.on("pageerror", (e) => { console.error("page error:", e.message); process.exitCode = 1; });
  await page.goto(judgeUrl);
  await judgeFirstPair(page);
  let s = status();
  assert.equal(s.comparisons, 1, "the first judgement is in the database");
  await judgeSecondPair(page);
  s = status();
  assert.equal(s.comparisons, 2, "both judgements are in the database");
  assert.ok(s.open_round.complete, "every individual has its comparison");
  const aspects = s.ratings.map((r) => r.feedback).join("\n");
  assert.match(aspects, /Satisfactory: keeps the pole upright/);
  assert.match(aspects, /Needs improvement: gentle, smooth pushes/);

  const admin = await browser.newPage({ viewport: { width: 1366, height: 768 } });
  admin.on("dialog", (d) => d.accept());
  await admin.goto(adminUrl);
  await admin.waitForFunction(() => document.querySelectorAll("#ratings tbody tr").length === 3, null, { timeout: 30000 });
  await admin.screenshot({ path: `${shots}/admin_before_close.png`, fullPage: true });
  await admin.click("#close-round");
  await admin.waitForFunction(() => /closed/.test(document.getElementById("message").textContent) &&
    /generation 0: closed/.test(document.getElementById("rounds").textContent), null, { timeout: 30000 });
  await admin.screenshot({ path: `${shots}/admin_closed.png`, fullPage: true });
  assert.equal(status().rounds[0].status, "closed");
  console.log("judge page: videos play, mouse and keyboard choices, aspects, two judgements stored, round closed");
} finally {
  await browser.close();
}
