"""The CLI binary the tests compare against, and its JSON output."""

import json
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    binary = os.environ.get("OBSVERIFY_BINARY")
    if not binary:
        pytest.skip("OBSVERIFY_BINARY is not set (run through ctest)")

    def run(*args, expect=0):
        p = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        assert p.returncode == expect, p.stderr
        return p

    def run_json(*args):
        return json.loads(run(*args, "--json").stdout)

    run.json = run_json
    return run
