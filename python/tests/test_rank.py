"""`modik.rank` and `modik.merge` against the command line's JSON, shards,
options and errors."""

import json
import threading
import time

import numpy as np
import pytest

import modik
from conftest import REPO, cli_results, pool_prefix, run_cli


def test_rank_equals_the_cli_json(cli, tmp_path):
    simple = modik.Catalog.builtin("simple-robot")
    path = modik.Path.curve("curved-sinusoid", dt=0.01)
    assert modik.rank(simple, path) == cli_results(cli, tmp_path, "--dt", "0.01")
    pool = pool_prefix(5)
    (tmp_path / "pool.json").write_text(pool.to_json())
    options = dict(top=7, sort_by="max-error", weights={"error": 10.0}, verify=3)
    cli_args = ["pool.json", "--dt", "0.02", "--top", "7", "--sort-by", "max-error",
                "--weight-error", "10", "--verify", "3"]
    results = modik.rank(pool, modik.Path.curve("curved-sinusoid", dt=0.02), **options)
    assert len(results) == 7
    assert results == cli_results(cli, tmp_path, *cli_args)
    # A path from a file and the same points as an array.
    points = modik.Path.curve("circle", points=40).points
    np.savetxt(tmp_path / "circle.csv", points, delimiter=",", header="x_m,y_m,z_m",
               comments="", fmt="%.17g")
    three = modik.Catalog.builtin("three-stage-robot")
    (tmp_path / "three.toml").write_text(three.to_toml())
    assert modik.rank(three, points, method="track", placement="path-at-tool") == cli_results(
        cli, tmp_path, "three.toml", "--path", "circle.csv", "--method", "track",
        "--placement", "path-at-tool")


def test_results_have_the_documented_fields():
    results = modik.rank(modik.Catalog.builtin("simple-robot"),
                         modik.Path.curve("curved-sinusoid", dt=0.01), top=5)
    assert [r["rank"] for r in results] == [1, 2, 3, 4, 5]
    costs = [r["verified"]["cost"] for r in results]
    assert costs == sorted(costs)
    for field in ["label", "configuration", "index", "cost", "cost_terms", "max_error_m",
                  "method", "evaluated_as", "verified"]:
        assert field in results[0], field


@pytest.mark.parametrize("count", [1, 2, 3, 7])
def test_merged_shards_equal_one_rank(count):
    pool = pool_prefix(6)
    path = modik.Path.curve("curved-sinusoid", dt=0.05)
    whole = modik.rank(pool, path, top=25)
    parts = [modik.rank(pool, path, top=25, shard=(i, count), threads=1) for i in range(count)]
    assert all(isinstance(part, str) for part in parts)
    assert modik.merge(list(reversed(parts))) == whole
    assert modik.merge(parts, 10) == whole[:10]


def test_python_parts_merge_on_the_command_line(cli, tmp_path):
    pool = pool_prefix(5)
    path = modik.Path.curve("curved-sinusoid", dt=0.05)
    files = []
    for i in range(3):
        file = tmp_path / f"part{i}.json"
        file.write_text(modik.rank(pool, path, top=12, shard=(i, 3)))
        files.append(file.name)
    run_cli(cli, "merge", *files, "--json", "merged.json", cwd=tmp_path)
    merged = json.loads((tmp_path / "merged.json").read_text())["results"]
    assert merged == modik.rank(pool, path, top=12)


@pytest.mark.parametrize(
    "options, message",
    [
        (dict(method="newton"), "method: unknown method 'newton' (expected auto, simple-ik, planar or track)"),
        (dict(sort_by="speed"), "sort_by: unknown sort key 'speed'"),
        (dict(placement="tool"), "placement: unknown placement 'tool'"),
        (dict(start="upper"), "start: unknown start 'upper' (expected free, lower or middle)"),
        (dict(weights={"mass": 1.0}), "weights: unknown 'mass'"),
        (dict(weights={"error": -1.0}), "cost weight `error` is -1"),
        (dict(verify="some"), "verify='some'"),
        (dict(top=0), "top=0"),
        (dict(threads=0), "0 threads: must be at least 1"),
        (dict(shard=(3, 3)), "shard 3 of 3"),
        (dict(method="planar"), "planar"),
    ],
)
def test_bad_options_raise_value_error_with_the_message(options, message):
    with pytest.raises(ValueError) as raised:
        modik.rank(modik.Catalog.builtin("simple-robot"),
                   modik.Path.curve("curved-sinusoid", dt=0.05), **options)
    assert message in str(raised.value), str(raised.value)


def test_a_twelve_module_pool_is_refused_at_once():
    pool = modik.Catalog.from_file(REPO / "catalogs" / "pool-12.toml")
    started = time.perf_counter()
    with pytest.raises(ValueError, match="1302061344 configurations, more than the 100000000"):
        modik.rank(pool, modik.Path.curve("curved-sinusoid", dt=0.01))
    assert time.perf_counter() - started < 1.0


def test_bad_parts_are_refused():
    with pytest.raises(ValueError, match="part 0: not a part of a split ranking"):
        modik.merge(["{"])
    with pytest.raises(ValueError, match="no parts to merge"):
        modik.merge([])
    path = modik.Path.curve("curved-sinusoid", dt=0.05)
    simple = modik.Catalog.builtin("simple-robot")
    parts = [modik.rank(simple, path, shard=(0, 2)), modik.rank(simple, path, shard=(1, 2), top=3)]
    with pytest.raises(ValueError, match="part 0 and part 1 are parts of different rankings"):
        modik.merge(parts)
    with pytest.raises(ValueError, match="1 of 2 shards given"):
        modik.merge(parts[:1])


def test_the_gil_is_released_while_ranking():
    pool = pool_prefix(6)
    path = modik.Path.curve("curved-sinusoid", dt=0.01)
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    started = time.perf_counter()
    modik.rank(pool, path, top=5, threads=1)
    elapsed = time.perf_counter() - started
    done.set()
    counter.join()
    # A held GIL would stop the counter for the whole call; released, it
    # ticks about once a millisecond (a tenth of that is ample margin).
    assert ticks > 0.1 * elapsed / 0.001, (ticks, elapsed)
