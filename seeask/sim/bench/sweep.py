"""Sweeps: a grid of methods x noise x user-error rates x gesture errors x profiles x seeds, cell by cell.

A cell is one point of the grid: one method, noise level, user-error rate, gesture error (how far users
misread the robot's pointing, degrees), profile pool and seed, run on
``episodes`` episodes of the protocol (``seeask.sim.bench.protocol``) by the benchmark's own episode runner
(``seeask.sim.bench.episode.run_episode``). Cells that differ only in the method share their episodes, so
methods are compared on the same worlds, targets and users, as in ``seeask bench``.

A cell is the unit of scheduling and of storage: it runs whole on one worker (Ray task or process), and
the driver writes it to ``<out>/cells/`` the moment it comes back, by an atomic rename, so a crash or a
pre-emption loses at most the cells still running. A rerun loads the finished cells and computes only the
rest. Each cell file records the settings it was computed under (protocol, episodes, kinds, questions),
and a rerun with other settings into the same folder is refused instead of mixing the two.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import re
import socket
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from importlib import resources
from multiprocessing import get_context
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from seeask.errors import SeeAskError
from seeask.sim.bench.benchmark import _worker_init
from seeask.sim.bench.episode import PROFILE_BY_NAME, run_episode
from seeask.sim.bench.methods import BY_NAME
from seeask.sim.bench.protocol import PROTOCOLS, protocol_episodes
from seeask.sim.bench.simulated_perception import NOISE_LEVELS
from seeask.sim.users.user_pointing import PUBLISHED_ERROR_DEG

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

PEOPLE = "people"  # a profile pool: the protocol's rotation through the people-like profiles
PER_PROFILE = "profile"  # a user-error rate: each profile's own rate
CELL_FORMAT = 2  # 2: cells have a gesture error


class Settings(BaseModel):
    """What every cell of a sweep shares; a cell computed under other settings is not reused."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    protocol: str = "paper"
    episodes: Annotated[int, Field(ge=1, le=10_000)] = 20
    kinds: tuple[str, ...] | None = None
    max_questions: Annotated[int, Field(ge=0, le=20)] = 5

    @field_validator("protocol")
    @classmethod
    def _known_protocol(cls, value: str) -> str:
        if value not in PROTOCOLS:
            raise ValueError(f"must be one of {', '.join(PROTOCOLS)}")
        return value


class Axes(BaseModel):
    """The swept values; the grid is their product."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    methods: tuple[str, ...] = Field(min_length=1)
    noise: tuple[str, ...] = ("paper",)
    user_error: tuple[float | Literal["profile"], ...] = (PER_PROFILE,)
    gesture_error: tuple[Annotated[float, Field(ge=0, le=90)], ...] = (PUBLISHED_ERROR_DEG,)
    profiles: tuple[str, ...] = (PEOPLE,)
    seeds: tuple[Annotated[int, Field(ge=0)], ...] = (0,)

    @field_validator("methods", "noise", "user_error", "gesture_error", "profiles", "seeds")
    @classmethod
    def _distinct(cls, values: tuple) -> tuple:
        if not values:
            raise ValueError("needs at least one value")
        if len(set(values)) != len(values):
            raise ValueError(f"lists a value twice: {list(values)}")
        return values

    @field_validator("methods")
    @classmethod
    def _known_methods(cls, values: tuple[str, ...]) -> tuple[str, ...]:
        return _known(values, BY_NAME)

    @field_validator("noise")
    @classmethod
    def _known_noise(cls, values: tuple[str, ...]) -> tuple[str, ...]:
        return _known(values, NOISE_LEVELS)

    @field_validator("profiles")
    @classmethod
    def _known_profiles(cls, values: tuple[str, ...]) -> tuple[str, ...]:
        return _known(values, [PEOPLE, *PROFILE_BY_NAME])

    @field_validator("user_error")
    @classmethod
    def _rates(cls, values: tuple) -> tuple:
        bad = [v for v in values if v != PER_PROFILE and not 0.0 <= v < 0.5]
        if bad:
            raise ValueError(f"rates must lie in [0, 0.5) or be {PER_PROFILE!r}, got {bad}")
        return values


def _known(values: Sequence[str], known) -> tuple[str, ...]:
    unknown = [v for v in values if v not in known]
    if unknown:
        raise ValueError(f"unknown {unknown}; choose from {', '.join(known)}")
    return tuple(values)


class Grid(Settings):
    """A sweep file: the settings at the top level plus a ``[grid]`` table of axes (see docs/sweeps.md)."""

    grid: Axes

    @property
    def settings(self) -> Settings:
        return Settings(**self.model_dump(exclude={"grid"}))

    def cells(self) -> list[Cell]:
        """Every cell, seeds outermost so that a stopped sweep has whole seeds of results first."""
        g = self.grid
        return [
            Cell(method, noise, None if error == PER_PROFILE else float(error), profiles, seed, gesture)
            for seed, profiles, noise, error, gesture, method in itertools.product(
                g.seeds, g.profiles, g.noise, g.user_error, g.gesture_error, g.methods
            )
        ]


def load_grid(path: Path) -> Grid:
    """Read and validate a sweep TOML file; every mistake is one SeeAskError naming the field."""
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise SeeAskError(f"sweep grid {path} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SeeAskError(f"cannot read sweep grid {path}: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise SeeAskError(f"{path} is not valid TOML: {exc}") from None
    return grid_from_dict(data, str(path))


def grid_from_dict(data: dict, source: str = "grid") -> Grid:
    try:
        grid = Grid.model_validate(data)
    except ValidationError as exc:
        raise SeeAskError(f"{source}: {_first_error(exc)}") from None
    if grid.kinds is not None:
        try:  # the protocol names an unknown kind here, not in a worker
            protocol_episodes(grid.protocol, grid.grid.seeds[0], 1, grid.kinds)
        except SeeAskError as exc:
            raise SeeAskError(f"{source}: kinds: {exc}") from None
    return grid


def _first_error(exc: ValidationError) -> str:
    err = exc.errors()[0]
    where = ".".join(str(p) for p in err["loc"] if not isinstance(p, int)) or "grid"
    message = err["msg"].removeprefix("Value error, ")
    if err["type"] == "missing":
        return f"{where} is required"
    if err["type"] == "extra_forbidden":
        return f"{where} is not a setting of a sweep"
    return f"{where}: {message}"


@dataclass(frozen=True)
class Cell:
    method: str
    noise: str
    user_error: float | None  # None: each profile's own rate
    profiles: str  # a profile name, or "people" for the protocol's rotation
    seed: int
    gesture_error: float = PUBLISHED_ERROR_DEG  # degrees; 0: users read a gesture exactly

    @property
    def key(self) -> dict:
        return {**asdict(self), "user_error": PER_PROFILE if self.user_error is None else self.user_error}

    @property
    def file_name(self) -> str:
        """Readable, and unique by a hash of the whole key (two method names may slug alike)."""
        k = self.key
        slug = re.sub(
            r"[^a-z0-9]+",
            "-",
            f"{k['method']} {k['noise']} e{k['user_error']} g{k['gesture_error']} {k['profiles']}".lower(),
        )
        digest = hashlib.sha1(json.dumps(k, sort_keys=True).encode()).hexdigest()[:10]
        return f"s{self.seed}-{slug.strip('-')}-{digest}.json"


def run_cell(cell: Cell, settings: Settings) -> dict:
    """Run one cell's episodes in this process; the record the driver stores (JSON-ready)."""
    profiles = None if cell.profiles == PEOPLE else [cell.profiles]
    specs = protocol_episodes(settings.protocol, cell.seed, settings.episodes, settings.kinds, profiles)
    method = BY_NAME[cell.method]
    results, seconds = [], []
    for spec in specs:
        start = time.perf_counter()
        results.append(
            run_episode(
                spec,
                method,
                cell.noise,
                cell.user_error,
                settings.max_questions,
                gesture_error=cell.gesture_error,
            )
        )
        seconds.append(time.perf_counter() - start)  # the first of a fresh worker includes loading models
    return {
        "format": CELL_FORMAT,
        "cell": cell.key,
        "settings": settings.model_dump(mode="json"),
        "summary": {
            "episodes": len(results),
            "success": float(np.mean([r.success for r in results])),
            "questions": float(np.mean([r.questions for r in results])),
            "reward": float(np.mean([r.reward for r in results])),
            "unusable_answers": float(np.mean([r.unusable_answers for r in results])),
            "failures": sum(r.failure is not None for r in results),
        },
        "episodes": [r.row() for r in results],
        "timing": {"episode_seconds": seconds, "host": socket.gethostname(), "pid": os.getpid()},
    }


# -- the output folder ------------------------------------------------------------------------------------


class CellStore:
    """``<out>/cells/<cell>.json``, one file per finished cell, written by atomic rename."""

    def __init__(self, out: Path, settings: Settings):
        self.folder = Path(out) / "cells"
        self.settings = settings.model_dump(mode="json")

    def path(self, cell: Cell) -> Path:
        return self.folder / cell.file_name

    def load(self, cell: Cell) -> dict | None:
        """The stored record of a finished cell, None when it has not finished yet."""
        path = self.path(cell)
        if not path.exists():
            return None
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
            stored_cell, stored_settings = record["cell"], record["settings"]
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise SeeAskError(
                f"{path} is not a sweep cell ({exc}); delete it to recompute the cell"
            ) from None
        if record.get("format") != CELL_FORMAT:
            raise SeeAskError(
                f"{path} is in cell format {record.get('format')}, not {CELL_FORMAT}; use another --out"
            )
        if stored_cell != cell.key:
            raise SeeAskError(f"{path} holds another cell ({stored_cell}); delete it to recompute the cell")
        if stored_settings != self.settings:
            changed = sorted(k for k in self.settings if stored_settings.get(k) != self.settings[k])
            raise SeeAskError(
                f"{path.parent} holds cells computed with other settings ({', '.join(changed)}: "
                f"{ {k: stored_settings.get(k) for k in changed} } there, "
                f"{ {k: self.settings[k] for k in changed} } now); use another --out"
            )
        return record

    def save(self, cell: Cell, record: dict) -> Path:
        path = self.path(cell)
        self.folder.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
        os.replace(tmp, path)  # a reader (or a rerun after a crash) sees the whole cell or none of it
        return path


# -- where cells run ----------------------------------------------------------------------------------------

Finished = Iterator[tuple[Cell, dict | BaseException]]


def run_in_processes(cells: Sequence[Cell], settings: Settings, workers: int) -> Finished:
    """The plain multiprocessing path (spawned workers, like ``seeask bench``); inline for one worker."""
    if workers <= 1:
        for cell in cells:
            yield cell, _guarded(run_cell, cell, settings)
        return
    with ProcessPoolExecutor(workers, mp_context=get_context("spawn"), initializer=_worker_init) as pool:
        futures = {pool.submit(run_cell, cell, settings): cell for cell in cells}
        for future in as_completed(futures):
            yield futures[future], future.exception() or future.result()


def run_on_ray(cells: Sequence[Cell], settings: Settings) -> Finished:
    """One Ray task per cell (one CPU each), on whatever Ray this process is connected to."""
    import ray

    task = ray.remote(num_cpus=1, max_retries=1)(_run_cell_in_worker)
    pending = {task.remote(cell, settings): cell for cell in cells}
    while pending:
        done, _ = ray.wait(list(pending), num_returns=1)
        cell = pending.pop(done[0])
        try:
            yield cell, ray.get(done[0])
        except Exception as exc:  # a cell that raised: reported, not stored, recomputed by a rerun
            yield cell, getattr(exc, "cause", None) or exc  # a RayTaskError wraps the cell's own error


def _run_cell_in_worker(cell: Cell, settings: Settings) -> dict:
    _worker_init()  # one thread per worker, as the process pool's initializer sets it
    return run_cell(cell, settings)


def _guarded(fn: Callable[..., dict], *args) -> dict | BaseException:
    try:
        return fn(*args)
    except Exception as exc:
        return exc


def start_ray(address: str | None = None, num_cpus: int | None = None) -> bool:
    """Connect to Ray: a local one started here (``num_cpus`` = the cores, a small object store and no
    dashboard, since cells move kilobytes), or the cluster at ``address``. True when this call started
    the connection (and so should shut it down); an existing connection is reused."""
    try:
        import ray
    except ImportError:
        raise SeeAskError(
            "Ray is not installed: pip install -e '.[cluster]' (or run the sweep with --backend processes)"
        ) from None
    if ray.is_initialized():
        return False
    env = {"env_vars": {"TOKENIZERS_PARALLELISM": "false"}}
    try:
        if address is None:
            ray.init(
                num_cpus=num_cpus or os.cpu_count() or 1,
                object_store_memory=200 * 1024**2,
                include_dashboard=False,
                log_to_driver=False,
                runtime_env=env,
            )
        else:  # the cluster's nodes run this checkout of seeask, not whatever version they have installed
            env["py_modules"] = [str(resources.files("seeask"))]
            ray.init(address=address, log_to_driver=False, runtime_env=env)
    except (ConnectionError, ValueError, RuntimeError) as exc:
        raise SeeAskError(f"cannot start or join Ray{f' at {address}' if address else ''}: {exc}") from None
    return True


@dataclass
class SweepRun:
    """What a call of ``run_sweep`` did: every finished record (stored or new) in grid order."""

    records: list[dict]
    computed: list[Cell]
    skipped: list[Cell]
    failed: list[tuple[Cell, str]]
    remaining: list[Cell]  # not run this time (the cell limit)
    seconds: float


def run_sweep(
    grid: Grid,
    out: Path,
    backend: str = "ray",
    workers: int | None = None,
    max_cells: int | None = None,
    on_progress: Callable[[Cell, dict | None], None] | None = None,
) -> SweepRun:
    """Run the cells of ``grid`` not yet in ``out``, storing each as it finishes.

    ``backend`` is "ray" (the caller connects, see ``start_ray``) or "processes" (``workers`` spawned
    processes). ``max_cells`` stops after that many new cells, leaving the rest for a rerun.
    ``on_progress(cell, record)`` is called for each finished cell (record None when it failed)."""
    if backend not in ("ray", "processes"):
        raise SeeAskError(f"--backend must be 'ray' or 'processes', got {backend!r}")
    if max_cells is not None and max_cells < 0:
        raise SeeAskError(f"--max-cells must be at least 0, got {max_cells}")
    settings = grid.settings
    store = CellStore(out, settings)
    cells = grid.cells()
    stored = {cell: store.load(cell) for cell in cells}
    todo = [cell for cell in cells if stored[cell] is None]
    skipped = [cell for cell in cells if stored[cell] is not None]
    run_now = todo if max_cells is None else todo[:max_cells]
    start = time.perf_counter()
    finished = (
        run_on_ray(run_now, settings)
        if backend == "ray"
        else run_in_processes(run_now, settings, workers or os.cpu_count() or 1)
    )
    computed: list[Cell] = []
    failed: list[tuple[Cell, str]] = []
    for cell, outcome in finished:
        if isinstance(outcome, BaseException):
            failed.append((cell, f"{type(outcome).__name__}: {outcome}".splitlines()[0]))
            record = None
        else:
            store.save(cell, outcome)
            stored[cell] = record = outcome
            computed.append(cell)
        if on_progress is not None:
            on_progress(cell, record)
    return SweepRun(
        records=[stored[c] for c in cells if stored[c] is not None],
        computed=computed,
        skipped=skipped,
        failed=failed,
        remaining=todo[len(run_now) :],
        seconds=time.perf_counter() - start,
    )
