"""Errors are built with their fields and told apart by their type, never by their text.

* Every exception class of :mod:`leg_pin.errors` is a :class:`~leg_pin.errors.LegPinError`.
* The structured errors (a constructor taking the fields and composing the message) keep their
  fields, compose the message the tests elsewhere assert, and survive pickling (a helper process's
  error comes back whole).
* No module of leg_pin decides by matching an exception's text (``"..." in str(exc)``,
  ``str(exc).startswith(...)``, ``re.search(..., str(exc))``, a name holding ``str(exc)`` tested
  so), nor sets an attribute on an exception after building it (``err.sample = ...``,
  ``setattr(err, ...)``): an AST scan of every module, with the exemptions below and their reasons.
"""

from __future__ import annotations

import ast
import inspect
import pickle
import textwrap
from pathlib import Path

import numpy as np
import pytest
from helpers import assert_close

from leg_pin import errors
from leg_pin.errors import (
    GaitWorkspaceError,
    LegPinError,
    LegPinValueError,
    MujocoAssemblyError,
    PoseWorkspaceError,
    WorkspaceError,
)

PACKAGE = Path(errors.__file__).resolve().parent

#: (module path relative to leg_pin, line text) -> why it may match an exception's text. None
#: remain: an entry added here must say why the exception cannot be told by its type or a field.
TEXT_MATCH_EXEMPTIONS: dict[tuple[str, str], str] = {}
#: Likewise for attributes set on an exception after it is built. None remain.
ATTRIBUTE_EXEMPTIONS: dict[tuple[str, str], str] = {}


# ------------------------------------------------------------------------------ the hierarchy
def test_every_exception_class_of_errors_is_a_leg_pin_error():
    classes = [
        c for _, c in inspect.getmembers(errors, inspect.isclass) if c.__module__ == errors.__name__
    ]
    exceptions = [c for c in classes if issubclass(c, BaseException) and not issubclass(c, Warning)]
    assert {PoseWorkspaceError, GaitWorkspaceError, MujocoAssemblyError} <= set(exceptions)
    outside = [c for c in exceptions if not issubclass(c, LegPinError)]
    assert not outside, outside
    for cls in (PoseWorkspaceError, GaitWorkspaceError, MujocoAssemblyError):
        assert (
            issubclass(cls, WorkspaceError)
            and issubclass(cls, LegPinValueError)
            and issubclass(cls, ValueError)
        )


# ------------------------------------------------------------------------------ structured errors
def _round_trip(err: BaseException) -> BaseException:
    copy = pickle.loads(pickle.dumps(err))
    assert type(copy) is type(err) and str(copy) == str(err)
    return copy


def test_a_workspace_error_takes_its_fields_as_keywords():
    bare = WorkspaceError("outside")
    assert (bare.sample, bare.time_s, bare.foot_m, bare.limit) == (None, None, None, None)
    err = WorkspaceError(
        "outside", sample=4, time_s=0.25, foot_m=np.array([0.0, 0.1, -0.8]), limit="KFE limit"
    )
    assert str(err) == "outside" and err.args == ("outside",)
    assert err.sample == 4 and err.time_s == 0.25 and err.limit == "KFE limit"
    copy = _round_trip(err)
    assert copy.sample == 4 and copy.time_s == 0.25 and copy.limit == "KFE limit"
    assert_close(copy.foot_m, err.foot_m, atol=0.0, what="foot point after pickling")
    with pytest.raises(TypeError):
        WorkspaceError("outside", 4)  # the fields are keywords: no positional slip into the message


def test_the_kinematics_raise_a_pose_error_with_its_fields(params):
    from leg_pin.model.kinematics import inverse_kinematics

    feet = np.array(
        [[0.0, 0.0, -0.8], [0.0, 0.0, -0.8], [0.0, 0.0, 0.5]]
    )  # the third above the hip
    with pytest.raises(PoseWorkspaceError) as info:
        inverse_kinematics(feet, params)
    err = info.value
    assert (
        err.sample == 2
        and err.where == "sample 2"
        and err.what == "foot point outside the workspace"
    )
    assert_close(err.foot_m, feet[2], atol=0.0, what="foot point")
    assert err.limit == "0 < |p| < 4 l = 1.04 m and the foot below the hip (p_z < 0)"
    assert str(err) == (
        "foot point outside the workspace: sample 2, "
        f"foot point [0.0, 0.0, 0.5] m, needs {err.limit}"
    )
    assert err.detail == f"foot point [0.0, 0.0, 0.5] m, needs {err.limit}"
    with pytest.raises(PoseWorkspaceError) as info:
        inverse_kinematics([[0.0, 0.0, -0.8], [0.0, 0.6, -0.7]], params)  # rolled beyond phi_max
    err = info.value
    assert err.sample == 1 and err.limit.startswith("phi <= phi_max")
    assert str(err) == f"{err.what}: {err.where}, {err.detail}" and err.detail.endswith(
        f", violates {err.limit}"
    )
    copy = _round_trip(err)
    assert (copy.what, copy.where, copy.detail, copy.sample, copy.limit) == (
        err.what,
        err.where,
        err.detail,
        err.sample,
        err.limit,
    )


def test_the_mujoco_assembly_error_composes_both_messages():
    stance = MujocoAssemblyError("the reason", 0.8)
    assert str(stance) == (
        "cannot assemble the leg for MuJoCo at its stance pose (foot at (0, 0, -0.8) m): the reason"
    )
    other = MujocoAssemblyError("the reason")
    assert str(other) == "cannot assemble the leg for MuJoCo: the reason"
    assert (stance.reason, stance.stance_height_m, other.stance_height_m) == (
        "the reason",
        0.8,
        None,
    )
    assert _round_trip(stance).stance_height_m == 0.8 and _round_trip(other).reason == "the reason"


def test_a_leg_s_workspace_error_keeps_the_gait_s_fields(quadruped_params):
    from leg_pin.motion.trot import TrotSpec
    from leg_pin.quadruped.trot import trot_motion

    with pytest.raises(WorkspaceError) as info:
        trot_motion(
            TrotSpec("straight", 2.0, 0.15, 1.0), np.linspace(0.0, 1.0, 21), quadruped_params
        )
    err, cause = info.value, info.value.__cause__
    assert isinstance(cause, GaitWorkspaceError) and str(err) == f"lf leg: {cause}"
    assert (err.sample, err.time_s, err.limit) == (cause.sample, cause.time_s, cause.limit)
    assert err.foot_m is cause.foot_m and err.limit is not None


# ------------------------------------------------------------------------------ the AST scans
_TEXT_METHODS = {
    "startswith",
    "endswith",
    "find",
    "rfind",
    "index",
    "rindex",
    "count",
    "partition",
    "rpartition",
}
_REGEX = {"search", "match", "fullmatch", "findall", "finditer", "split", "sub", "subn"}


def _own_nodes(scope: ast.AST):
    """The nodes of one scope (a module or a function), not those of the functions nested in it."""
    todo = list(ast.iter_child_nodes(scope))
    while todo:
        node = todo.pop()
        yield node
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            todo.extend(ast.iter_child_nodes(node))


def _scopes(tree: ast.AST):
    yield tree
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            yield node


def _called(node: ast.AST) -> str:
    """The name a call's function ends with (``f`` of ``f(...)`` or ``a.b.f(...)``), else ''."""
    if isinstance(node, ast.Call):
        func = node.func
        return (
            func.id
            if isinstance(func, ast.Name)
            else func.attr
            if isinstance(func, ast.Attribute)
            else ""
        )
    return ""


def _is_error_class_name(name: str) -> bool:
    return name.endswith(("Error", "Exception")) or name in vars(errors)


def _exception_names(scope: ast.AST) -> set[str]:
    """Names bound to an exception in the scope: ``except ... as name`` and
    ``name = SomeError(...)``."""
    names = set()
    for node in _own_nodes(scope):
        if isinstance(node, ast.ExceptHandler) and node.name:
            names.add(node.name)
        elif isinstance(node, ast.Assign) and _is_error_class_name(_called(node.value)):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


def _mentions_text(node: ast.AST, errs: set[str], texts: set[str]) -> bool:
    """Whether ``node`` holds an exception's text: ``str(e)``, ``repr(e)``, ``e.args``, or a name
    holding one."""
    for sub in ast.walk(node):
        if isinstance(sub, ast.Name) and sub.id in texts:
            return True
        if isinstance(sub, ast.Call) and _called(sub) in ("str", "repr", "format") and sub.args:
            if isinstance(sub.args[0], ast.Name) and sub.args[0].id in errs:
                return True
        if isinstance(sub, ast.Attribute) and sub.attr in ("args", "msg", "message", "strerror"):
            if isinstance(sub.value, ast.Name) and sub.value.id in errs:
                return True
    return False


def text_matches(source: str) -> list[int]:
    """Lines that decide by an exception's text."""
    tree = ast.parse(source)
    lines = set()
    for scope in _scopes(tree):
        errs = _exception_names(scope)
        if not errs:
            continue
        texts: set[str] = set()
        nodes = list(_own_nodes(scope))
        for node in nodes:  # names holding the text: text = str(exc)
            if (
                isinstance(node, (ast.Assign, ast.AnnAssign, ast.NamedExpr))
                and node.value is not None
            ):
                if _mentions_text(node.value, errs, set()):
                    targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                    texts.update(t.id for t in targets if isinstance(t, ast.Name))
        for node in nodes:
            if isinstance(node, ast.Compare):
                operands = [node.left, *node.comparators]
                for op, right in zip(node.ops, node.comparators, strict=True):
                    if isinstance(op, (ast.In, ast.NotIn)) and _mentions_text(right, errs, texts):
                        lines.add(node.lineno)
                    if isinstance(op, (ast.Eq, ast.NotEq)) and any(
                        _mentions_text(o, errs, texts) for o in operands
                    ):
                        lines.add(node.lineno)
            elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
                method, receiver = node.func.attr, node.func.value
                if method in _TEXT_METHODS | ({"split", "rsplit"} if node.args else set()):
                    if _mentions_text(receiver, errs, texts):
                        lines.add(node.lineno)
                if method in _REGEX and isinstance(receiver, ast.Name) and receiver.id == "re":
                    if any(_mentions_text(a, errs, texts) for a in node.args[1:2]):
                        lines.add(node.lineno)
    return sorted(lines)


def attributes_set_on_exceptions(source: str) -> list[int]:
    """Lines that set an attribute on an exception after it is built."""
    tree = ast.parse(source)
    lines = set()
    for scope in _scopes(tree):
        errs = _exception_names(scope)
        for node in _own_nodes(scope):
            targets: list[ast.AST] = []
            if isinstance(node, ast.Assign):
                targets = list(node.targets)
            elif isinstance(node, (ast.AugAssign, ast.AnnAssign)):
                targets = [node.target]
            flat = [
                e
                for t in targets
                for e in (t.elts if isinstance(t, (ast.Tuple, ast.List)) else [t])
            ]
            for t in flat:
                if (
                    isinstance(t, ast.Attribute)
                    and isinstance(t.value, ast.Name)
                    and t.value.id in errs
                ):
                    if not t.attr.startswith(
                        "__"
                    ):  # __cause__, __traceback__: Python's own chaining
                        lines.add(node.lineno)
            if (
                isinstance(node, ast.Call)
                and _called(node) in ("setattr", "__setattr__")
                and node.args
            ):
                first = (
                    node.args[1]
                    if _called(node) == "__setattr__" and len(node.args) > 1
                    else node.args[0]
                )
                if isinstance(first, ast.Name) and first.id in errs:
                    lines.add(node.lineno)
    return sorted(lines)


BAD_TEXT = [
    # the patterns this scan was written against (loaders/mujoco.py, motion/gait.py, _util/yaml.py
    # before)
    """
    try:
        build()
    except WorkspaceError as exc:
        if "cannot assemble" in str(exc):
            raise
    """,
    """
    try:
        solve()
    except WorkspaceError as exc:
        text = str(exc)
        where = text.split("sample 0, ", 1)[1] if "sample 0, " in text else text
    """,
    """
    try:
        convert()
    except ValueError as exc:
        problem = "too many digits" if "digits" in str(exc) else "not an integer"
    """,
    """
    try:
        run()
    except OSError as e:
        if str(e).startswith("[Errno 2]") or re.search("denied", str(e)) or e.args[0] == 13:
            pass
    """,
]
GOOD_TEXT = """
try:
    build()
except MujocoAssemblyError:
    raise
except WorkspaceError as exc:
    message = " ".join(str(exc).split())  # the text passed on, not tested
    raise MujocoAssemblyError(str(exc)) from exc
"""
BAD_ATTRIBUTES = [
    """
    err = WorkspaceError("outside")
    err.time_s = 0.5
    raise err
    """,
    """
    try:
        check()
    except WorkspaceError as exc:
        err = WorkspaceError(f"lf leg: {exc}")
        for name in ("time_s", "foot_m"):
            setattr(err, name, getattr(exc, name))
        err.sample, err.limit = exc.sample, exc.limit
        raise err from exc
    """,
]
GOOD_ATTRIBUTES = """
try:
    check()
except WorkspaceError as exc:
    err = WorkspaceError(f"lf leg: {exc}", sample=exc.sample, time_s=exc.time_s)
    err.__cause__ = exc
    raise err
"""


@pytest.mark.parametrize("source", BAD_TEXT)
def test_the_text_scan_finds_text_matching(source):
    assert text_matches(textwrap.dedent(source))


@pytest.mark.parametrize("source", BAD_ATTRIBUTES)
def test_the_attribute_scan_finds_attributes_set_after_building(source):
    assert attributes_set_on_exceptions(textwrap.dedent(source))


def test_the_scans_let_typed_and_field_built_errors_pass():
    assert text_matches(GOOD_TEXT) == [] and attributes_set_on_exceptions(GOOD_ATTRIBUTES) == []


def _findings(scan) -> dict[tuple[str, str], int]:
    found = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        source = path.read_text(encoding="utf-8")
        lines = source.splitlines()
        for lineno in scan(source):
            found[(path.relative_to(PACKAGE).as_posix(), lines[lineno - 1].strip())] = lineno
    return found


@pytest.mark.parametrize(
    ("scan", "exemptions", "advice"),
    [
        (text_matches, TEXT_MATCH_EXEMPTIONS, "tell the error by its type or a field"),
        (attributes_set_on_exceptions, ATTRIBUTE_EXEMPTIONS, "build the error with its fields"),
    ],
    ids=["no decision by an exception's text", "no attribute set on a built exception"],
)
def test_no_module_breaks_the_error_rules(scan, exemptions, advice):
    found = _findings(scan)
    unexplained = {k: v for k, v in found.items() if k not in exemptions}
    assert not unexplained, f"{advice}: " + "; ".join(
        f"{path}:{line}: {text}" for (path, text), line in unexplained.items()
    )
    stale = set(exemptions) - set(found)
    assert not stale, f"exemptions that no longer match anything: {sorted(stale)}"
