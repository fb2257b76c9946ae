"""`Study`: one analysis over a grid and/or a list of model and argument overrides."""

from __future__ import annotations

import json
import sys
import tempfile
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from drivetrain_base.version import __version__
from .. import examples
from ..errors import ModelError
from ..gearbox import Gearbox
from ..gearbox import gearbox_from_dict
from ..gearbox.model_file import gearbox_to_dict
from . import outputs
from .analysis_registry import analysis_entry
from .cases import CASE_DIM, build_cases, explicit_cases, grid_axes
from .collect import case_table, collect
from .lock import run_lock
from .paths import apply_overrides, to_plain
from .runner import (StudyInterrupted, ThreadLimit, failure_record, open_executor,
                     run_tasks)
from .store import ResultStore


@dataclass(frozen=True)
class RunReport:
    """What one `Study.run` did.

    Attributes
    ----------
    total : int
        Cases in the study (-).
    reused : int
        Cases already finished in the store (-).
    computed : int
        Cases run and finished now (-).
    failed : int
        Cases run now that failed (recorded in the store) (-).
    skipped_failed : int
        Cases that had failed before and were not retried (-).
    not_run : int
        Cases left to do because the run was interrupted (-).
    seconds : float
        Wall time of the run (s).
    executor : str
        Where the cases ran.
    damaged : int
        Cases whose stored file was unreadable (truncated, corrupted): moved
        to the store's ``damaged/`` folder and run again (-).
    """

    total: int
    reused: int
    computed: int
    failed: int
    skipped_failed: int
    not_run: int
    seconds: float
    executor: str
    damaged: int = 0

    def __str__(self) -> str:
        damaged = (f", {self.damaged} damaged (moved to damaged/, run again)" if self.damaged
                   else "")
        return (f"{self.total} cases: {self.computed} computed, {self.reused} reused, "
                f"{self.failed} failed, {self.skipped_failed} failed before (not retried), "
                f"{self.not_run} not run{damaged}; {self.seconds:.1f} s on {self.executor}")


class Study:
    """An analysis run over many model and argument variants, stored case by case.

    Parameters
    ----------
    analysis : str or callable
        A registered analysis (``"static"``, ``"modal"``, ``"campbell"``,
        ``"forced_response"``, ``"damping_study"``) or its function (``dm.modal``).
    base_model : Gearbox or mapping or str or Path
        The model: a gearbox, a model-file dict, a model file or an example name.
    grid : mapping, optional
        Path -> values (a list, or a table label -> value): the Cartesian
        product is studied. Paths address the model file
        (``bearings.B3.damping``, ``operating.input_torque``, ``housing``,
        ``bearings.*.stiffness.radial``) or, under ``analysis.``, arguments.
    cases : sequence of mapping, or mapping of label to mapping, optional
        Explicit cases, each a table path -> value (optional ``label``);
        combined with every grid point.
    store : str or Path, optional
        Folder of the result store; default a new temporary folder.
    name : str, optional
        Study name (progress display, outputs).
    arguments : mapping, optional
        Analysis arguments as a table, for names that `Study` itself takes
        (the ``cases`` of ``damping_study``); merged with ``analysis_kwargs``.
    **analysis_kwargs : Any
        Arguments of the analysis for every case (plain values or the
        objects the analysis takes, e.g. ``damping=dm.DampingSpec(...)``).

    Attributes
    ----------
    cases : list of Case
        Every case, in order.
    dims : tuple of str
        Dimensions of the collected results: ``case`` (explicit cases) and
        the grid paths.
    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> study = dm.Study("modal", dm.examples.ev_two_stage(),
    ...                  grid={"operating.input_torque": [100.0, 320.0]}, max_frequency=3000.0)
    >>> [case.label for case in study.cases]
    ['operating.input_torque=100.0', 'operating.input_torque=320.0']
    """

    def __init__(self, analysis, base_model, grid: Mapping | None = None, cases=None, *,
                 store=None, name: str | None = None, arguments: Mapping | None = None,
                 **analysis_kwargs) -> None:
        self.entry = analysis_entry(analysis)
        self.base_model = _model_dict(base_model)
        given = dict(arguments or {})
        for key in set(given) & set(analysis_kwargs):
            raise ModelError("given twice (arguments and keyword)", f"analysis.{key}")
        given.update(analysis_kwargs)
        self.arguments = {k: to_plain(v, f"analysis.{k}") for k, v in given.items()}
        self.axes = grid_axes(grid)
        self.explicit = explicit_cases(cases)
        self.cases = build_cases(self.entry, self.base_model, self.axes, self.explicit,
                                 self.arguments)
        self.dims = ((CASE_DIM,) if self.explicit else ()) + tuple(a.path for a in self.axes)
        self.name = name or f"{self.entry.name}_study"
        self._store = ResultStore(store) if store is not None else None

    @property
    def store(self) -> ResultStore:
        """The result store (a new temporary folder, made on first use, when none was given)."""
        if self._store is None:
            self._store = ResultStore(tempfile.mkdtemp(prefix="drivetrain_mbs_study_"))
        return self._store

    def __repr__(self) -> str:
        return (f"Study({self.entry.name!r}, {len(self.cases)} cases, dims={self.dims}, "
                f"store={str(self.store.root)!r})")

    # ---------------------------------------------------------------- running
    def status(self) -> dict[str, int]:
        """How many cases are done, failed and missing in the store.

        Returns
        -------
        dict
            ``{"done": n, "failed": n, "missing": n}``; a case whose file is
            damaged counts as missing (the next run computes it; `table`
            shows ``damaged``).
        """
        out = {"done": 0, "failed": 0, "missing": 0}
        for case in self.cases:
            state = self.store.status(case.key)
            out["missing" if state == "damaged" else state] += 1
        return out

    def run(self, executor=None, *, workers: int | None = None, retry_failed: bool = False,
            progress: bool | None = None, threads: int = 1) -> RunReport:
        """Run every case the store does not hold yet.

        Parameters
        ----------
        executor : None, "serial", "processes", int, Executor or distributed.Client, optional
            None or ``"serial"``: here, one case after the other;
            ``"processes"`` (or a number): local worker processes (default
            every core); any ``concurrent.futures`` executor; a Dask
            ``distributed.Client`` (a ``LocalCluster`` or a scheduler address).
        workers : int, optional
            Number of local processes for ``"processes"`` (-).
        retry_failed : bool, optional
            Run the cases that failed before again.
        progress : bool, optional
            Show a progress bar (done, failed, ETA); default only when
            standard error is a terminal.
        threads : int, optional
            BLAS threads per case (0 leaves the library default): the
            matrices of a case are small, and on a shared machine several
            BLAS threads per case are much slower than one. Set in this
            process for the run (cases in threads here follow it: OpenBLAS
            ignores a limit set inside a thread) and per case in workers (-).

        Returns
        -------
        RunReport
            Counts and time. Raises `StudyInterrupted` (with the report) when
            the executor lost its workers before every case ran; the finished
            cases are stored and the next `run` computes only the rest.
            Raises `StoreLocked` when another run is using the store.
        """
        with run_lock(self.store.root):
            return self._run(executor, workers, retry_failed, progress, threads)

    def _run(self, executor, workers, retry_failed, progress, threads) -> RunReport:
        """`run` while holding the store's lock."""
        start = time.perf_counter()
        self.store.clean()
        self.store.write_manifest(self.manifest())
        state = {c.key: self.store.status(c.key) for c in self.cases}
        damaged = [key for key, s in state.items() if s == "damaged"]
        for key in damaged:  # unreadable: kept aside for inspection, computed again
            self.store.quarantine(key)
        todo = {c.key: c for c in self.cases if state[c.key] in ("missing", "damaged")
                or (retry_failed and state[c.key] == "failed")}
        tasks = [(key, self._task(case, threads)) for key, case in todo.items()]
        reused = sum(1 for c in self.cases if state[c.key] == "done")
        counts = {"done": 0, "failed": 0}
        pool, owned, where = open_executor(executor, workers, len(todo))
        with _progress(progress, len(tasks), self.name, reused) as bar, ThreadLimit(threads):
            def handle(key, status, payload):
                self._record(todo[key], status, payload, counts)
                bar.set_postfix(failed=counts["failed"], refresh=False)
            complete = run_tasks(tasks, pool, owned, handle, bar)
        skipped = sum(1 for c in self.cases if state[c.key] == "failed" and c.key not in todo)
        report = RunReport(len(self.cases), reused, counts["done"], counts["failed"], skipped,
                           len(todo) - counts["done"] - counts["failed"],
                           time.perf_counter() - start, where, len(damaged))
        if not complete:
            raise StudyInterrupted(f"the executor lost its workers: {report}; run again to "
                                   "compute the rest", report)
        return report

    def _task(self, case, threads: int) -> str:
        return json.dumps({"analysis": self.entry.name, "module": self.entry.module,
                           "model": apply_overrides(self.base_model, case.overrides),
                           "case": case.description(), "threads": threads})

    def _record(self, case, status: str, payload, counts: dict) -> None:
        if status == "done":
            self.store.write_done(case.key, payload)
            counts["done"] += 1
            return
        if status == "lost":  # the executor, not the case, raised (e.g. a worker died)
            spec = {"analysis": self.entry.name, "case": case.description()}
            payload = json.dumps(failure_record(spec, payload, repr(payload), 0.0))
        self.store.write_failed(case.key, json.loads(payload))
        counts["failed"] += 1

    # ------------------------------------------------------------- results
    def failures(self) -> list[dict]:
        """Failure records of the failed cases (error type, message, path, traceback).

        Returns
        -------
        list of dict
            One per failed case, in case order.
        """
        return [self.store.read_failure(c.key) for c in self.cases
                if self.store.status(c.key) == "failed"]

    def results(self):
        """The finished cases' results as one labelled dataset.

        Returns
        -------
        xarray.Dataset
            Every result variable over the study's dims (explicit cases,
            grid paths) and its own; unfinished cases are NaN; ``status``
            tells done / failed / missing per case.
        """
        return collect(self)

    def table(self):
        """One row per case: label, coordinates, status, time, error.

        Returns
        -------
        pandas.DataFrame
            The case table.
        """
        return case_table(self)

    def write_outputs(self, folder) -> list[Path]:
        """Write the study's CSV tables and PNG figures.

        Parameters
        ----------
        folder : str or Path
            Target folder.

        Returns
        -------
        list of Path
            Files written.
        """
        return outputs.write_outputs(self, Path(folder))

    # ------------------------------------------------------------ persistence
    def manifest(self) -> dict:
        """The study as plain data (what ``study.json`` of the store holds).

        Returns
        -------
        dict
            name, analysis, base model, grid, cases, arguments, case keys.
        """
        grid = {a.path: (list(a.values) if a.labels == a.values else dict(zip(a.labels, a.values)))
                for a in self.axes}
        return {"name": self.name, "analysis": self.entry.name, "module": self.entry.module,
                "library_version": __version__, "base_model": self.base_model, "grid": grid,
                "cases": [dict(o, label=label) for label, o in self.explicit],
                "arguments": self.arguments, "keys": [c.key for c in self.cases]}

    @classmethod
    def open(cls, store) -> "Study":
        """Reopen the study of a result store folder (to resume it or read results).

        Parameters
        ----------
        store : str or Path
            Store folder with a ``study.json``.

        Returns
        -------
        Study
            The same study on the same store.
        """
        m = _manifest(store)
        analysis_entry(m["analysis"], m.get("module"))
        return cls(m["analysis"], m["base_model"], grid=m["grid"], cases=m["cases"] or None,
                   store=store, name=m["name"], arguments=m["arguments"])


_MANIFEST_KEYS = ("analysis", "base_model", "grid", "cases", "name", "arguments")


def _manifest(store) -> dict:
    """The store's ``study.json``; a corrupt or incomplete one is a ModelError naming it."""
    path = str(Path(store) / "study.json")
    m = ResultStore(store).read_manifest()
    missing = [k for k in _MANIFEST_KEYS if k not in m]
    if missing:
        raise ModelError(f"incomplete study description: no {', '.join(missing)}", path)
    return m


def _model_dict(model) -> dict:
    """Validated, plain model-file dict of a gearbox, dict, model file or example name."""
    if isinstance(model, (str, Path)):
        name = str(model)
        model = (examples.BUILDERS[name]() if name in examples.BUILDERS and not Path(name).exists()
                 else Gearbox.load(name))
    elif isinstance(model, Mapping):
        model = gearbox_from_dict(model)
    if not isinstance(model, Gearbox):
        raise ModelError(f"must be a Gearbox, a model dict, a file or an example name, got "
                         f"{type(model).__name__}", "base_model")
    return to_plain(gearbox_to_dict(model), "model")


class _Quiet:
    def update(self, n: int = 1) -> None:
        pass

    def set_postfix(self, **kwargs) -> None:
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        pass


def _progress(enabled: bool | None, total: int, name: str, reused: int):
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled or total == 0:
        return _Quiet()
    from tqdm import tqdm
    return tqdm(total=total, desc=f"{name} ({reused} reused)" if reused else name, unit="case",
                file=sys.stderr, dynamic_ncols=True, postfix={"failed": 0})
