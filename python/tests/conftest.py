"""Shared fixtures: the checkout's bundled recordings and the walkcompass command to compare with."""
import os
import pathlib
import shutil
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
DATA = REPO / "data"
SAMPLE = DATA / "sample"
PALM = DATA / "fixtures" / "inria-iphone5-palm"


def cli_path():
    """The walkcompass command: $WALKCOMPASS_CLI, else the checkout's build/, else PATH."""
    env = os.environ.get("WALKCOMPASS_CLI")
    if env:
        return env
    built = REPO / "build" / "walkcompass"
    if built.exists():
        return str(built)
    return shutil.which("walkcompass")


@pytest.fixture(scope="session")
def cli():
    path = cli_path()
    if not path or not os.access(path, os.X_OK):
        pytest.fail("the walkcompass command is needed to compare with: build it (cmake --build "
                    "build) or set WALKCOMPASS_CLI")

    def run(*args):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done.stdout

    return run
