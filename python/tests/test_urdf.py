"""URDF out and in against the peers: Pinocchio and yourdfpy load every
exported configuration of the built-in catalogs and agree with modik's
forward kinematics; roboticstoolbox loads the UR5 written from its DH table."""

import io

import numpy as np
import pytest

import modik
from conftest import REPO

# Both peers compose the same dozen unit-scale transforms from the same
# decimal text: a few hundred ulp at most.
FK_TOL = 1e-12
UR5 = REPO / "crates" / "modik-urdf" / "tests" / "ur5.urdf"


def exported():
    for name in ["simple-robot", "three-stage-robot"]:
        catalog = modik.Catalog.builtin(name)
        for label in catalog.configurations():
            yield catalog, label


def pin_q(model, q):
    """Pinocchio's configuration vector for joint values `q`: a continuous
    joint is (cos θ, sin θ)."""
    values = []
    for joint, value in zip(list(model.joints)[1:], q):
        values += [np.cos(value), np.sin(value)] if joint.nq == 2 else [value]
    return np.array(values)


def test_pinocchio_loads_every_export_and_agrees_with_modik():
    import pinocchio as pin

    rng = np.random.default_rng(11)
    count = 0
    for catalog, label in exported():
        arm = catalog.arm(label)
        model = pin.buildModelFromXML(catalog.to_urdf(label))
        data = model.createData()
        tool = model.getFrameId("tool", pin.FrameType.BODY)
        assert [model.names[i] for i in range(1, model.njoints)] == arm.joint_names
        for _ in range(5):
            q = rng.uniform(-1.0, 1.0, arm.dof)
            pin.framesForwardKinematics(model, data, pin_q(model, q))
            assert np.abs(data.oMf[tool].homogeneous - arm.fk(q)).max() < FK_TOL, label
        count += 1
    assert count == 64 + 15


def test_yourdfpy_loads_every_export_and_agrees_with_modik():
    import yourdfpy

    rng = np.random.default_rng(12)
    for catalog, label in exported():
        arm = catalog.arm(label)
        robot = yourdfpy.URDF.load(io.StringIO(catalog.to_urdf(label)), load_meshes=False,
                                   build_scene_graph=True)
        assert list(robot.actuated_joint_names) == arm.joint_names
        for _ in range(5):
            q = rng.uniform(-1.0, 1.0, arm.dof)
            robot.update_cfg(q)
            pose = robot.get_transform("tool", "base")
            assert np.abs(pose - arm.fk(q)).max() < FK_TOL, label


def test_an_exported_urdf_reads_back_as_the_configurations_arm():
    catalog = modik.Catalog.from_file(REPO / "catalogs" / "pool-12.toml")
    rng = np.random.default_rng(13)
    for label in ["1-2-3-4", "C-9-B-8-A", "5-6-7"]:
        arm, back = catalog.arm(label), modik.Arm.from_urdf(catalog.to_urdf(label))
        assert back.joint_names == arm.joint_names
        q = rng.uniform(-1.0, 1.0, arm.dof)
        assert np.abs(back.fk(q) - arm.fk(q)).max() < FK_TOL
    with pytest.raises(ValueError, match="configuration 1-Z"):
        catalog.to_urdf("1-Z")


def test_roboticstoolbox_loads_the_ur5_and_agrees_with_modik():
    import roboticstoolbox as rtb

    robot = rtb.ERobot.URDF(str(UR5))
    arm = modik.Arm.from_file(UR5)
    assert robot.n == arm.dof == 6
    rng = np.random.default_rng(14)
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 6)
        assert np.abs(robot.fkine(q, end="tool0").A - arm.fk(q)).max() < FK_TOL
    with pytest.raises(ValueError, match="no link 'hand'"):
        modik.Arm.from_file(UR5, tip="hand")
    tracked = modik.track(arm, modik.Path.curve("arm-sinusoid"),
                          start=[3.1416, -2.0, 1.6, -1.2, -1.57, 0.0])
    assert tracked.error.max() < 1e-9
