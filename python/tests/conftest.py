"""Shared fixtures: the repository, the `modik` command line (built by cargo
from the main workspace, so results can be compared with it), and one Ray
cluster for the session."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

import modik

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `modik` binary of the main workspace (built if needed; set
    MODIK_CLI to use another)."""
    if "MODIK_CLI" in os.environ:
        return Path(os.environ["MODIK_CLI"])
    subprocess.run(
        ["cargo", "build", "--quiet", "--locked", "-p", "modik-cli"], cwd=REPO, check=True
    )
    return REPO / "target" / "debug" / "modik"


def run_cli(cli: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    """Runs the command line; fails the test with its stderr if it fails."""
    done = subprocess.run([str(cli), *args], cwd=cwd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done


def cli_results(cli: Path, tmp_path: Path, *args: str) -> list:
    """The `results` of `modik rank ARGS --json`."""
    out = tmp_path / "rank.json"
    run_cli(cli, "rank", *args, "--json", str(out), "--quiet", cwd=tmp_path)
    return json.loads(out.read_text())["results"]


def pool_prefix(n: int) -> modik.Catalog:
    """The first `n` modules of catalogs/pool-10.toml."""
    pool = modik.Catalog.from_file(REPO / "catalogs" / "pool-10.toml")
    description = json.loads(pool.to_json())
    description["modules"] = description["modules"][:n]
    description["name"] = f"pool-10, first {n}"
    return modik.Catalog.from_json(json.dumps(description), f"pool-10.toml, first {n} modules")


@pytest.fixture(scope="session")
def ray_cluster():
    """A real single-node Ray cluster (Ray 2.61 has no in-process local
    mode), started once: a few seconds."""
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def pytest_sessionfinish(session, exitstatus):
    """A skipped test is a test that did not run: fail the session (pytest
    already fails when no test was collected, exit status 5)."""
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = len(reporter.stats.get("skipped", [])) if reporter else 0
    if skipped and exitstatus == 0:
        session.exitstatus = 1
