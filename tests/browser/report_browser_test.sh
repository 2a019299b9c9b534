#!/usr/bin/env bash
# `revolvec report` in a real browser: a small simulated-feedback run of the
# fake trainer (2 islands, 3 generations of 4: fitness, ratings, lineage,
# statistics), one evaluation rendered to a video beside the best individual
# and a broken video file beside another, LLM calls and compile results
# added to its database (llm_rows), the report written, then
# report_page.test.mjs opens it from disk in Debian's Chromium (no console
# errors, every plot drawn, the compile-rate plot and the LLM overview among
# them, lineage links, a video loads, the broken one is marked, the
# screenshot is not blank); then a second seed of the same
# method (training longer, so the two runs' step counts interleave) and
# compare_page.test.mjs on the two side by side (--compare).
# Artifacts (runs, reports, screenshots) stay in OUT.
# Usage: report_browser_test.sh REVOLVEC FAKE_TRAINER OUT
set -euo pipefail
rv="$1"; fake="$2"; out="$3"
source "$(dirname "${BASH_SOURCE[0]}")/require_browser.sh"
rm -rf "$out"; mkdir -p "$out"

# The run uses the offline operator, so nothing in it exercises the report's
# LLM parts. This records, into run.db $1, what the LLM operator would have
# for each individual: a call per reply (the first named by the operation,
# a repair as "repair 1"), one failed attempt retried, the tokens and cost
# on the calls and summed on the individual, and whether the first reply
# checked. In generation g the first g slots needed a repair, so the
# first-reply rate falls 4/4, 3/4, 2/4 while every proposal checks after
# repair. Totals: 16 calls (1 failed), 16980 tokens, cost 0.0238 (at 1 and
# 4 per million prompt and completion tokens); 9 of 12 on the first reply.
llm_rows() {
  /usr/bin/python3 - "$1" <<'PY'
import json, sqlite3, sys, time
db = sqlite3.connect(sys.argv[1])
def call(g, slot, attempt, purpose, prompt, completion, retry=0, error=""):
    request = json.dumps({"model": "fixture", "messages": [{"role": "user", "content": purpose}]})
    response = "" if error else json.dumps({"choices": [{"message": {"content": "```rv ...```"}}],
                                            "usage": {"prompt_tokens": prompt, "completion_tokens": completion}})
    cost = (prompt * 1 + completion * 4) / 1e6
    db.execute("INSERT INTO llm_calls(generation, slot, attempt, purpose, request, response, http_status, "
               "prompt_tokens, completion_tokens, latency_ms, retry, error, created_at, finish_reason, estimated, "
               "cost) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,0,?)",
               (g, slot, attempt, purpose, request, response, 503 if error else 200, prompt, completion, 850.0,
                retry, error, time.time(), "" if error else "stop", cost))
    return prompt + completion, cost
rows = db.execute("SELECT id, generation, slot, attempt, operator FROM individuals").fetchall()
for ind, g, slot, attempt, op in rows:
    operation = op.split(":")[0]
    repaired = slot < g
    used = []
    if (g, slot) == (1, 2):
        used.append(call(g, slot, attempt, operation, 0, 0, error="HTTP 503: the server is busy"))
    used.append(call(g, slot, attempt, operation, 900, 150, retry=len(used)))
    if repaired:
        used.append(call(g, slot, attempt, "repair 1", 1300, 160))
    db.execute("UPDATE individuals SET llm_calls=?, llm_tokens=?, llm_cost=?, compiled_first_try=?, "
               "repair_rounds=? WHERE id=?",
               (len(used), sum(t for t, _ in used), sum(c for _, c in used), 0 if repaired else 1, int(repaired), ind))
db.commit()
PY
}
run="$out/run"
command="training.command=['$fake', '{program}', '--task', '{task}', '--steps', '{steps}', '--seed', '{seed}', '--out', '{out}']"
"$rv" evolve "$root/examples/presets/quick.toml" --run-dir "$run" --plain \
  --set run.generations=3 --set run.individuals=4 --set run.islands=2 --set feedback.mode=simulated \
  --set training.steps=1000 --set "$command" >"$out/evolve.log" 2>&1 || { echo "FAIL: evolve:"; tail "$out/evolve.log"; exit 1; }

best="$("$rv" runs show "$run" --json | node -e '
  const r = JSON.parse(require("fs").readFileSync(0, "utf8"));
  const rated = r.individuals.filter((i) => i.fitness !== null).sort((a, b) => b.fitness - a.fitness);
  console.log(rated[0].id, rated[0].train_dir, rated[rated.length - 1].id);')"
read -r best_id best_dir other_id <<<"$best"
"$rv" render "$best_dir/eval_0.traj" --output "$run/individuals/$best_id/video_0.webm" --width 160 --height 120 \
  >"$out/render.log" 2>&1 || { echo "FAIL: render:"; cat "$out/render.log"; exit 1; }
echo "not a video" >"$run/individuals/$other_id/video_0.webm"
llm_rows "$run/run.db"

"$rv" report "$run" -o "$out/report.html" | tee "$out/report.log"
"$rv" report "$run" -o "$out/copied/report.html" --copy-media >>"$out/report.log" 2>&1
[ -s "$out/copied/report_media/individuals/$best_id/video_0.webm" ] || { echo "FAIL: --copy-media copied no video"; exit 1; }
node "$here/report_page.test.mjs" "$out/report.html" "$out/report.png"

# The comparison: the same method over a second seed.
"$rv" evolve "$root/examples/presets/quick.toml" --run-dir "$out/run_seed2" --plain \
  --set run.generations=3 --set run.individuals=4 --set run.islands=2 --set feedback.mode=simulated \
  --set run.seed=2 --set training.steps=1500 --set "$command" >"$out/evolve_seed2.log" 2>&1 \
  || { echo "FAIL: evolve (seed 2):"; tail "$out/evolve_seed2.log"; exit 1; }
"$rv" report "$run" "$out/run_seed2" --compare -o "$out/compare.html" | tee -a "$out/report.log"
node "$here/compare_page.test.mjs" "$out/compare.html" 2 "$out/compare.png"
echo "report_browser: 1 passed, 0 failed"
