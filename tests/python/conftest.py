"""Shared fixtures of the Python tests (run by CTest: tests/CMakeLists.txt sets VIDET_CLI, the
`videt` command built beside the module, and VIDET_DATA_DIR, the bundled scenes)."""
import os
import pathlib
import subprocess

import pytest

import videt


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("VIDET_CLI")
    assert path and os.path.exists(path), "VIDET_CLI must name the videt command (CTest sets it)"
    return path


@pytest.fixture(scope="session")
def data_dir():
    return pathlib.Path(os.environ.get("VIDET_DATA_DIR", pathlib.Path(__file__).parents[2] / "data"))


def run_cli(cli, *args, check=True):
    """Runs `videt ARGS...`; returns the completed process (text output)."""
    done = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    if check:
        assert done.returncode == 0, done.stderr
    return done


def cli_error(cli, *args):
    """The one-line message `videt ARGS...` fails with, without its "videt: error: " prefix."""
    done = run_cli(cli, *args, check=False)
    assert done.returncode == 1, done.stderr
    line = done.stderr.strip()
    assert line.startswith("videt: error: ") and "\n" not in line, line
    return line[len("videt: error: "):]


def gray_pair(data_dir, scene):
    folder = data_dir / "stereo" / scene
    return (videt.read_image(str(folder / "left.png"), gray=True), videt.read_image(str(folder / "right.png"), gray=True))
