// The evaluation page: loads the evaluator's next pair from /api/pair,
// plays the two videos, takes the choice (mouse or keys 1/2/3, arrows) and
// the ticked aspects, and posts them to /api/judgement. Each form has its
// own submission id, so a retry after a network error is counted once.
"use strict";

const token = new URLSearchParams(location.search).get("token") || "";
const $ = (id) => document.getElementById(id);
let current = null;   // the pair being judged
let outcome = null;   // "left" | "tie" | "right"
let submission = null;
let sending = false;

function say(text, error = false) {
  $("message").textContent = text;
  $("message").className = error ? "error" : "";
}

async function api(path, options = {}) {
  const headers = Object.assign({ Authorization: "Bearer " + token }, options.headers || {});
  const res = await fetch(path, Object.assign({}, options, { headers }));
  const body = await res.json().catch(() => ({ error: "HTTP " + res.status }));
  if (!res.ok) throw Object.assign(new Error(body.error || "HTTP " + res.status), { status: res.status });
  return body;
}

function newSubmissionId() {
  if (window.crypto && crypto.randomUUID) return crypto.randomUUID();
  return Date.now().toString(36) + "-" + Math.random().toString(36).slice(2);
}

function aspectRows(side, aspects) {
  const table = $("aspects-" + side);
  table.innerHTML = "<tr><th>aspect</th><th>satisfactory</th><th>needs improvement</th></tr>";
  aspects.forEach((aspect, i) => {
    const row = table.insertRow();
    row.insertCell().textContent = aspect;
    for (const kind of ["satisfactory", "needs_improvement"]) {
      const cell = row.insertCell();
      cell.className = "box";
      const box = document.createElement("input");
      box.type = "checkbox";
      box.id = `${side}-${kind}-${i}`;
      box.dataset.aspect = aspect;
      box.dataset.kind = kind;
      box.setAttribute("aria-label", `${side} video: ${aspect} ${kind.replace("_", " ")}`);
      box.addEventListener("change", () => {  // one verdict per aspect and video
        const other = $(`${side}-${kind === "satisfactory" ? "needs_improvement" : "satisfactory"}-${i}`);
        if (box.checked) other.checked = false;
      });
      cell.appendChild(box);
    }
  });
}

function showEpisodes(side, videos) {
  const bar = $("episodes-" + side);
  bar.innerHTML = videos.length > 1 ? "Episode: " : "";
  const video = $("video-" + side);
  videos.forEach((url, k) => {
    if (videos.length < 2) return;
    const b = document.createElement("button");
    b.type = "button";
    b.textContent = String(k + 1);
    b.addEventListener("click", () => {
      video.src = url;
      video.play().catch(() => {});
      bar.querySelectorAll("button").forEach((x) => x.classList.toggle("current", x === b));
    });
    if (k === 0) b.classList.add("current");
    bar.appendChild(b);
  });
  video.src = videos[0] || "";
  if (!videos.length) say("A video is missing for individual " + current[side].id, true);
}

function choose(o) {
  if (!current) return;
  outcome = o;
  for (const x of ["left", "tie", "right"]) $("choose-" + x).setAttribute("aria-pressed", String(x === o));
  $("side-left").className = "side" + (o === "left" ? " chosen" : o === "tie" ? " tie" : "");
  $("side-right").className = "side" + (o === "right" ? " chosen" : o === "tie" ? " tie" : "");
  $("submit").disabled = false;
}

function ticked(side, kind) {
  return [...document.querySelectorAll(`#aspects-${side} input[data-kind="${kind}"]`)]
    .filter((b) => b.checked).map((b) => b.dataset.aspect);
}

async function submit() {
  if (!current || !outcome || sending) return;
  sending = true;
  $("submit").disabled = true;
  const body = {
    assignment: current.assignment, submission, outcome,
    left: { satisfactory: ticked("left", "satisfactory"), needs_improvement: ticked("left", "needs_improvement") },
    right: { satisfactory: ticked("right", "satisfactory"), needs_improvement: ticked("right", "needs_improvement") },
  };
  for (let attempt = 0; ; ++attempt) {
    try {
      await api("/api/judgement", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
      say("Saved. Next pair…");
      break;
    } catch (e) {
      if (e.status === 409) {  // judged already (another tab) or the round closed: move on
        say("Not saved: " + e.message, true);
        break;
      }
      if (e.status || attempt >= 4) {  // the server answered: retrying the same form would not help
        say("Not saved: " + e.message, true);
        sending = false;
        $("submit").disabled = false;
        return;
      }
      say("The server is not answering; trying again…", true);
      await new Promise((r) => setTimeout(r, 1000 * (attempt + 1)));
    }
  }
  sending = false;
  await next();
}

async function next() {
  current = null;
  outcome = null;
  $("submit").disabled = true;
  for (const x of ["left", "tie", "right"]) $("choose-" + x).setAttribute("aria-pressed", "false");
  $("side-left").className = $("side-right").className = "side";
  try {
    const pair = await api("/api/pair");
    if (pair.assignment === null) {
      $("pair").hidden = true;
      $("status").textContent = pair.message;
      setTimeout(next, 5000);  // a new round may open
      return;
    }
    current = pair;
    submission = newSubmissionId();
    $("status").textContent = `Round ${pair.round}: watch both videos, choose the better one, tick what you noticed.`;
    for (const side of ["left", "right"]) {
      aspectRows(side, pair.aspects);
      showEpisodes(side, pair[side].videos);
    }
    $("pair").hidden = false;
    document.body.dataset.assignment = String(pair.assignment);
    playBoth(true);
  } catch (e) {
    $("status").textContent = "Cannot load a pair: " + e.message;
    if (!e.status) setTimeout(next, 3000);
  }
}

function playBoth(start) {
  const videos = [$("video-left"), $("video-right")];
  const play = start || videos.some((v) => v.paused);
  for (const v of videos) (play ? v.play().catch(() => {}) : v.pause());
}

function restartBoth() {
  for (const v of [$("video-left"), $("video-right")]) v.currentTime = 0;
  playBoth(true);
}

document.addEventListener("keydown", (e) => {
  if (e.target instanceof HTMLInputElement && e.key === " ") return;  // space ticks a focused box
  const keys = { "1": "left", ArrowLeft: "left", "2": "tie", ArrowDown: "tie", "3": "right", ArrowRight: "right" };
  if (keys[e.key]) choose(keys[e.key]);
  else if (e.key === "Enter") submit();
  else if (e.key === " ") playBoth(false);
  else if (e.key === "r" || e.key === "R") restartBoth();
  else return;
  e.preventDefault();
});
for (const x of ["left", "tie", "right"]) $("choose-" + x).addEventListener("click", () => choose(x));
$("submit").addEventListener("click", submit);
$("play-both").addEventListener("click", () => playBoth(false));
$("restart-both").addEventListener("click", restartBoth);
next();
