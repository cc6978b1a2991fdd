"""Shared fixtures: the gdcbf command line (GDCBF_BINARY, set by CTest) to compare results with."""

import json
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def gdcbf_cli():
    binary = os.environ.get("GDCBF_BINARY")
    if not binary:
        pytest.fail("GDCBF_BINARY is not set (CTest sets it to the built gdcbf)")

    def run(*args, check=True):
        return subprocess.run([binary, *map(str, args)], check=check, capture_output=True, text=True)

    return run


@pytest.fixture
def solution_json(gdcbf_cli, tmp_path):
    def solve(model, *options):
        out = tmp_path / "solution.json"
        gdcbf_cli("solve", model, "--out", out, *options)
        return json.loads(out.read_text())

    return solve
