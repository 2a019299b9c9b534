// The admin page: the run's open round (individuals awaiting judgement,
// comparisons per individual), both ratings with Bradley-Terry intervals,
// the evaluators, and the button that closes the round.
"use strict";

const token = new URLSearchParams(location.search).get("token") || "";
document.getElementById("report-link").href = "/admin/report?token=" + encodeURIComponent(token);
const $ = (id) => document.getElementById(id);

async function api(path, options = {}) {
  const res = await fetch(path, Object.assign({}, options, { headers: { Authorization: "Bearer " + token } }));
  const body = await res.json().catch(() => ({ error: "HTTP " + res.status }));
  if (!res.ok) throw new Error(body.error || "HTTP " + res.status);
  return body;
}

function cells(row, values) {
  for (const v of values) row.insertCell().textContent = v;
}

function render(s) {
  $("summary").textContent = `Run ${s.run} (${s.env}), generation ${s.generation}, rating by ${s.rating}, ` +
    `at least ${s.min_comparisons} comparisons per new individual; ${s.comparisons} judgements so far.`;
  const r = s.open_round;
  $("round").textContent = r
    ? `Generation ${r.generation}: ${r.individuals.length} individuals, ${r.awaiting.length} awaiting judgement` +
      (r.awaiting.length ? ` (${r.awaiting.join(", ")})` : "") + (r.complete ? " — every individual has enough comparisons." : ".")
    : "No round is open (the loop opens one when a generation is trained).";
  $("close-round").disabled = !r;
  const body = $("ratings").tBodies[0];
  body.innerHTML = "";
  const rows = [...s.ratings].sort((a, b) => b.elo - a.elo);
  for (const x of rows) {
    const row = body.insertRow();
    cells(row, [x.id, x.generation, x.in_round ? "yes" : "", x.comparisons, x.elo.toFixed(1),
      `${x.bt.toFixed(1)} (${x.bt_lower.toFixed(0)} to ${x.bt_upper.toFixed(0)})`]);
    const f = row.insertCell();
    f.className = "feedback";
    f.textContent = x.feedback;
  }
  const ev = $("evaluators").tBodies[0];
  ev.innerHTML = "";
  for (const e of s.evaluators) cells(ev.insertRow(), [e.name, e.role, e.judged]);
  $("rounds").innerHTML = "";
  for (const x of s.rounds) {
    const li = document.createElement("li");
    li.textContent = `generation ${x.generation}: ${x.status}`;
    $("rounds").appendChild(li);
  }
}

async function refresh() {
  try {
    render(await api("/api/admin/status"));
  } catch (e) {
    $("message").textContent = "Cannot read the run: " + e.message;
  }
}

$("close-round").addEventListener("click", async () => {
  if (!confirm("Close the round? The ratings are computed now and the evolution goes on.")) return;
  try {
    const r = await api("/api/admin/close", { method: "POST" });
    $("message").textContent = `Round ${r.closed} closed: ${r.ratings} individuals rated.`;
  } catch (e) {
    $("message").textContent = "Not closed: " + e.message;
  }
  await refresh();
});
refresh();
setInterval(refresh, 3000);
