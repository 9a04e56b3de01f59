"""The README's example runs on a fresh install: the hysteresis figure of table1_b01."""

import pathlib
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "hysteresis.py"


def test_the_hysteresis_example_draws_both_sweeps_and_the_branch(tmp_path):
    figure = tmp_path / "hysteresis.png"
    done = subprocess.run([sys.executable, str(EXAMPLE), str(figure)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "400 sweep points" in done.stdout and "2 folds" in done.stdout, done.stdout
    assert figure.read_bytes().startswith(b"\x89PNG")
