#!/usr/bin/env bash
# Batched reward cost of two builds side by side: runs each build's
# bench_reward in alternation (so both meet the same load) and prints, per
# paper reward, the median ns per environment at N = 1024 of each and the
# median of the per-round ratios. For checking that a change to the
# compiler does not slow the paper's programs down, e.g.
#   git worktree add /tmp/base BASE && cmake -S /tmp/base -B /tmp/base/build -G Ninja \
#     -DCMAKE_BUILD_TYPE=RelWithDebInfo && ninja -C /tmp/base/build bench_reward
#   bench/compare_builds.sh /tmp/base/build build 5
set -euo pipefail
base="$1" new="$2" rounds="${3:-5}"
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
for ((i = 0; i < rounds; ++i)); do
  for side in base new; do
    dir="$base"; [ "$side" = new ] && dir="$new"
    "$dir/bench/bench_reward" | grep -A6 "ns per environment, batched" | grep "(box " | sed "s/^/$side /" >> "$out"
  done
done
/usr/bin/python3 - "$out" "$rounds" <<'PY'
import re, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    side = line.split()[0]
    box = re.search(r"\(box (\d+)\)", line).group(1)
    cells = [c.strip() for c in line.split("|")]
    rows.setdefault((box, side), []).append(float(cells[4]))  # N = 1024
print(f"| reward | base N = 1024 | new N = 1024 | new / base (median of {sys.argv[2]} rounds) |")
print("|---|---|---|---|")
for box in sorted({b for b, _ in rows}):
    base, new = rows[(box, "base")], rows[(box, "new")]
    ratio = statistics.median(n / b for b, n in zip(base, new))
    print(f"| box {box} | {statistics.median(base):.2f} | {statistics.median(new):.2f} | {ratio:.3f} |")
PY
