"""The command line the package is held against: BACKLASH_BIN names the `backlash` binary
(`.ci/run` passes target/ci/backlash); without it the comparisons fail, saying so."""

import json
import os
import subprocess
from typing import Any, Dict, List

import pytest


def _binary() -> str:
    path = os.environ.get("BACKLASH_BIN")
    if not path or not os.path.isfile(path):
        pytest.fail("set BACKLASH_BIN to the backlash binary (cargo build --profile ci; target/ci/backlash)")
    return path


@pytest.fixture
def cli(tmp_path) -> Any:
    """`cli(*args)`: the command line's JSON document for `args` (with --format json)."""

    def run(*args: str) -> Dict[str, Any]:
        # A configuration folder of the test's own: no user's presets or themes.
        env = dict(os.environ, XDG_CONFIG_HOME=str(tmp_path), RAYON_NUM_THREADS="2")
        done = subprocess.run([_binary(), *args, "--format", "json"], capture_output=True, text=True, env=env)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)

    return run


@pytest.fixture
def cli_error(tmp_path) -> Any:
    """`cli_error(*args)`: the command line's one-line error for `args`, without `error: `."""

    def run(*args: str) -> str:
        env = dict(os.environ, XDG_CONFIG_HOME=str(tmp_path))
        done = subprocess.run([_binary(), *args], capture_output=True, text=True, env=env)
        assert done.returncode != 0, done.stdout
        lines: List[str] = done.stderr.strip().splitlines()
        assert len(lines) == 1, done.stderr
        return lines[0].removeprefix("error: ")

    return run
