"""Writes what Timor 1.1.1 computes for the two sample databases: counts of
Science2019 search spaces, the order of its assemblies, and forward
kinematics of assemblies at given joint values."""
import itertools, json, sys
import numpy as np
from timor.Module import ModulesDB, ModuleAssembly
from timor.configuration_search.LiuIterator import Science2019

out = {"counts": [], "orders": [], "fk": []}
spaces = [
    ("IMPROV", dict(min_dof=2, max_dof=2)),
    ("IMPROV", dict(min_dof=4, max_dof=4)),
    ("IMPROV", dict(min_dof=6, max_dof=6)),
    ("IMPROV", dict()),
    ("IMPROV", dict(max_dof=6, max_links_after_last_joint=1)),
    ("IMPROV", dict(min_dof=2, max_dof=4, min_links_between_joints=1, max_links_between_joints=2,
                    max_links_before_first_joint=1, max_links_after_last_joint=2)),
    ("geometric_primitive_modules", dict(min_dof=1, max_dof=1)),
    ("geometric_primitive_modules", dict(min_dof=2, max_dof=2)),
    ("geometric_primitive_modules", dict(min_dof=3, max_dof=3)),
    ("geometric_primitive_modules", dict(min_dof=0, max_dof=3, max_links_between_joints=1,
                                         max_links_before_first_joint=1, max_links_after_last_joint=1)),
    ("geometric_primitive_modules", dict(min_dof=1, max_dof=3, min_links_between_joints=1, max_links_between_joints=2)),
]
dbs = {n: ModulesDB.from_name(n) for n in ("IMPROV", "geometric_primitive_modules")}
for name, opts in spaces:
    out["counts"].append({"database": name, "options": opts, "count": len(Science2019(dbs[name], **opts))})
orders = [
    ("geometric_primitive_modules", dict(min_dof=1, max_dof=2), None),
    ("geometric_primitive_modules", dict(min_dof=0, max_dof=2, max_links_between_joints=1,
                                         max_links_before_first_joint=1, max_links_after_last_joint=1), None),
    ("IMPROV", dict(min_dof=4, max_dof=4), 1500),
    ("IMPROV", dict(min_dof=6, max_dof=6, max_links_between_joints=1), None),
    ("geometric_primitive_modules", dict(min_dof=3, max_dof=3, max_links_between_joints=1), None),
    ("IMPROV", dict(min_dof=2, max_dof=4, min_links_between_joints=1, max_links_between_joints=2,
                    max_links_before_first_joint=1, max_links_after_last_joint=2), 1500),
]
for name, opts, limit in orders:
    it = Science2019(dbs[name], **opts)
    labels = ['-'.join(a.original_module_ids) for a in itertools.islice(it, limit)]
    entry = {"database": name, "options": opts, "labels": labels}
    if len(labels) > 2000:  # keep every 16th and the last 64
        entry["indices"] = [i for i in range(len(labels)) if i % 16 == 0 or i >= len(labels) - 64]
        entry["labels"] = [labels[i] for i in entry["indices"]]
    out["orders"].append(entry)
rng = np.random.default_rng(2019)
fk = [
    ("IMPROV", ["1", "21", "101"]),
    ("IMPROV", ["1", "21", "4", "21", "5", "23", "101"]),
    ("IMPROV", ["1", "22", "14", "15", "8", "29", "6", "22", "16"]),
    ("IMPROV", ["1", "23", "7", "23", "12"]),
    ("IMPROV", ["1", "29", "29", "21", "13"]),
    ("geometric_primitive_modules", ["base", "J2", "eef"]),
    ("geometric_primitive_modules", ["base", "J1", "eef"]),
    ("geometric_primitive_modules", ["base", "J2", "l_15", "J1", "i_30", "J2", "eef"]),
    ("geometric_primitive_modules", ["base", "J1", "l_45", "l_30", "l_15", "J2", "i_45", "J2", "eef"]),
    ("geometric_primitive_modules", ["base", "i_15", "J2", "J2", "l_30", "eef"]),
]
for name, chain in fk:
    a = ModuleAssembly.from_serial_modules(dbs[name], chain)
    r = a.to_pin_robot()
    for _ in range(3):
        lo, hi = r.joint_limits
        q = rng.uniform(lo, hi)
        out["fk"].append({"database": name, "modules": chain, "q": q.tolist(),
                          "tool": r.fk(q).homogeneous.tolist()})
json.dump(out, sys.stdout, indent=1)
