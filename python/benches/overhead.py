"""What calling backlash from Python costs over the library itself, and over the command line.

    BACKLASH_BIN=target/release/backlash python python/benches/overhead.py

prints: one exact steady state's time in the library (no Python between calls), from Python
(the call alone, and with its document read), and a 400-point exact sweep from Python against
`backlash sweep` writing the same JSON (the command line's time includes its start and output).
Each figure is the best of several rounds (the machine's noise is one-sided)."""

import os
import signal
import subprocess
import threading
import time

import backlash
from backlash import _core

MODEL = backlash.Model.preset("table1_b01")


def best(rounds, f):
    return min(f() for _ in range(rounds))


def per_call(n, call):
    def once():
        began = time.perf_counter()
        for _ in range(n):
            call()
        return (time.perf_counter() - began) / n

    return once


def main():
    n = 2000
    library = best(5, lambda: _core.library_steady_seconds(MODEL, n) / n)
    called = best(5, per_call(n, lambda: backlash.steady(MODEL)))
    read = best(5, per_call(n, lambda: backlash.steady(MODEL).to_dict()))
    print(f"steady (table1_b01, exact): library {library * 1e6:.1f} us; from Python {called * 1e6:.1f} us "
          f"(+{(called - library) * 1e6:.1f}), its document read too {read * 1e6:.1f} us (+{(read - library) * 1e6:.1f})")
    binary = os.environ.get("BACKLASH_BIN")
    # The call and a column: what a script plots (the document is read only where asked).
    python = best(5, lambda: timed(lambda: backlash.sweep(MODEL, 0.6, 1.1, 400)["amplitude"]))
    read = best(5, lambda: timed(lambda: backlash.sweep(MODEL, 0.6, 1.1, 400).to_dict()))
    line = f"sweep (400 points, both ways): from Python {python:.3f} s ({read:.3f} s with its document read)"
    if binary:
        args = [binary, "sweep", "--preset", "table1_b01", "--from", "0.6", "--to", "1.1", "--points", "400", "--format", "json"]
        command = best(5, lambda: timed(lambda: subprocess.run(args, capture_output=True, check=True)))
        line += f", command line {command:.3f} s (ratio {python / command:.2f})"
    print(line)
    print(f"Ctrl-C: KeyboardInterrupt {interrupt_latency() * 1e3:.1f} ms after the signal")
    one = lambda: backlash.sweep(MODEL, 0.6, 1.1, 2000, direction="up")  # noqa: E731
    apart = best(3, lambda: timed(lambda: (one(), one())))
    together = best(3, lambda: timed(lambda: both(one)))
    print(f"two 2000-point sweeps: one after the other {apart:.3f} s, in two threads {together:.3f} s "
          f"({apart / together:.2f}x)")


def both(f):
    threads = [threading.Thread(target=f) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def timed(f):
    began = time.perf_counter()
    f()
    return time.perf_counter() - began


def interrupt_latency():
    sent = []

    def send():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.3, send)
    timer.start()
    try:
        backlash.sweep(MODEL, 0.6, 1.1, 200_000)
    except KeyboardInterrupt:
        return time.perf_counter() - sent[0]
    raise RuntimeError("the sweep ended before the interrupt")


if __name__ == "__main__":
    main()
