"""``teleop`` imports neither pybullet nor ``humanoid``, probes no world and reads no world's private attributes."""

import pkgutil
import textwrap

import teleop
from import_rules import assert_no_simulator_imports, violations

def teleop_modules() -> list[str]:
    """Every module of the teleop package, subpackages included."""
    return ["teleop", *(m.name for m in pkgutil.walk_packages(teleop.__path__, "teleop."))]


def test_no_teleop_module_imports_the_simulator_or_probes_a_world():
    modules = teleop_modules()
    assert "teleop.recording" in modules and "teleop.panel_scene" in modules
    assert_no_simulator_imports(modules)


def test_the_rule_catches_each_kind_of_violation(tmp_path, monkeypatch):
    package = tmp_path / "fakepkg"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sub" / "__init__.py").write_text("from . import helper\n")
    (package / "sub" / "helper.py").write_text("import pybullet as p\n")
    (package / "clean.py").write_text("from fakepkg.sub import helper\n")
    (package / "direct.py").write_text(textwrap.dedent("""\
        import importlib
        from humanoid.camera import FOCAL_PX

        def probe(world, session):
            a = hasattr(world, "robot")
            b = session.world._client
            c = getattr(self_world, "_robot", None)
            d = importlib.import_module("humanoid.world")
            e = session._begin  # not a world: allowed
            return hasattr(session, "close")  # not a world: allowed
        """))
    monkeypatch.syspath_prepend(str(tmp_path))
    found = violations(["fakepkg.direct", "fakepkg.clean", "fakepkg.missing"], first_party=("fakepkg",))
    assert found == [
        "fakepkg.direct:2: imports humanoid.camera",
        "fakepkg.direct:5: probes a world with hasattr(world, 'robot')",
        "fakepkg.direct:6: reaches into a world's private attribute session.world._client",
        "fakepkg.direct:7: reads a world's private attribute with getattr(self_world, '_robot', None)",
        "fakepkg.direct:8: imports humanoid.world",
        "fakepkg.missing:0: no such module of fakepkg",
        "fakepkg.sub.helper:1: imports pybullet (via fakepkg.clean -> fakepkg.sub.helper)",
    ]
    assert violations(["fakepkg.clean"], skip=["fakepkg.sub"], first_party=("fakepkg",)) == []
