#!/usr/bin/env python3
"""Alternating A/B timing of two bench_engine binaries on this noisy, shared machine.

usage: tests/bench/ab_pairs.py BENCH_A,BENCH_B PAIRS N REPS
  runs `BENCH --n N --kind mono --reps REPS` for A then B, PAIRS times, and prints each
  row's (wall coll/s, wall ev/s, CPU coll/s, CPU ev/s) with the load average, the medians,
  and the pair ratios of CPU events/s (B over A: above 1 means B is faster).
"""
import os
import statistics
import subprocess
import sys

bins = sys.argv[1].split(',')
pairs, n, reps = int(sys.argv[2]), sys.argv[3], sys.argv[4]
res = {b: [] for b in bins}
for _ in range(pairs):
    for b in bins:
        out = subprocess.run([b, '--n', n, '--kind', 'mono', '--reps', reps], capture_output=True, text=True,
                             check=True).stdout
        row = next(l.split() for l in out.splitlines() if l.split()[:2] == [n, 'mono'])
        res[b].append((float(row[2]), float(row[3]), float(row[5]), float(row[6])))
        print(os.path.basename(b), res[b][-1], round(os.getloadavg()[0], 2), flush=True)
for b in bins:
    print(b, 'median coll/s %.0f ev/s %.0f cpu coll/s %.0f cpu ev/s %.0f' %
          tuple(statistics.median(x[k] for x in res[b]) for k in range(4)))
a, c = bins
print('pair ratios cpu ev/s', [round(y[3] / x[3], 3) for x, y in zip(res[a], res[c])])
