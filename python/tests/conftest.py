"""Test settings: hypothesis keeps no example database (no files in the
tree); a failing example is printed with its seed to rerun it. The
``cli`` fixture runs this build's command line."""

import json
import os
import pathlib
import subprocess

import pytest
from hypothesis import settings

ROOT = pathlib.Path(__file__).resolve().parents[2]

settings.register_profile("railmodal", database=None, print_blob=True)
settings.load_profile("railmodal")


@pytest.fixture(scope="session")
def cli():
    binary = os.environ.get("RAILMODAL_BIN")
    if binary is None:
        binary = str(ROOT / "target" / "debug" / "railmodal")
        if not pathlib.Path(binary).exists():
            subprocess.run(["cargo", "build", "--quiet", "--bin", "railmodal"], cwd=ROOT, check=True)
    assert pathlib.Path(binary).exists(), f"no railmodal binary at {binary}"

    def run(*arguments, expect_json=True):
        done = subprocess.run([binary, *map(str, arguments)], cwd=ROOT, capture_output=True, text=True)
        assert done.returncode in (0, 1), done.stderr
        return json.loads(done.stdout) if expect_json else done.stdout

    return run
