#!/usr/bin/env python3
"""How many default steady-state verdicts a 32x search budget overturns, over a grid of w.

Runs `backlash steady --preset PRESET --omega W` at POINTS frequencies evenly from FROM to TO,
once with the default search and once with `--opt max_periods=128000` (32 times the default
4000), and lists every frequency where the two disagree on the verdict or the period.

Usage: python3 scripts/verdict_scan.py PRESET FROM TO [--points 200] [--binary target/release/backlash]
(build first: cargo build --release)."""
import argparse, json, subprocess
from concurrent.futures import ThreadPoolExecutor


def verdict(binary, preset, w, extra):
    out = subprocess.run([binary, "steady", "--preset", preset, "--omega", repr(w), "--format", "json", *extra],
                         capture_output=True, text=True)
    if out.returncode:
        return ("error: " + out.stderr.strip(), None)
    d = json.loads(out.stdout)
    return (d["exact_check"]["verdict"], d["period"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("preset")
    ap.add_argument("start", type=float)
    ap.add_argument("stop", type=float)
    ap.add_argument("--points", type=int, default=200)
    ap.add_argument("--binary", default="target/release/backlash")
    a = ap.parse_args()
    ws = [a.start + (a.stop - a.start) * i / (a.points - 1) for i in range(a.points)]
    both = lambda w: (w, verdict(a.binary, a.preset, w, []),
                      verdict(a.binary, a.preset, w, ["--opt", "max_periods=128000"]))
    with ThreadPoolExecutor(2) as pool:
        rows = list(pool.map(both, ws))
    kinds = {}
    for _, default, _ in rows:
        kinds[default[0]] = kinds.get(default[0], 0) + 1
    over = [(w, d, l) for w, d, l in rows if d != l]
    print(f"{a.preset} {a.start}..{a.stop}, {a.points} w: default verdicts {kinds}; overturned by 32x: {len(over)}")
    for w, d, l in over:
        print(f"  w = {w:.5f}: default {d} vs 32x {l}")


if __name__ == "__main__":
    main()
