"""`modik.track` against the command line's CSV, shapes, and failures."""

import csv

import numpy as np
import pytest

import modik
from conftest import run_cli

SLIDES = """
[[elements]]
type = "prismatic"
name = "x"
axis = [1.0, 0.0, 0.0]
limits_m = [0.0, 0.5]

[[elements]]
type = "prismatic"
name = "y"
axis = [0.0, 1.0, 0.0]
"""


@pytest.mark.parametrize("solver", ["svd", "normal-equations"])
@pytest.mark.parametrize("mode", ["newton", "closed-loop", "open-loop"])
def test_track_equals_the_cli_csv(cli, tmp_path, mode, solver):
    arm = modik.Arm.builtin("arm")
    path = modik.Path.curve("arm-sinusoid", dt=0.01)
    tracked = modik.track(arm, path, mode=mode, solver=solver)
    n = len(path)
    assert len(tracked) == n
    assert tracked.q.shape == (n, 6) and tracked.achieved.shape == (n, 3)
    assert tracked.targets.shape == (n, 3) and tracked.error.shape == (n,)
    assert np.array_equal(tracked.targets, path.points)
    run_cli(cli, "track", "--dt", "0.01", "--mode", mode, "--solver", solver, "-o", "q.csv", "-q",
            cwd=tmp_path)
    with open(tmp_path / "q.csv") as file:
        rows = list(csv.DictReader(file))
    assert len(rows) == n
    q = np.array([[float(row[f"q{i}_rad"]) for i in range(1, 7)] for row in rows])
    assert np.array_equal(tracked.q, q)
    for name in ["position_error_m", "iterations", "max_joint_jump", "joints_held"]:
        column = np.array([float(row[name]) for row in rows])
        assert np.array_equal(tracked.diagnostics[name], column), name
    error = np.linalg.norm(tracked.achieved - tracked.targets, axis=1)
    assert np.abs(error - tracked.error).max() < 1e-15
    if mode == "newton":
        assert tracked.error.max() < 1e-9


def test_diagnostics_are_one_array_per_field():
    tracked = modik.track(modik.Arm.builtin("arm"), modik.Path.curve("arm-sinusoid", dt=0.05))
    n = len(tracked)
    for name, values in tracked.diagnostics.items():
        assert values.shape == (n,), name
    assert tracked.diagnostics["flagged"].dtype == np.bool_
    assert tracked.diagnostics["iterations"].dtype == np.int64
    assert np.array_equal(tracked.diagnostics["sample"], np.arange(n))


def test_a_failed_sample_raises_with_the_samples_before_it():
    arm = modik.Arm.from_toml(SLIDES)
    line = np.array([[0.1 * k, 0.0, 0.0] for k in range(11)])
    with pytest.raises(modik.TrackingError, match="sample 6: with 'x' held at its limits") as raised:
        modik.track(arm, line)
    assert raised.value.sample == 6
    completed = raised.value.completed
    assert len(completed) == 6 and completed.q[5, 0] == 0.5
    reported = modik.track(arm, line, limits="report")
    # x leaves [0, 0.5] m at samples 6–10, and is flagged there.
    outside = reported.diagnostics["limit_violations"] > 0
    assert reported.error.max() < 1e-9
    assert np.array_equal(np.flatnonzero(outside), np.arange(6, 11))
    assert reported.diagnostics["flagged"][outside].all()


def test_bad_track_input_raises_value_error():
    arm = modik.Arm.builtin("arm")
    path = modik.Path.curve("arm-sinusoid", dt=0.05)
    with pytest.raises(ValueError, match="start has 2 values"):
        modik.track(arm, path, start=[0.0, 0.0])
    with pytest.raises(ValueError, match="mode: unknown mode 'fast'"):
        modik.track(arm, path, mode="fast")
    with pytest.raises(ValueError, match="solver: unknown step solver 'qr'"):
        modik.track(arm, path, solver="qr")
    with pytest.raises(ValueError, match="limits: unknown limit policy 'soft'"):
        modik.track(arm, path, limits="soft")
    with pytest.raises(ValueError, match=r"start\[0\] is inf, not a finite number"):
        modik.track(arm, path, start=[np.inf, 0, 0, 0, 0, 0])


def test_a_timor_assembly_tracks_the_path_it_draws(cli, tmp_path):
    from conftest import REPO

    database = REPO / "crates" / "modik-timor" / "tests" / "data" / "timor" / "IMPROV" / "modules.json"
    committed = REPO / "crates" / "modik-cli" / "tests" / "data" / "improv-path.csv"
    arm = modik.Arm.from_timor(database, "1-21-4-21-5-23-101")
    assert arm.dof == 6 and arm.joint_kinds == ["revolute"] * 6
    assert modik.Arm.from_timor(database, "1,21,4,21,5,23,101").fk([0.1] * 6).tolist() == (
        arm.fk([0.1] * 6).tolist())
    points = np.loadtxt(committed, delimiter=",", skiprows=3)
    start = [-0.26, 0.9, 1.11, 0.17, 2.26, 1.58]
    # The path's first point is the tool at the start it was drawn from
    # (both sides the same chain's forward kinematics).
    assert np.array_equal(arm.fk(start)[:3, 3], points[0])
    tracked = modik.track(arm, modik.Path(points), start=start)
    assert tracked.error.max() < 1e-9
    run_cli(cli, "track", str(database), "--assembly", "1-21-4-21-5-23-101", "--path",
            str(committed), "--start", ",".join(map(str, start)), "-o", "q.csv", "-q", cwd=tmp_path)
    with open(tmp_path / "q.csv") as file:
        rows = list(csv.DictReader(file))
    names = [f"{name}_rad" for name in arm.joint_names]
    q = np.array([[float(row[name]) for name in names] for row in rows])
    assert np.array_equal(tracked.q, q)
    with pytest.raises(ValueError, match="no module '9'"):
        modik.Arm.from_timor(database, "1-21-9-101")
    with pytest.raises(ValueError, match="pool-10.toml"):
        modik.Arm.from_timor(REPO / "catalogs" / "pool-10.toml", "1-21")


def test_a_free_start_follows_where_the_default_start_cannot(cli, tmp_path):
    from conftest import REPO

    database = REPO / "crates" / "modik-timor" / "tests" / "data" / "timor" / "IMPROV" / "modules.json"
    committed = REPO / "crates" / "modik-cli" / "tests" / "data" / "improv-path.csv"
    arm = modik.Arm.from_timor(database, "1-21-4-21-5-23-101")
    path = modik.Path(np.loadtxt(committed, delimiter=",", skiprows=3))
    # All joints at zero stretch the arm straight up: Newton's first step
    # is rank-deficient there.
    with pytest.raises(modik.TrackingError):
        modik.track(arm, path)
    tracked = modik.track(arm, path, start="free")
    assert tracked.error.max() < 1e-9
    run_cli(cli, "track", str(database), "--assembly", "1-21-4-21-5-23-101", "--path",
            str(committed), "--start", "free", "-o", "q.csv", "-q", cwd=tmp_path)
    with open(tmp_path / "q.csv") as file:
        rows = list(csv.DictReader(file))
    names = [f"{name}_rad" for name in arm.joint_names]
    assert np.array_equal(tracked.q, [[float(row[name]) for name in names] for row in rows])
    with pytest.raises(ValueError, match="start: unknown 'lower'"):
        modik.track(arm, path, start="lower")


def test_increments_from_reports_the_configuration_s_own_error(cli, tmp_path):
    arm = modik.Arm.builtin("arm")
    path = modik.Path.curve("arm-sinusoid", dt=0.01)
    catalog = modik.Catalog.builtin("simple-robot")
    tracked = modik.track(arm, path, increments_from=(catalog, "(14)"))
    assert tracked.configuration_error.shape == (len(path),)
    run_cli(cli, "track", "--increments-from", "(14)", "--dt", "0.01", "-o", "q.csv", "-q",
            cwd=tmp_path)
    with open(tmp_path / "q.csv") as file:
        rows = list(csv.DictReader(file))
    own = np.array([float(row["configuration_error_m"]) for row in rows])
    assert np.array_equal(tracked.configuration_error, own)
    assert np.array_equal(tracked.error, [float(row["position_error_m"]) for row in rows])
    # (14) has no joint for the path's third dimension: it misses the path
    # by about 25 cm, while the arm follows (14)'s own tool path closely.
    assert 0.2 < own.max() < 0.3 and tracked.error.max() < 0.02
    assert modik.track(arm, path).configuration_error is None
    with pytest.raises(ValueError, match="mode='newton' does not apply with increments_from"):
        modik.track(arm, path, mode="newton", increments_from=(catalog, "(14)"))
    with pytest.raises(ValueError, match="start='free' does not apply"):
        modik.track(arm, path, start="free", increments_from=(catalog, "(14)"))
    with pytest.raises(ValueError, match="no rotary_zx module"):
        modik.track(arm, path, increments_from=(catalog, "(123)"))
