#!/usr/bin/env python3
"""Side-by-side speed of one steady-state frequency point: backlash (exact method, a 400-point
sweep of Table 1 with b = 0.1 from 0.2 to 2.0, both directions) against SciPy's solve_ivp
(DOP853, rtol 1e-10, events at |d| = b, restarted at each crossing) doing the same steady-state
work: continue from the previous point's state, run period by period until the Poincare point
repeats (periods 1..4, to 1e-8), then sample two periods 512 times each for the measurements.

Usage: python3 benches/scipy_peer.py [--points N]   (needs numpy, scipy; builds nothing:
run `cargo build --release` first)."""
import argparse, subprocess, time, math, sys, os
import numpy as np
from scipy.integrate import solve_ivp

C, I, K, ALPHA, B, FM, FP = 0.05, 1.0, 1.0, 0.25, 0.1, 0.005, 0.03


def stage_of(d, v, t, w):
    if d > B or (d == B and v > 0):
        return 1
    if d < -B or (d == -B and v < 0):
        return -1
    return 0


def make_rhs(stage, w):
    slope = ALPHA if stage == 0 else 1.0
    offset = 0.0 if stage == 0 else -stage * (1 - ALPHA) * B
    def rhs(t, y):
        return [y[1], FM + FP * math.sin(w * t) - C / I * y[1] - K / I * (slope * y[0] + offset)]
    return rhs


def events_for(stage):
    def up(t, y): return y[0] - B
    def down(t, y): return y[0] + B
    up.terminal = down.terminal = True
    if stage == 0:
        up.direction, down.direction = 1, -1
        return [up, down]
    if stage == 1:
        up.direction = -1
        return [up]
    down.direction = 1
    return [down]


def advance(z, t0, t1, w, samples=None):
    """Integrates from (t0, z) to t1, restarting at every crossing; samples at given times."""
    t, y = t0, list(z)
    out = []
    while t < t1:
        st = stage_of(y[0], y[1], t, w)
        sol = solve_ivp(make_rhs(st, w), (t, t1), y, method="DOP853", rtol=1e-10, atol=1e-12,
                        events=events_for(st), dense_output=samples is not None)
        t_end = sol.t[-1]
        if samples is not None:
            sel = samples[(samples >= t) & (samples < t_end)] if t_end < t1 else samples[(samples >= t) & (samples <= t_end)]
            if len(sel):
                out.append(sol.sol(sel)[0])
        y = list(sol.y[:, -1])
        if sol.status == 1:  # crossing: land on the boundary and restart
            y[0] = B if y[0] > 0 else -B
        t = t_end
    return y, (np.concatenate(out) if out else np.array([]))


def steady_point(w, z):
    T = 2 * math.pi / w
    hist = [z]
    for n in range(1, 3000):
        z, _ = advance(z, 0.0, T, w)
        hist.append(z)
        for m in range(1, 5):
            if n >= m and math.hypot(z[0] - hist[n - m][0], z[1] - hist[n - m][1]) < 1e-8:
                times = np.arange(1024) * (2 * T / 1024)
                _, d = advance(z, 0.0, 2 * T, w, times)
                return z, (d.max() - d.min()) / 2
    return z, float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=8, help="SciPy frequency points (a subset of the sweep grid)")
    args = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    exe = os.path.join(root, "target", "release", "backlash")
    if not os.path.exists(exe):
        sys.exit("build first: cargo build --release")
    cmd = [exe, "sweep", "--preset", "table1_b01", "--from", "0.2", "--to", "2.0", "--points", "400", "--direction", "both"]
    best = min(_timed(cmd) for _ in range(5))
    ours = best / 800.0
    grid = np.linspace(0.2, 2.0, 400)
    # The same continuation step as the sweep: at spread-out places on the grid, settle on one
    # point (untimed), then time the next consecutive points, each continued from the last.
    per_place = 2
    places = np.linspace(20, 370, max(1, args.points // per_place)).astype(int)
    elapsed, timed = 0.0, 0
    for i in places:
        z, _ = steady_point(grid[i], [0.0, 0.0])
        t0 = time.perf_counter()
        for w in grid[i + 1 : i + 1 + per_place]:
            z, amp = steady_point(w, z)
            timed += 1
        elapsed += time.perf_counter() - t0
    scipy_per_point = elapsed / timed
    subset = range(timed)
    print(f"backlash exact: 400-point sweep, both directions, whole process: {best * 1e3:.1f} ms = {ours * 1e6:.1f} us per point")
    print(f"scipy solve_ivp DOP853 rtol 1e-10: {len(subset)} points, each continued from its grid neighbour: {scipy_per_point * 1e3:.1f} ms per point")
    print(f"ratio (scipy / backlash) per point: {scipy_per_point / ours:.0f}x")


def _timed(cmd):
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t


if __name__ == "__main__":
    main()
