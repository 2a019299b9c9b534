"""Baseline for the front-end table: what the Python-based method does with
an LLM's reward before training starts, compile the source and define the
function (no type check; errors surface when the reward is first called).
Prints the median and 95th percentile in microseconds for box 13's source."""
import inspect
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'tests', 'python'))
import paper_rewards  # noqa: E402  (the printed functions, line wraps repaired)

SOURCE = inspect.getsource(paper_rewards.box13)

def once():
    t0 = time.perf_counter()
    namespace = {'np': paper_rewards.np}
    exec(compile(SOURCE, "reward.py", "exec"), namespace)
    return (time.perf_counter() - t0) * 1e6

n = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
once()
samples = sorted(once() for _ in range(n))
print(f"{statistics.median(samples):.0f} {samples[int(0.95 * (n - 1))]:.0f}")
