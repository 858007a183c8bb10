"""The side-by-side peer benchmark of `cargo xtask bench-peers` (SPEC §6).

Runs, in one process on one machine, the SPEC §6 task — the 6-DOF arm
following its task path, position only — in roboticstoolbox-python
(`ik_LM` through its Python API and its C entry, FK + Jacobian), Pinocchio
(FK + Jacobian, a Gauss–Newton loop and the one-step loops in Python) and
modik (the Python API; the Rust benches' numbers come from `--rust`),
checks that every implementation solves the same task (models agree, and
errors, iterations and failures per sample agree), times the ranking from
Python against the command line, and a Ray-sharded ranking against one
process, and writes REPORT.md and report.json.

Run by `cargo xtask bench-peers` in its venv; not part of the package.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path as FsPath

import numpy as np

import modik

# The task (SPEC §6): Newton to 1e-9 m at every sample, at most 50 steps;
# the one-step loops damped with λ = 1e-4 m.
TOL_M = 1e-9
MAX_STEPS = 50
DAMPING_M = 1e-4
# Two implementations of the same arithmetic agree to rounding: errors of
# order 1e-16 m per operation over a few hundred operations per sample.
SAME_TASK_M = 1e-12


def timed(run, repeats: int) -> tuple[float, object]:
    """The median wall time of `repeats` runs of `run()`, s, and its last
    result."""
    times, result = [], None
    for _ in range(repeats):
        started = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - started)
    return statistics.median(times), result


def per_call(call, count: int, repeats: int = 5) -> float:
    """The median over `repeats` of the mean time of `count` calls, s."""
    def batch():
        for _ in range(count):
            call()

    return timed(batch, repeats)[0] / count


# --- the arm in each peer -------------------------------------------------

def arm_elements(arm: modik.Arm) -> list:
    return json.loads(arm.to_json())["elements"]


def axis_name(axis) -> str:
    for name, unit in zip("xyz", np.eye(3)):
        if np.allclose(axis, unit, atol=0, rtol=0):
            return name
    raise SystemExit(f"axis {axis}: only joints about x, y or z are converted")


def rtb_ets(arm: modik.Arm):
    import roboticstoolbox as rtb

    ET = rtb.ET
    ets = rtb.ETS()
    for element in arm_elements(arm):
        if element["type"] == "fixed":
            if any(element.get("rotation_vector_rad", [0, 0, 0])):
                raise SystemExit("rotated fixed elements are not converted")
            for value, make in zip(element.get("translation_m", [0, 0, 0]), (ET.tx, ET.ty, ET.tz)):
                if value:
                    ets *= make(value)
        else:
            joint = {"revolute": (ET.Rx, ET.Ry, ET.Rz), "prismatic": (ET.tx, ET.ty, ET.tz)}
            ets *= joint[element["type"]]["xyz".index(axis_name(element["axis"]))]()
    return ets


def pin_model(arm: modik.Arm):
    import pinocchio as pin

    model = pin.Model()
    parent, placement = 0, pin.SE3.Identity()
    for element in arm_elements(arm):
        if element["type"] == "fixed":
            rotation = pin.exp3(np.array(element.get("rotation_vector_rad", [0, 0, 0]), float))
            step = pin.SE3(rotation, np.array(element.get("translation_m", [0, 0, 0]), float))
            placement = placement * step
        else:
            axis = axis_name(element["axis"])
            joints = {
                "revolute": {"x": pin.JointModelRX, "y": pin.JointModelRY, "z": pin.JointModelRZ},
                "prismatic": {"x": pin.JointModelPX, "y": pin.JointModelPY, "z": pin.JointModelPZ},
            }
            parent = model.addJoint(parent, joints[element["type"]][axis](), placement, element["name"])
            placement = pin.SE3.Identity()
    tool = model.addFrame(pin.Frame("tool", parent, placement, pin.FrameType.OP_FRAME))
    return model, model.createData(), tool


class Pin:
    """Pinocchio's FK + Jacobian of the tool origin, position rows."""

    def __init__(self, arm):
        import pinocchio as pin

        self.pin = pin
        self.model, self.data, self.tool = pin_model(arm)

    def fk_jacobian(self, q):
        pin = self.pin
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacement(self.model, self.data, self.tool)
        J = pin.getFrameJacobian(self.model, self.data, self.tool, pin.LOCAL_WORLD_ALIGNED)
        return self.data.oMf[self.tool].translation, J[:3]

    def fk(self, q):
        self.pin.forwardKinematics(self.model, self.data, q)
        return self.pin.updateFramePlacement(self.model, self.data, self.tool).translation


class Rtb:
    """roboticstoolbox's FK + Jacobian (its C++ kernels through Python)."""

    def __init__(self, arm):
        self.ets = rtb_ets(arm)

    def fk_jacobian(self, q):
        return self.ets.eval(q)[:3, 3], self.ets.jacob0(q)[:3]


# --- the task, per implementation ----------------------------------------

def newton_loop(kinematics, targets, q_start):
    """Min-norm Newton to TOL_M per sample, warm started: per sample the
    steps taken and the final error; a sample is failed after MAX_STEPS."""
    q = np.array(q_start, float)
    steps, errors = np.zeros(len(targets), int), np.zeros(len(targets))
    for k, x in enumerate(targets):
        for step in range(MAX_STEPS + 1):
            p, J = kinematics.fk_jacobian(q)
            e = x - p
            error = np.linalg.norm(e)
            if error < TOL_M or step == MAX_STEPS:
                break
            q = q + J.T @ np.linalg.solve(J @ J.T, e)
        steps[k], errors[k] = step, error
    return steps, errors


def one_step_loop(kinematics, targets, q_start, closed: bool):
    """One damped step per sample: closed loop Δ_k = x_k − p(q_{k−1}) (sample
    0 too), open loop Δ_k = x_k − x_{k−1} (no step at sample 0)."""
    q = np.array(q_start, float)
    errors = np.zeros(len(targets))
    for k, x in enumerate(targets):
        p, J = kinematics.fk_jacobian(q)
        if closed or k > 0:
            delta = x - p if closed else x - targets[k - 1]
            q = q + J.T @ np.linalg.solve(J @ J.T + DAMPING_M**2 * np.eye(3), delta)
            p = kinematics.fk_jacobian(q)[0]
        errors[k] = np.linalg.norm(x - p)
    return errors


def rtb_ik(ets, targets, q_start, c_entry: bool):
    """roboticstoolbox's ik_LM per sample (Chan's method, one search, no
    joint limits, position mask), warm started, to E = ½|e|² < ½ TOL_M²."""
    from roboticstoolbox.ets.fknm import IK_LM_c

    mask = np.array([1.0, 1, 1, 0, 0, 0])
    tol = 0.5 * TOL_M**2
    q = np.array(q_start, float)
    Tep = np.eye(4)
    iterations, success = np.zeros(len(targets), int), np.zeros(len(targets), bool)
    solutions = np.zeros((len(targets), len(q)))
    for k, x in enumerate(targets):
        Tep[:3, 3] = x
        if c_entry:
            q, ok, its, _, _ = IK_LM_c(ets._fknm, Tep, q, MAX_STEPS, 1, tol, False, mask, 1.0, "chan")
        else:
            solution = ets.ik_LM(Tep, q0=q, ilimit=MAX_STEPS, slimit=1, tol=tol, mask=mask,
                                 joint_limits=False)
            q, ok, its = solution.q, solution.success, solution.iterations
        q = np.asarray(q, float)
        iterations[k], success[k], solutions[k] = its, ok, q
    return iterations, success, solutions


# --- the report ----------------------------------------------------------

def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rust", type=FsPath, required=True, help="the Rust benches' numbers (JSON)")
    parser.add_argument("--cli", type=FsPath, required=True, help="a release `modik` binary")
    parser.add_argument("--repo", type=FsPath, required=True)
    parser.add_argument("--out", type=FsPath, required=True)
    parser.add_argument("--ray-modules", type=int, default=8)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    rust = json.loads(args.rust.read_text())
    repeats = args.repeats

    arm = modik.Arm.builtin("arm")
    q_start = np.array(arm.q_start)
    peers = {"pinocchio": Pin(arm), "roboticstoolbox": Rtb(arm)}
    report: dict = {"machine": platform.platform(), "python": sys.version.split()[0],
                    "date": time.strftime("%Y-%m-%d"), "checks": [], "tasks": {}}
    import pinocchio
    import roboticstoolbox
    report["versions"] = {"modik": modik.__version__, "pin": pinocchio.__version__,
                          "roboticstoolbox-python": roboticstoolbox.__version__,
                          "numpy": np.__version__}

    def check(name: str, ok: bool, detail: str, peer: bool = False) -> None:
        """A check of the comparison (`peer=False`: a failure fails the run)
        or a peer's own result (`peer=True`: reported, e.g. samples a peer
        fails to solve)."""
        report["checks"].append({"check": name, "ok": bool(ok), "detail": detail, "peer": peer})
        status = "ok" if ok else ("PEER FAILS" if peer else "FAILED")
        print(f"{status}: {name}: {detail}", flush=True)

    # The models are the same arm.
    rng = np.random.default_rng(1)
    worst = {name: 0.0 for name in peers}
    worst_j = {name: 0.0 for name in peers}
    for _ in range(100):
        q = rng.uniform(-np.pi, np.pi, arm.dof)
        p = arm.fk(q)[:3, 3]
        J = arm.jacobian(q)[3:]
        for name, peer in peers.items():
            pp, pj = peer.fk_jacobian(q)
            worst[name] = max(worst[name], np.abs(pp - p).max())
            worst_j[name] = max(worst_j[name], np.abs(pj - J).max())
    for name in peers:
        check(f"{name} model = modik's arm", worst[name] < SAME_TASK_M and worst_j[name] < SAME_TASK_M,
              f"FK within {worst[name]:.1e} m, position Jacobian within {worst_j[name]:.1e} at 100 random q")

    # Kinematics per call.
    q = rng.uniform(-np.pi, np.pi, arm.dof)
    calls = {
        "modik Arm.fk": per_call(lambda: arm.fk(q), 20000, repeats),
        "modik Arm.jacobian": per_call(lambda: arm.jacobian(q), 20000, repeats),
        "modik Arm.fk + Arm.jacobian": per_call(lambda: (arm.fk(q), arm.jacobian(q)), 20000, repeats),
        "pinocchio FK + J (Python)": per_call(lambda: peers["pinocchio"].fk_jacobian(q), 20000, repeats),
        "pinocchio FK (Python)": per_call(lambda: peers["pinocchio"].fk(q), 20000, repeats),
        "roboticstoolbox eval + jacob0 (Python)": per_call(lambda: peers["roboticstoolbox"].fk_jacobian(q), 20000, repeats),
    }
    report["calls_s"] = calls

    for dt in (1e-3, 1e-4):
        path = modik.Path.curve("arm-sinusoid", dt=dt)
        targets = path.points
        n = len(targets)
        task: dict = {"points": n, "newton": {}, "closed_loop": {}, "open_loop": {}}
        # Newton: modik from Python, both solvers.
        reference = None
        for solver in ("normal-equations", "svd"):
            seconds, tracked = timed(lambda: modik.track(arm, path, solver=solver), repeats)
            task["newton"][f"modik.track ({solver})"] = seconds
            if reference is None:
                reference = tracked
        steps_m = reference.diagnostics["iterations"]
        check(f"modik Newton dt={dt:g}", reference.error.max() < TOL_M,
              f"{n} samples, max error {reference.error.max():.2e} m, {steps_m.sum()} steps")
        # Pinocchio Gauss–Newton in Python.
        seconds, (steps_p, errors_p) = timed(lambda: newton_loop(peers["pinocchio"], targets, q_start),
                                              max(1, repeats // 2))
        task["newton"]["pinocchio Gauss–Newton loop (Python)"] = seconds
        same = np.array_equal(steps_p, steps_m)
        check(f"pinocchio Newton dt={dt:g} = modik's",
              errors_p.max() < TOL_M and same,
              f"max error {errors_p.max():.2e} m, steps per sample {'equal' if same else 'DIFFER'} "
              f"({steps_p.sum()} against {steps_m.sum()}), failures {(errors_p >= TOL_M).sum()}")
        # roboticstoolbox ik_LM, Python API and C entry.
        ets = peers["roboticstoolbox"].ets
        for label, c_entry in (("roboticstoolbox ik_LM (Python API)", False),
                               ("roboticstoolbox ik_LM (C entry IK_LM_c)", True)):
            seconds, (its, ok, solutions) = timed(lambda: rtb_ik(ets, targets, q_start, c_entry), repeats)
            task["newton"][label] = seconds
            errors_r = np.array([np.linalg.norm(arm.fk(s)[:3, 3] - x) for s, x in zip(solutions, targets)])
            failed = np.flatnonzero(~ok | (errors_r >= TOL_M))
            check(f"{label} dt={dt:g}", failed.size == 0,
                  f"failures {failed.size}" + (f" (first at sample {failed[0]}, then warm-started "
                                               f"from its last iterate)" if failed.size else "")
                  + f", max error {errors_r.max():.2e} m by modik's FK, {its.sum()} iterations "
                  f"(its count includes the final check; modik's Newton takes {steps_m.sum()} steps)",
                  peer=True)
        # The one-step loops.
        for mode, closed in (("closed_loop", True), ("open_loop", False)):
            name = mode.replace("_", "-")
            seconds, tracked = timed(lambda: modik.track(arm, path, mode=name, solver="normal-equations"),
                                     repeats)
            task[mode]["modik.track (normal-equations)"] = seconds
            task[mode]["modik.track (svd)"] = timed(lambda: modik.track(arm, path, mode=name), repeats)[0]
            for peer_name, peer in peers.items():
                seconds, errors = timed(lambda: one_step_loop(peer, targets, q_start, closed),
                                        max(1, repeats // 2))
                task[mode][f"{peer_name} one-step loop (Python)"] = seconds
                gap = np.abs(errors - tracked.error).max()
                check(f"{peer_name} {name} dt={dt:g} = modik's", gap < SAME_TASK_M,
                      f"per-sample errors within {gap:.1e} m (max error {errors.max():.2e} m)")
        report["tasks"][f"{dt:g}"] = task

    # Ranking from Python against the command line.
    simple = modik.Catalog.builtin("simple-robot")
    curved = modik.Path.curve("curved-sinusoid")
    python_rank = timed(lambda: modik.rank(simple, curved), 4 * repeats)[0]
    cli_rank = timed(lambda: subprocess.run([str(args.cli), "rank", "--quiet"], check=True,
                                            capture_output=True), 4 * repeats)[0]
    report["rank_s"] = {"python": python_rank, "cli": cli_rank}

    # Ray: shards of a pool merged against one process.
    import ray

    pool_file = args.repo / "catalogs" / "pool-10.toml"
    description = json.loads(modik.Catalog.from_file(pool_file).to_json())
    description["modules"] = description["modules"][: args.ray_modules]
    pool = modik.Catalog.from_json(json.dumps(description), f"pool-10.toml, first {args.ray_modules}")
    path = modik.Path.curve("curved-sinusoid", dt=0.01)
    started = time.perf_counter()
    whole = modik.rank(pool, path, top=10)
    single = time.perf_counter() - started
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    from modik.distributed import rank_ray

    started = time.perf_counter()
    sharded = rank_ray(pool, path, 8, top=10)
    on_ray = time.perf_counter() - started
    ray.shutdown()
    check(f"Ray: 8 shards of the first {args.ray_modules} modules of pool-10 = one rank",
          sharded == whole, f"top 10 of {modik.configuration_count(pool)} configurations")
    report["ray"] = {"modules": args.ray_modules, "configurations": modik.configuration_count(pool),
                     "one_process_s": single, "ray_8_shards_s": on_ray}
    report["rust_ns"] = rust

    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    (args.out / "REPORT.md").write_text(markdown(report))
    print(f"wrote {args.out / 'REPORT.md'} and report.json")
    if not all(c["ok"] or c["peer"] for c in report["checks"]):
        sys.exit(1)


def micro(seconds: float) -> str:
    return f"{seconds * 1e6:.3g} µs"


def markdown(report: dict) -> str:
    lines = [
        "# Peer benchmark (SPEC §6 task)",
        "",
        f"{report['date']}, {report['machine']}, Python {report['python']}; "
        + ", ".join(f"{k} {v}" for k, v in report["versions"].items()) + ".",
        "Medians of repeated runs in one process; the Rust numbers are criterion medians of the",
        "same run of `cargo xtask bench-peers`.",
        "",
        "## Kinematics, one call",
        "",
        "| call | time |",
        "|---|---|",
    ]
    lines += [f"| {name} | {micro(s)} |" for name, s in report["calls_s"].items()]
    rust = report["rust_ns"]
    lines += [f"| modik Rust bench {name.split('/', 1)[1]} | {micro(ns * 1e-9)} |"
              for name, ns in rust.items() if name.startswith("kinematics/")]
    for dt, task in report["tasks"].items():
        n = task["points"]
        lines += ["", f"## The arm path at dt = {dt} ({n} points)", ""]
        for mode in ("newton", "closed_loop", "open_loop"):
            rows = dict(task[mode])
            for bench, ns in rust.items():
                if bench.startswith(f"dt={dt}/{mode}/"):
                    rows[f"modik Rust bench, {bench.split('/', 2)[2]}"] = ns * 1e-9
            base = rows.get("modik.track (normal-equations)")
            lines += [f"### {mode.replace('_', ' ')}", "", "| implementation | total | per point | × modik.track (normal-equations) |",
                      "|---|---|---|---|"]
            for name, seconds in sorted(rows.items(), key=lambda item: item[1]):
                ratio = f"{seconds / base:.1f}" if base else "—"
                lines.append(f"| {name} | {seconds * 1e3:.3g} ms | {micro(seconds / n)} | {ratio} |")
            lines.append("")
    r = report["rank_s"]
    lines += ["## Ranking from Python against the command line", "",
              "The simple robot on the curved sinusoid at dt = 0.001 (64 configurations):",
              f"`modik.rank` {r['python'] * 1e3:.3g} ms, `modik rank --quiet` (a whole process) "
              f"{r['cli'] * 1e3:.3g} ms: Python/CLI = {r['python'] / r['cli']:.2f}.", ""]
    ray_ = report["ray"]
    lines += ["## Ray", "",
              f"Top 10 of the first {ray_['modules']} modules of `catalogs/pool-10.toml` "
              f"({ray_['configurations']} configurations) on the curved sinusoid at dt = 0.01: "
              f"one process (2 threads) {ray_['one_process_s']:.3g} s, 8 Ray shards on a 2-CPU "
              f"local cluster {ray_['ray_8_shards_s']:.3g} s (cluster start excluded).", "",
              "## Checks (same task)", "", "| check | result | detail |", "|---|---|---|"]
    verdict = lambda c: "ok" if c["ok"] else ("**the peer fails**" if c["peer"] else "**FAILED**")
    lines += [f"| {c['check']} | {verdict(c)} | {c['detail']} |" for c in report["checks"]]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
