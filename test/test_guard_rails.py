"""Guard rails (CONTRIBUTING.md): the import-linter contracts and ruff's checks of pyproject.toml
hold for this checkout, and each fails on a violation made on purpose in a copy."""

import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
LINT_PATHS = ["taskalloc_ros", "test", "setup.py", "launch"]   # the Makefile's LINT_PATHS
CONTRACTS = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]


def tool(name):
    path = BIN / name
    if not path.is_file():
        pytest.fail(f"{name} is not installed in {BIN}: pip install -e '.[test]'")
    return str(path)


def lint_imports(root):
    """Run lint-imports on the taskalloc_ros package found in `root` with root's pyproject.toml."""
    return subprocess.run([tool("lint-imports"), "--no-cache", "--no-logo"], cwd=root,
                          env=dict(os.environ, PYTHONPATH=str(root)),
                          capture_output=True, text=True)


def tangled_copy(tmp_path, module, line):
    """Copy the package and pyproject.toml to tmp_path, with `line` appended to `module`."""
    shutil.copytree(ROOT / "taskalloc_ros", tmp_path / "taskalloc_ros",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    target = tmp_path / "taskalloc_ros" / module
    target.write_text(target.read_text() + f"\n\n{line}\n")
    return tmp_path


def test_the_layers_are_kept():
    run = lint_imports(ROOT)
    assert run.returncode == 0, run.stdout + run.stderr
    assert f"Contracts: {len(CONTRACTS)} kept, 0 broken." in run.stdout
    assert {c["id"] for c in CONTRACTS} == {"layers", "no-ros", "acyclic"}


@pytest.mark.parametrize("module, line, message", [
    ("core/model.py", "from taskalloc_ros.engine.batch import run_jobs",
     "taskalloc_ros.core is not allowed to import taskalloc_ros.engine"),
    ("evolution/run.py", "from taskalloc_ros.graph.evaluator import evaluate_groups_graph",
     "taskalloc_ros.evolution is not allowed to import taskalloc_ros.graph"),
    ("postevaluation/selection.py", "import rclpy",
     "taskalloc_ros.postevaluation.selection is not allowed to import rclpy"),
    ("storage.py", "from taskalloc_ros.core.config import Config",
     "taskalloc_ros.storage is not allowed to import taskalloc_ros.core"),
    ("core/params.py", "from taskalloc_ros.core.evaluate import GroupEvaluation",
     "No cycles are allowed in taskalloc_ros.core"),
])
def test_a_tangling_import_breaks_a_contract(tmp_path, module, line, message):
    run = lint_imports(tangled_copy(tmp_path, module, line))
    assert run.returncode != 0
    assert message in run.stdout, run.stdout + run.stderr


def test_ruff_check_is_clean():
    run = subprocess.run([tool("ruff"), "check", "--no-cache", *LINT_PATHS], cwd=ROOT,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "All checks passed!" in run.stdout


def test_ruff_flags_what_its_rules_are_for(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("import os\n\n\ndef grow(items=[]):\n    items.append('x' 'y')\n"
                   "    return items == None\n")
    run = subprocess.run([tool("ruff"), "check", "--no-cache", "--config",
                          str(ROOT / "pyproject.toml"), str(bad)],
                         capture_output=True, text=True)
    assert run.returncode == 1
    for code in ("F401", "B006", "ISC001", "E711"):
        assert code in run.stdout, (code, run.stdout)
