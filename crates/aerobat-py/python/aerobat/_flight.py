"""Whole flights and Monte Carlo campaigns of a scenario: :func:`fly` and :func:`campaign`.

A scenario is a built-in name ("paper", "loop", ...; ``aerobat list`` names them), a path to a
TOML file with the schema of docs/scenario-format.md, or a dict with the same schema.
"""

import os
import pathlib
import time
from dataclasses import dataclass, field

from . import _aerobat


@dataclass(frozen=True)
class Flight:
    """One simulated flight.

    ``trace`` maps the column names of ``trace.csv`` (docs/output-format.md) to 1-D numpy arrays,
    the numbers ``aerobat fly`` writes; ``summary`` is the content of ``summary.json``;
    ``failure`` is None for a completed run, else a dict with the typed cause: ``kind``
    ("singular-configuration", "singular-crossing", "reference", "non-finite", ...), ``t`` (start
    of the failing step), ``stage_t`` (the failing evaluation), ``message`` and the kind's fields
    (``singularity`` and ``margin`` of a singular configuration).
    """

    trace: dict
    summary: dict
    failure: "dict | None" = None

    @property
    def completed(self):
        """True when the run reached its end."""
        return self.failure is None


@dataclass(frozen=True)
class Campaign:
    """A Monte Carlo campaign: ``summary`` is ``campaign.json``, ``runs`` the rows of
    ``runs.csv`` (one dict per run, in index order, values as the CLI writes them)."""

    summary: dict
    runs: list = field(default_factory=list)


def _portable(scenario):
    """The scenario in a form any process on any machine can read: a TOML file travels as its
    text with its file stem (the name of a scenario file without a ``name`` key)."""
    if isinstance(scenario, (str, os.PathLike)):
        path = os.fspath(scenario)
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                return ("toml", f.read(), pathlib.Path(path).stem)
        return path
    return scenario


def fly(scenario, controller=None, dt=None, duration=None):
    """Flies ``scenario`` and returns a :class:`Flight`.

    ``controller`` overrides the scenario's controller kind (e.g. "lee"), ``dt`` its integration
    step (s), ``duration`` its simulated duration (s). Raises :class:`aerobat.ScenarioError`
    (with ``key``) when the scenario cannot be loaded or planned; a run that fails on the way
    returns with ``failure`` set.
    """
    if isinstance(scenario, os.PathLike):
        scenario = os.fspath(scenario)
    trace, summary, failure = _aerobat._fly(scenario, controller, dt, duration)
    return Flight(trace=trace, summary=summary, failure=failure)


def _shard(scenario, seed, indices, controller, dt, duration):
    """Flies runs ``indices`` (module-level so that executors can pickle it)."""
    return _aerobat._campaign_shard(scenario, seed, list(indices), controller, dt, duration)


def campaign(scenario, runs=None, seed=None, executor=None, *, shards=None, controller=None, dt=None,
             duration=None):
    """Runs ``runs`` perturbed flights of ``scenario`` (default: its ``[campaign]`` table's runs
    and seed) and returns a :class:`Campaign`.

    Run k draws its perturbation from (``seed``, k) alone, so the runs are sharded by seed
    index and the result is bit-identical for any shard count and any executor (only
    ``summary["wall_time_s"]`` measures the machine). ``executor`` is any
    ``concurrent.futures.Executor``: None flies every run in this process (in parallel on the
    cores), a ``ProcessPoolExecutor``, a Dask ``distributed.Client(...).get_executor()``, Ray's
    ``ray.util.multiprocessing`` pool executor, ...; ``shards`` is the number of pieces (default
    one per run batch of at most 16 runs with an executor, one without).
    """
    start = time.perf_counter()
    scenario = _portable(scenario)
    default_runs, default_seed = _aerobat._campaign_defaults(scenario)
    runs = default_runs if runs is None else int(runs)
    seed = default_seed if seed is None else int(seed)
    if runs < 0:
        raise ValueError(f"runs must be non-negative, got {runs}")
    if shards is None:
        shards = 1 if executor is None else max(1, -(-runs // 16))
    shards = max(1, min(int(shards), max(runs, 1)))
    pieces = [range(k, runs, shards) for k in range(shards)]
    if executor is None:
        results = [_shard(scenario, seed, piece, controller, dt, duration) for piece in pieces]
    else:
        futures = [executor.submit(_shard, scenario, seed, piece, controller, dt, duration) for piece in pieces]
        results = [f.result() for f in futures]
    records = sorted((record for rows, _ in results for record in rows), key=lambda r: int(r["run"]))
    summary = _aerobat._campaign_summary(
        scenario, seed, runs, [stats for _, stats in results], time.perf_counter() - start, controller, dt, duration
    )
    return Campaign(summary=summary, runs=records)
