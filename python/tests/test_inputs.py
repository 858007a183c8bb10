"""Catalogs, arms and paths from text, files and built-in names; forward
kinematics and the Jacobian; bad input raises ValueError with the message."""

import json
import pickle
import time

import numpy as np
import pytest

import modik
from conftest import REPO

# Central differences of FK with step H have error O(H²·|FK'''|) ≈ 1e-10
# for the unit-scale arm; 1e-8 leaves room for rounding (ε/H ≈ 2e-11).
H = 1e-5
FD_TOL = 1e-8


def test_catalogs_from_text_files_and_names():
    simple = modik.Catalog.builtin("simple-robot")
    assert simple.labels == ["1", "2", "3", "4"] and len(simple) == 4
    assert simple.source == "built-in simple robot"
    again = modik.Catalog.from_toml(simple.to_toml())
    assert again.to_json() == simple.to_json()
    assert modik.Catalog.from_json(simple.to_json()).to_json() == simple.to_json()
    pool = modik.Catalog.from_file(REPO / "catalogs" / "pool-10.toml")
    assert len(pool) == 10 and pool.source.endswith("pool-10.toml")
    assert modik.configuration_count(pool) == 9_864_100
    assert pickle.loads(pickle.dumps(pool)).to_json() == pool.to_json()
    assert len(modik.Catalog.builtin("three-stage-robot")) == 3


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda: modik.Catalog.builtin("robot"), "unknown built-in catalog 'robot'"),
        (lambda: modik.Catalog.from_toml("modules = 3"), "invalid type"),
        (lambda: modik.Catalog.from_file("missing.toml"), "cannot read missing.toml"),
        (lambda: modik.Catalog.from_file(REPO / "README.md"), "unknown catalog format"),
        (lambda: modik.Arm.builtin("ur5"), "unknown built-in arm 'ur5'"),
        (lambda: modik.Arm.from_toml("[[elements]]\ntype = 'revolute'\nname = 'a'\naxis = [0, 0, 0]\n"), "zero"),
        (lambda: modik.Path(np.zeros((4, 2))), "shape (4, 2); expected (n, 3)"),
        (lambda: modik.Path([[0, 0, 0], [np.nan, 0, 0]]), "point 1 has a non-finite x coordinate"),
        (lambda: modik.Path([[0, 0, 0], [0, 0, 0]]), "are equal"),
        (lambda: modik.Path([[0, 0, 0], [1, 0, 0]], times=[1.0, 0.0]), "does not exceed the previous time"),
        (lambda: modik.Path.curve("helix"), "unknown curve 'helix'"),
        (lambda: modik.Path.curve("circle", dt=-1.0), "dt"),
        (lambda: modik.Path.curve("circle", dt=0.1, points=5), "not both"),
    ],
)
def test_bad_input_raises_value_error_with_the_message(make, message):
    with pytest.raises(ValueError) as raised:
        make()
    assert message.lower() in str(raised.value).lower(), str(raised.value)


def test_paths_from_arrays_and_curves():
    points = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0], [0.2, 0.1, 0.0]])
    path = modik.Path(points, times=[0.0, 0.5, 1.0])
    assert path.points.shape == (3, 3) and np.array_equal(path.points, points)
    assert np.array_equal(path.times, [0.0, 0.5, 1.0])
    assert path.source == "array of 3 points"
    assert modik.Path(points.tolist()).times is None
    curved = modik.Path.curve("curved-sinusoid", dt=0.01)
    assert len(curved) == 105 and curved.source == "curved-sinusoid at dt = 0.01"
    # The curve itself: (cos t, sin t, sin 15t) at t = π/3 + 0.01 k.
    t = np.pi / 3 + 0.01 * np.arange(105)
    expected = np.stack([np.cos(t), np.sin(t), np.sin(15 * t)], axis=1)
    # sin 15t at 15t ≈ 16–32 rad: the argument's rounding alone is up to
    # 32 ε ≈ 7e-15, and numpy's sin is not modik's.
    assert np.abs(curved.points - expected).max() < 1e-14
    assert len(modik.Path.curve("planar-sinusoid", points=7)) == 7
    assert len(modik.Path.curve("arm-sinusoid")) == 1048


def test_fk_and_jacobian_shapes_and_the_derivative_law():
    arm = modik.Arm.builtin("arm")
    assert arm.dof == 6 and arm.joint_names == ["q1", "q2", "q3", "q4", "q5", "q6"]
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 6)
        pose = arm.fk(q)
        assert pose.shape == (4, 4)
        rotation = pose[:3, :3]
        assert np.abs(rotation @ rotation.T - np.eye(3)).max() < 1e-14
        assert np.array_equal(pose[3], [0, 0, 0, 1])
        jacobian = arm.jacobian(q)
        assert jacobian.shape == (6, 6)
        for i in range(6):
            step = np.zeros(6)
            step[i] = H
            plus, minus = arm.fk(q + step), arm.fk(q - step)
            velocity = (plus[:3, 3] - minus[:3, 3]) / (2 * H)
            assert np.abs(velocity - jacobian[3:, i]).max() < FD_TOL
            # ω̂ = Ṙ Rᵀ: the angular column from the rotation's derivative.
            spin = (plus[:3, :3] - minus[:3, :3]) / (2 * H) @ rotation.T
            omega = np.array([spin[2, 1], spin[0, 2], spin[1, 0]])
            assert np.abs(omega - jacobian[:3, i]).max() < FD_TOL
    assert np.array_equal(arm.fk(list(q)), arm.fk(q))


def test_arm_files_and_bad_joint_values():
    arm = modik.Arm.builtin("arm")
    again = modik.Arm.from_json(arm.to_json())
    q = np.array(arm.q_start)
    assert np.abs(again.fk(q) - arm.fk(q)).max() < 1e-15
    with pytest.raises(ValueError, match="q has 5 values; the arm has 6 joints"):
        arm.fk(np.zeros(5))
    with pytest.raises(ValueError, match=r"q\[2\] is NaN, not a finite number"):
        arm.jacobian([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="cannot read"):
        modik.Arm.from_file("missing.toml")


def test_the_package_docstring_example_holds():
    import doctest

    assert doctest.testmod(modik).failed == 0


def _pool_of(n):
    """A catalog of `n` one-axis slides, as TOML text."""
    module = "[[modules]]\nlabel = '{}'\nkind = 'prismatic'\naxes = [[1.0, 0.0, 0.0]]\nmass_kg = 1.0\n"
    return modik.Catalog.from_toml("name = 'slides'\n" + "".join(module.format(i) for i in range(n)))


@pytest.mark.parametrize("n, count", [(12, 1302061344), (20, 6613313319248080000)])
def test_hostile_calls_raise_value_error(n, count):
    # configurations() of 12 modules tried a 31 GB allocation and aborted;
    # of 20 it raised PanicException, which `except Exception` misses.
    pool = _pool_of(n)
    with pytest.raises(ValueError, match=f"{count} configurations, more than the 100000000 allowed"):
        pool.configurations()
    assert len(_pool_of(3).configurations()) == 15
    path = modik.Path.curve("curved-sinusoid", dt=0.05)
    simple = modik.Catalog.builtin("simple-robot")
    parts = [modik.rank(simple, path, shard=(0, 1))]
    # merge(top=0) returned [] where rank(top=0) raises: both refuse it.
    with pytest.raises(ValueError, match="top=0: keep at least one configuration"):
        modik.merge(parts, 0)
    # 100,000 threads took 52 s to fail; refused at once.
    started = time.perf_counter()
    with pytest.raises(ValueError, match="threads: 100000 threads: more than the 1024 a run starts"):
        modik.rank(simple, path, threads=100000)
    with pytest.raises(ValueError, match="threads: 100000 threads"):
        modik.merge(parts, threads=100000)
    assert time.perf_counter() - started < 1.0


def test_forged_parts_are_refused_naming_the_part_result_and_field():
    # A part is data from another machine: merge checks it as `modik merge`
    # does (the same library code), and a part whose settings keep no
    # results is refused as top=0 is.
    path = modik.Path.curve("curved-sinusoid", dt=0.05)
    simple = modik.Catalog.builtin("simple-robot")
    parts = [json.loads(modik.rank(simple, path, shard=(i, 2))) for i in range(2)]
    forged = json.loads(json.dumps(parts[1]))
    forged["part"]["results"][0]["label"] = "(9)"
    with pytest.raises(ValueError, match=r"part 1: result 0 \(index \d+\): label is \(9\): its modules give"):
        modik.merge([json.dumps(parts[0]), json.dumps(forged)])
    forged = json.loads(json.dumps(parts[1]))
    forged["part"]["results"][0]["cost"] = -1.0
    with pytest.raises(ValueError, match="cost is -1: not a finite non-negative number"):
        modik.merge([json.dumps(parts[0]), json.dumps(forged)])
    zero = [json.loads(json.dumps(part)) for part in parts]
    for part in zero:
        part["settings"]["top"] = 0
    with pytest.raises(ValueError, match="top 0: keep at least one configuration"):
        modik.merge([json.dumps(part) for part in zero])
    assert modik.merge([json.dumps(part) for part in parts]) == modik.rank(simple, path)


def test_paths_too_large_for_memory_are_refused():
    # Path.curve at dt=1e-7 and track on it aborted at 5.7 GB. 90,000,000
    # points are within the sampler's own limit, 1e8, and beyond memory.
    with pytest.raises(ValueError, match="points, more than the .* that fit in 8 GiB on 0 threads"):
        modik.Path.curve("arm-sinusoid", points=90_000_000)
    # The bound is the one every command follows: a path that fits is read.
    assert len(modik.Path.curve("arm-sinusoid", points=1000).points) == 1000
