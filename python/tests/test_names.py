"""The stub's names are the library's: every ``Literal`` alias of a choice
in ``_modik.pyi`` spells exactly the names the library's enum accepts (read
through ``modik._modik._names()``), and every string of every ``Literal``
in the stub is a name the library or the bindings accept."""

import ast

import pytest

import modik
from conftest import REPO

STUB = REPO / "python" / "modik" / "_modik.pyi"

# Names that are the bindings' own vocabulary, not a library enum's: the
# built-in catalogs and arm (`Catalog.builtin`, `Arm.builtin`) and the
# named counts of `verify`.
BINDINGS_NAMES = {"simple-robot", "three-stage-robot", "arm", "all", "none"}


def literal_strings(node):
    """The strings of `Literal[...]` node `node`, in order."""
    elements = node.slice.elts if isinstance(node.slice, ast.Tuple) else [node.slice]
    return [element.value for element in elements]


def is_literal(node):
    return (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name)
            and node.value.id == "Literal")


def stub():
    return ast.parse(STUB.read_text(encoding="utf-8"))


def literal_aliases():
    """The stub's module-level `Alias = Literal[...]`, by alias."""
    return {
        statement.targets[0].id: literal_strings(statement.value)
        for statement in stub().body
        if isinstance(statement, ast.Assign) and is_literal(statement.value)
    }


def test_names_cover_every_choice_of_the_stub():
    names = modik._modik._names()
    assert len(names) >= 3
    assert set(literal_aliases()) == set(names)


@pytest.mark.parametrize("alias", sorted(modik._modik._names()))
def test_each_alias_spells_the_library_names(alias):
    assert literal_aliases()[alias] == modik._modik._names()[alias], alias


def test_every_literal_string_of_the_stub_is_a_known_name():
    known = BINDINGS_NAMES.union(*modik._modik._names().values())
    literals = [node for node in ast.walk(stub()) if is_literal(node)]
    assert len(literals) >= 3
    unknown = sorted({name for node in literals for name in literal_strings(node)} - known)
    assert not unknown, f"names in {STUB.name} that no choice accepts: {unknown}"


def test_the_library_names_are_accepted():
    """Each name the library lists is accepted by the argument it names."""
    names = modik._modik._names()
    pool = modik.Catalog.builtin("simple-robot")
    path = modik.Path.curve("curved-sinusoid", dt=0.2)
    planar = modik.Path.curve("planar-sinusoid", points=7)
    for method in names["Method"]:
        assert modik.rank(pool, planar, top=1, method=method)
    for placement in names["Placement"]:
        assert modik.rank(pool, path, top=1, placement=placement)
    for start in names["Start"]:
        assert modik.rank(pool, path, top=1, start=start)
    for key in names["SortKey"]:
        assert modik.rank(pool, path, top=1, sort_by=key)
    arm = modik.Arm.builtin("arm")
    arm_path = modik.Path.curve("arm-sinusoid", dt=0.2)
    for mode in names["Mode"]:
        for solver in names["Solver"]:
            for limits in names["Limits"]:
                try:
                    modik.track(arm, arm_path, mode=mode, solver=solver, limits=limits)
                except modik.TrackingError:
                    pass  # the names were read; a run may still stop at a limit
    for curve in names["CurveName"]:
        modik.Path.curve(curve, points=3)
