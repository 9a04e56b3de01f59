"""Long work from Python: the GIL released while a solver runs (other threads run, two
solves overlap), Ctrl-C raising KeyboardInterrupt and stopping the work, the progress
callback. Work is bounded by points, not by the clock; the clock only orders events."""

import os
import signal
import threading
import time

import pytest

import backlash

MODEL = backlash.Model.preset("table1_b01")


def long_sweep(points=600, **kwargs):
    return backlash.sweep(MODEL, 0.6, 1.1, points, direction="up", **kwargs)


def test_other_threads_run_while_a_solver_does():
    worker = threading.Thread(target=long_sweep, args=(2000,))
    count = 0
    worker.start()
    while worker.is_alive():
        count += 1
    worker.join()
    # With the GIL held for the whole sweep this loop would not run until it ended.
    assert count > 1000, count


def test_two_threads_solve_at_once():
    spans = {}

    def solve(name):
        began = time.perf_counter()
        long_sweep(2000)
        spans[name] = (began, time.perf_counter())

    threads = [threading.Thread(target=solve, args=(n,)) for n in ("a", "b")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    (a0, a1), (b0, b1) = spans["a"], spans["b"]
    # One after the other (the GIL held), the spans would not overlap.
    assert a0 < b1 and b0 < a1, spans


def test_ctrl_c_stops_the_work_and_raises_keyboard_interrupt():
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    began = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        # 200,000 points take minutes: only the interrupt ends this.
        long_sweep(200_000)
    timer.join()
    assert time.perf_counter() - began < 60
    # The library is free again at once.
    assert backlash.steady(MODEL, 0.8).period == 1


def test_progress_is_reported_and_its_exceptions_cancel():
    seen = []
    # 6,000 points take longer than the 50 ms between calls.
    response = long_sweep(6000, progress=lambda done, total: seen.append((done, total)))
    assert len(response) == 6000
    assert seen and all(total == 6000 and 0 <= done <= total for done, total in seen), seen[:3]
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)

    def stop(done, total):
        raise RuntimeError(f"stopped at {done} of {total}")

    with pytest.raises(RuntimeError, match="stopped at"):
        long_sweep(200_000, progress=stop)
