#!/usr/bin/env bash
# `revolvec report` in a real browser: a small simulated-feedback run of the
# fake trainer (2 islands, 3 generations of 4: fitness, ratings, lineage,
# statistics), one evaluation rendered to a video beside the best individual
# and a broken video file beside another, the report written, then
# report_page.test.mjs opens it from disk in Debian's Chromium (no console
# errors, every plot drawn, lineage links, a video loads, the broken one is
# marked, the screenshot is not blank); then a second seed of the same
# method and compare_page.test.mjs on the two side by side (--compare).
# Artifacts (runs, reports, screenshots) stay in OUT.
# Usage: report_browser_test.sh REVOLVEC FAKE_TRAINER OUT
set -euo pipefail
rv="$1"; fake="$2"; out="$3"
source "$(dirname "${BASH_SOURCE[0]}")/require_browser.sh"
rm -rf "$out"; mkdir -p "$out"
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

"$rv" report "$run" -o "$out/report.html" | tee "$out/report.log"
"$rv" report "$run" -o "$out/copied/report.html" --copy-media >>"$out/report.log" 2>&1
[ -s "$out/copied/report_media/individuals/$best_id/video_0.webm" ] || { echo "FAIL: --copy-media copied no video"; exit 1; }
node "$here/report_page.test.mjs" "$out/report.html" "$out/report.png"

# The comparison: the same method over a second seed.
"$rv" evolve "$root/examples/presets/quick.toml" --run-dir "$out/run_seed2" --plain \
  --set run.generations=3 --set run.individuals=4 --set run.islands=2 --set feedback.mode=simulated \
  --set run.seed=2 --set training.steps=1000 --set "$command" >"$out/evolve_seed2.log" 2>&1 \
  || { echo "FAIL: evolve (seed 2):"; tail "$out/evolve_seed2.log"; exit 1; }
"$rv" report "$run" "$out/run_seed2" --compare -o "$out/compare.html" | tee -a "$out/report.log"
node "$here/compare_page.test.mjs" "$out/compare.html" 2 "$out/compare.png"
echo "report_browser: 1 passed, 0 failed"
