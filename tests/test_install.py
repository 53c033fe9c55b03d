"""A non-editable install holds every module, finds the robot models and
the scenarios."""

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_non_editable_install_resolves_the_model_through_package_xml(tmp_path):
    target = tmp_path / "site"
    # From a copy without the previous builds' build/ folder, which setuptools
    # would reuse (and so install modules pyproject.toml no longer lists).
    source = tmp_path / "source"
    shutil.copytree(REPO, source, ignore=shutil.ignore_patterns(
        "build", ".venv", "out", "*.egg-info", ".git", "__pycache__"))
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
         "--no-build-isolation", "--target", str(target), str(source)],
        check=True, cwd=tmp_path)
    probe = textwrap.dedent(f"""
        from pathlib import Path
        import quad_drake, quad_drake.cli
        from quad_drake.robot.config import SHIPPED, Robot
        from quad_drake.robot.description import describe
        from pydrake.systems.framework import DiagramBuilder
        from quad_drake.plant.model import add_quadruped
        from quad_drake.robot.model_file import package_xml_path
        from quad_drake.scenario import load_scenario
        assert Path(quad_drake.__file__).is_relative_to({str(target)!r}), quad_drake.__file__
        assert Path(package_xml_path()).is_relative_to({str(target)!r})
        handles = add_quadruped(DiagramBuilder())
        assert handles.plant.num_actuators() == 12
        load_scenario(quad_drake.cli.DEFAULT_SCENARIO_FILE, "stand_push")
        for name in SHIPPED:
            describe(Robot(model=name))
        print("ok")
    """)
    sources = {p.relative_to(REPO) for p in (REPO / "quad_drake").rglob("*.py")}
    installed = {p.relative_to(target) for p in (target / "quad_drake").rglob("*.py")}
    assert sources <= installed, sorted(map(str, sources - installed))
    env = dict(os.environ, PYTHONPATH=str(target))
    # Run from an unrelated folder so that the source tree is not importable.
    result = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path,
                            env=env, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"
