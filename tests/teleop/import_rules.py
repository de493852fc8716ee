"""The rule that ``teleop`` works for every world alike, as a function other tests apply too.

:func:`assert_no_simulator_imports` reads the modules' source (``ast``: nothing is imported or
run) and follows their imports of first-party modules (``teleop``, ``hfa``), so a module that imports a helper that
imports ``humanoid`` is caught with the chain that leads there. Besides imports it refuses:

* ``importlib.import_module("humanoid...")`` and ``__import__`` with a forbidden literal name;
* ``hasattr(world, ...)`` and ``getattr(world, "_...")``: probing a world for what it might have;
* ``world._name``: reaching into a world's private attributes.

Which expressions are worlds is read from their names, as the code names them: an expression
whose dotted text has ``world`` in a part (``world``, ``w_world``, ``self.world``,
``session.world``, ``self._world``). That is a convention, not type inference: a world held under
another name escapes the last two checks, and the checks say so rather than claim more.
"""

from __future__ import annotations

import ast
import importlib.util
from pathlib import Path
from typing import Iterable

FORBIDDEN = ("pybullet", "pybullet_data", "pybullet_utils", "pybullet_envs", "humanoid")
"""Top-level packages ``teleop`` must not import: the simulator and the humanoid's own package."""
FIRST_PARTY = ("teleop", "hfa")
"""Packages whose modules are followed: what they import is imported by whoever imports them."""


def _source(name: str, first_party: tuple[str, ...]) -> tuple[Path, bool] | None:
    """The source file of a first-party module, and whether it is a package; found from the
    package's folder, so that nothing is imported (None: not a module of ours)."""
    top, *rest = name.split(".")
    spec = importlib.util.find_spec(top) if top in first_party else None  # a top-level name: found, not imported
    if spec is None or not spec.submodule_search_locations:
        return None
    base = Path(next(iter(spec.submodule_search_locations))).joinpath(*rest)
    if (base / "__init__.py").is_file():
        return base / "__init__.py", True
    return (base.with_suffix(".py"), False) if base.with_suffix(".py").is_file() else None


def _resolve(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - node.level + 1]
    return ".".join([*base, node.module] if node.module else base)


def _dotted(node: ast.AST) -> str:
    try:
        return ast.unparse(node)
    except Exception:  # noqa: BLE001 - an expression ast cannot print is no world name
        return ""


def _is_world(node: ast.AST) -> bool:
    return any("world" in part.lower() for part in _dotted(node).split("."))


def _imports(tree: ast.AST, module: str, is_package: bool) -> Iterable[tuple[str, int, bool]]:
    """Every module name the source imports, with its line; ``from X import Y`` gives ``X``, and
    ``X.Y`` marked as only possibly a module (followed if it is one, never refused by itself)."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno, False
        elif isinstance(node, ast.ImportFrom):
            base = _resolve(node, module, is_package)
            yield base, node.lineno, False
            for alias in node.names:
                yield f"{base}.{alias.name}", node.lineno, True
        elif (isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant)
              and isinstance(node.args[0].value, str) and _dotted(node.func) in ("importlib.import_module", "import_module", "__import__")):
            yield node.args[0].value, node.lineno, False


def _probes(tree: ast.AST) -> Iterable[tuple[str, int]]:
    """``hasattr`` on a world, ``getattr`` of a private name on a world, and ``world._private``."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.args and _is_world(node.args[0]):
            name = node.args[1].value if len(node.args) > 1 and isinstance(node.args[1], ast.Constant) else None
            if node.func.id == "hasattr":
                yield f"probes a world with {_dotted(node)}", node.lineno
            elif node.func.id == "getattr" and isinstance(name, str) and name.startswith("_"):
                yield f"reads a world's private attribute with {_dotted(node)}", node.lineno
        elif (isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__")
              and _is_world(node.value)):
            yield f"reaches into a world's private attribute {_dotted(node)}", node.lineno


def violations(module_names: Iterable[str], *, skip: Iterable[str] = (), first_party: tuple[str, ...] = FIRST_PARTY) -> list[str]:
    """What :func:`assert_no_simulator_imports` refuses, one line each (empty: none).

    ``skip`` names modules (and packages, with everything below them) that are not followed
    into when imported (a temporary exception elsewhere); they are not checked themselves unless
    also given in ``module_names``.
    ``first_party`` names the packages whose modules are read and followed.
    """
    skip = set(skip)
    found: dict[tuple[str, int, str], tuple[str, ...]] = {}  # (module, line, what) -> the shortest chain to it
    for root in module_names:
        seen, todo = {root}, [(root, (root,))]
        while todo:
            module, chain = todo.pop(0)  # breadth first: the shortest chain to a module comes first
            located = _source(module, first_party)
            if located is None:
                if module == root:
                    found.setdefault((module, 0, f"no such module of {' or '.join(first_party)}"), chain)
                continue
            path, is_package = located
            tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
            if module == root:
                for what, line in _probes(tree):
                    found.setdefault((module, line, what), chain)
            for name, line, maybe in _imports(tree, module, is_package):
                if name.split(".")[0] in FORBIDDEN and not maybe:
                    key = (module, line, f"imports {name}")
                    if key not in found or len(chain) < len(found[key]):
                        found[key] = chain
                    continue
                parts = name.split(".")
                for prefix in (".".join(parts[:i]) for i in range(1, len(parts) + 1)):  # importing a.b.c runs a and a.b too
                    skipped = any(prefix == k or prefix.startswith(k + ".") for k in skip)
                    if prefix not in seen and not skipped and _source(prefix, first_party) is not None:
                        seen.add(prefix)
                        todo.append((prefix, (*chain, prefix)))
    return [f"{module}:{line}: {what}" + (f" (via {' -> '.join(chain)})" if len(chain) > 1 else "")
            for (module, line, what), chain in sorted(found.items())]


def assert_no_simulator_imports(module_names: Iterable[str], *, skip: Iterable[str] = ()) -> None:
    """Fail, listing every violation, if a module (or a first-party module it imports) imports
    pybullet or ``humanoid``, probes a world with ``hasattr`` or reads a world's private attributes."""
    found = violations(module_names, skip=skip)
    assert not found, "teleop must work for every world alike:\n" + "\n".join(found)
