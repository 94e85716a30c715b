"""The package's layout holds: the import contracts of pyproject.toml bite.

Each check runs `lint-imports` on a copy of the package in a temporary folder, never on the tree: an
untouched copy keeps every contract, and one import against a contract, added to the copy, breaks it.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

import pytest

ROOT = Path(__file__).resolve().parent.parent
LINT_IMPORTS = [
    sys.executable,
    "-c",
    "from importlinter.cli import lint_imports_command; lint_imports_command()",
]


def lint_copy(tmp_path: Path, added: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """`lint-imports` on a copy of seeask/ and pyproject.toml, with ``added`` lines appended to modules."""
    shutil.copytree(ROOT / "seeask", tmp_path / "seeask", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    for module, line in (added or {}).items():
        with (tmp_path / module).open("a", encoding="utf-8") as f:
            f.write(f"\n{line}\n")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # the copy is the package seen
    return subprocess.run(
        [*LINT_IMPORTS, "--no-cache"], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120
    )


def test_the_untouched_package_keeps_every_contract(tmp_path):
    contracts = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]["contracts"]
    run = lint_copy(tmp_path)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
    assert f"Contracts: {len(contracts)} kept, 0 broken." in run.stdout


@pytest.mark.parametrize(
    ("module", "line", "broken"),
    [
        # the core importing the app: against the layers
        (
            "seeask/scene.py",
            "import seeask.app.cli",
            "Layers: a module imports only the layers below its own",
        ),
        # the world knowing the benchmark that runs on it
        (
            "seeask/sim/world/tabletop.py",
            "import seeask.sim.bench.episode",
            "Inside sim: a whole run, the benchmark, the arm and the people, the world",
        ),
        # a simulated user reading the agent's grounding: allowed by the layers (sim is above it), forbidden
        # to the users
        (
            "seeask/sim/users/user_geometry.py",
            "import seeask.grounding",
            "Simulated users import none of the agent's own code, directly or indirectly",
        ),
        # an upward import for type checkers only is still an upward import
        (
            "seeask/perception/concepts.py",
            "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import seeask.sim.bench.episode",
            "Layers: a module imports only the layers below its own",
        ),
        # a backend importing the store again: the cycle session_errors.py broke
        (
            "seeask/app/session_sqlite.py",
            "import seeask.app.sessions",
            "No import cycles between the modules or packages of one package",
        ),
    ],
)
def test_an_import_against_a_contract_breaks_it(tmp_path, module, line, broken):
    run = lint_copy(tmp_path, {module: line})
    assert run.returncode != 0, run.stdout[-3000:]
    report = " ".join(run.stdout.split("Broken contracts", 1)[1].split())  # long names wrap
    assert f"{broken} ---" in report, run.stdout[-3000:]  # the heading of a broken contract's section
    assert f".{Path(module).stem}" in report, run.stdout[-3000:]  # named, whole or relative to its package


# -- no module over 500 lines ------------------------------------------------------------------------

MAX_LINES = 500


def module_lines(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines())


def test_no_module_is_over_500_lines():
    lines = {p.relative_to(ROOT).as_posix(): module_lines(p) for p in (ROOT / "seeask").rglob("*.py")}
    over = {module: n for module, n in lines.items() if n > MAX_LINES}
    assert not over, f"split these by idea: {over}"


# -- a fast start: the package and the command line load what they use, when they use it ----------------

HEAVY = (
    "torch",
    "sentence_transformers",
    "transformers",
    "onnxruntime",
    "cv2",
    "pybullet",
    "matplotlib",
    "fastapi",
    "ray",
    "spacy",
)
LAYERS_BELOW_APP = (
    "seeask.agent",
    "seeask.grounding",
    "seeask.language",
    "seeask.perception",
    "seeask.pomdp",
)


def loaded_by(code: str) -> set[str]:
    """The modules a fresh interpreter holds after running ``code`` (from the tree's root)."""
    run = subprocess.run(
        [sys.executable, "-c", f"{code}\nimport sys\nprint('\\n'.join(sys.modules))"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    return set(run.stdout.split())


def test_import_seeask_loads_the_package_alone():
    loaded = loaded_by("import seeask")
    assert {m for m in loaded if m.startswith("seeask")} == {"seeask"}
    assert not {m.split(".")[0] for m in loaded} & {*HEAVY, "numpy", "pydantic"}


@pytest.mark.parametrize(
    "module",
    [
        "seeask.agent",
        "seeask.grounding",
        "seeask.sim.bench.episode",
        "seeask.perception.pipeline",
        "seeask.robot.rgbd",
    ],
)
def test_importing_the_library_loads_no_heavy_library(module):
    """spaCy comes with the first parse, torch with the first embedding, the rest with their commands."""
    loaded = loaded_by(f"import {module}")
    assert module in loaded
    assert not {m.split(".")[0] for m in loaded} & set(HEAVY)


def test_seeask_help_loads_only_the_command_line():
    loaded = loaded_by(
        "import sys\nsys.argv = ['seeask', '--help']\nfrom seeask.app.cli import main\n"
        "try:\n    main()\nexcept SystemExit as exit:\n    assert exit.code == 0"
    )
    assert "seeask.app.commands.bench" in loaded  # every command group was registered
    assert not {m.split(".")[0] for m in loaded} & set(HEAVY)
    ours = {m for m in loaded if m.startswith("seeask")} - {"seeask", "seeask.errors"}
    assert all(m.startswith("seeask.app") for m in ours), sorted(ours)  # no layer below the app


def test_a_module_without_a_final_newline_is_counted_whole(tmp_path):
    module = tmp_path / "long.py"
    module.write_text("x = 1\n" * MAX_LINES + "x = 2", encoding="utf-8")  # 501 lines, no final newline
    assert module_lines(module) == MAX_LINES + 1


def test_the_lazy_names_are_the_objects_of_their_modules():
    import importlib

    import seeask

    assert set(seeask.__all__) <= set(dir(seeask))
    for name in seeask.__all__:
        value = getattr(seeask, name)
        assert importlib.import_module(value.__module__).__dict__[value.__name__] is value
    assert seeask.Agent is importlib.import_module("seeask.agent").Agent
    with pytest.raises(AttributeError, match="no attribute 'Agnet'"):
        _ = seeask.Agnet
    assert seeask.scene is importlib.import_module("seeask.scene")  # a submodule, as an eager package gave
    star: dict = {}
    exec("from seeask import *", star)
    assert set(seeask.__all__) <= set(star)
