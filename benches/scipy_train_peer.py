#!/usr/bin/env python3
"""Side-by-side speed of one gear train's steady state: backlash (exact method, `steady
--preset idler_train`, from rest) against SciPy's solve_ivp (DOP853, rtol 1e-10, an event on
each side of each clearance, restarted at every crossing) doing the same work: from rest, run
period by period until the Poincare point repeats (periods 1..4, to 1e-8 of its size), then
sample one period 64 times. The matrices are read from `backlash train show idler_train`, so
both solve the same train.

Usage: python3 benches/scipy_train_peer.py   (needs numpy, scipy; builds nothing: run
`cargo build --release` first). The criterion bench `train idler_train steady state from
rest` (cargo bench --bench solvers -- train) is backlash's own number without the process."""
import math, os, re, subprocess, sys, time
import numpy as np
from scipy.integrate import solve_ivp


def read_train(exe):
    text = subprocess.run([exe, "train", "show", "idler_train"], check=True, capture_output=True, text=True).stdout
    lines = text.splitlines()

    def matrix(title):
        i = next(k for k, l in enumerate(lines) if l.startswith(title))
        rows = []
        for l in lines[i + 1 :]:
            if not l.startswith("  ["):
                break
            rows.append([float(x) for x in l.strip(" []").split(",")])
        return np.array(rows)

    def vector(text):
        return np.array([float(x) for x in text.strip(" []").split(",")])

    omega = float(re.search(r"omega = ([0-9.e+-]+)", text).group(1))
    mean = vector(next(l for l in lines if l.startswith("mean force")).split(":", 1)[1])
    harmonics = []
    for l in lines:
        m = re.match(r"harmonic order (\d+) phase ([0-9.e+-]+): F = (.*)", l)
        if m:
            harmonics.append((int(m.group(1)), float(m.group(2)), vector(m.group(3))))
    clearances = []
    for l in lines:
        m = re.match(r"clearance \d+: u = (\[.*?\]) \. q, stiffness ([0-9.e+-]+), stiffness_ratio ([0-9.e+-]+), "
                     r"drive_clearance ([0-9.e+-]+), back_clearance ([0-9.e+-]+)", l)
        if m:
            clearances.append((vector(m.group(1)), float(m.group(2)), float(m.group(3)), float(m.group(4)), float(m.group(5))))
    return matrix("mass M"), matrix("damping C"), matrix("stiffness K"), mean, harmonics, omega, clearances


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    exe = os.path.join(root, "target", "release", "backlash")
    if not os.path.exists(exe):
        sys.exit("build first: cargo build --release")
    M, C, K, F0, harmonics, w, clearances = read_train(exe)
    n = len(F0)
    Minv = np.linalg.inv(M)

    def region(u, v, c):
        _, _, _, bp, bm = c
        if u > bp or (u == bp and v > 0):
            return 1
        if u < -bm or (u == -bm and v < 0):
            return -1
        return 0

    def rhs_for(regions):
        def rhs(t, y):
            q, v = y[:n], y[n:]
            f = F0 + sum(F * math.sin(h * w * t + p) for h, p, F in harmonics) - C @ v - K @ q
            for (d, k, a, bp, bm), r in zip(clearances, regions):
                u = d @ q
                fs = a * u if r == 0 else (u - bp + a * bp if r == 1 else u + bm - a * bm)
                f = f - d * (k * fs)
            return np.concatenate([v, Minv @ f])
        return rhs

    def events_for(regions):
        out = []
        for (d, _, _, bp, bm), r in zip(clearances, regions):
            for level, direction, wanted in ((bp, 1, r == 0), (bp, -1, r == 1), (-bm, -1, r == 0), (-bm, 1, r == -1)):
                if wanted:
                    e = (lambda d, level: lambda t, y: d @ y[:n] - level)(d, level)
                    e.terminal, e.direction = True, direction
                    out.append(e)
        return out

    def advance(z, t0, t1, samples=None):
        t, y, out = t0, np.array(z, float), []
        while t < t1:
            regions = [region(d @ y[:n], d @ y[n:], c) for c in clearances for d in [c[0]]]
            sol = solve_ivp(rhs_for(regions), (t, t1), y, method="DOP853", rtol=1e-10, atol=1e-12,
                            events=events_for(regions), dense_output=True)
            t_end = sol.t[-1]
            if samples is not None:
                sel = samples[(samples >= t) & ((samples < t_end) if t_end < t1 else (samples <= t_end))]
                if len(sel):
                    out.append(sol.sol(sel))
            y = sol.y[:, -1]
            # Past the crossing: a step beyond it so the next region is entered.
            if sol.status == 1:
                y = sol.sol(min(t_end + 1e-12, t1))
                t_end = min(t_end + 1e-12, t1)
            t = t_end
        return y, out

    T = 2 * math.pi / w
    t0 = time.perf_counter()
    z, hist, period = np.zeros(2 * n), [np.zeros(2 * n)], None
    for k in range(1, 4000):
        z, _ = advance(z, 0.0, T)
        hist.append(z)
        for m in range(1, 5):
            if k >= m and np.abs(z - hist[k - m]).max() < 1e-8 * (1 + np.abs(z).max()):
                period = m
                break
        if period:
            break
    _, samples = advance(z, 0.0, period * T, np.arange(64 * period) * T / 64)
    scipy = time.perf_counter() - t0
    ours = min(_timed([exe, "steady", "--preset", "idler_train", "--format", "csv"]) for _ in range(5))
    print(f"scipy solve_ivp DOP853 rtol 1e-10: idler_train steady state from rest, period {period} "
          f"after {k} periods: {scipy * 1e3:.1f} ms")
    print(f"backlash exact, whole process (`steady --preset idler_train`), best of 5: {ours * 1e3:.1f} ms")
    print(f"ratio (scipy / backlash): {scipy / ours:.0f}x (against the criterion bench's number, divide scipy by it)")


def _timed(cmd):
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t


if __name__ == "__main__":
    main()
