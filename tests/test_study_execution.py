"""Running studies on executors: local processes, a Dask LocalCluster, killed workers, the CLI.

Reference: the serial run of the same study; results on any executor must be
identical (same BLAS threading, same code), and a killed run must leave only
whole case files and resume with exactly the cases it had not finished.
"""

import concurrent.futures as cf
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.cli import main
from drivetrain_mbs.studies import Study, StudyInterrupted
from drivetrain_mbs.studies.store import decode_case
from drivetrain_mbs.units import rpm

HERE = Path(__file__).resolve().parent
SPEEDS = list(np.linspace(800.0, 9000.0, 10) * rpm)


@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


def _forced(ev, store):
    return Study("forced_response", ev, store=store, speeds=SPEEDS,
                 grid={"analysis.torque": [160.0, 320.0],
                       "bearings.B5.stiffness.radial": [1.5e8, 3e8]})


@pytest.fixture(scope="module")
def serial_reference(ev, tmp_path_factory):
    study = _forced(ev, tmp_path_factory.mktemp("serial"))
    study.run()
    return study.results()


def _interrupting(ev, store, marker, delay=0.0, after_a_case=False):
    import study_helpers  # noqa: F401  (registers interrupting_static)
    cases = [{"operating.input_torque": t} for t in (100.0, 150.0, 200.0, 250.0, 300.0)]
    cases[1].update({"analysis.marker": str(marker), "analysis.delay": delay})
    if after_a_case:  # the stop waits for a finished case, whatever the machine's load
        cases[1]["analysis.after"] = str(Path(store) / "cases")
    return Study("interrupting_static", ev, cases=cases, store=store)


def test_local_processes_and_thread_pool_give_the_serial_results(ev, tmp_path, serial_reference):
    processes = _forced(ev, tmp_path / "processes")
    report = processes.run("processes", workers=2)
    assert report.executor == "2 local processes" and report.computed == 4
    assert processes.results().identical(serial_reference)
    with cf.ThreadPoolExecutor(2) as pool:  # any concurrent.futures executor
        threads = _forced(ev, tmp_path / "threads")
        threads.run(pool)
    # identical too: the run sets the BLAS limit in this (main) thread, which the pool's
    # threads follow (a limit set inside a thread is ignored by OpenBLAS)
    assert threads.results().identical(serial_reference)


def test_dask_local_cluster_matches_serial_and_survives_a_killed_worker(
        ev, tmp_path, serial_reference):
    """2-worker LocalCluster: identical results; a worker SIGTERMed mid-case is replaced by
    its nanny and the case reruns, so the study completes."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        study = _forced(ev, tmp_path / "dask")
        report = study.run(client)
        assert report.computed == 4 and report.executor.startswith("Dask client")
        assert study.results().identical(serial_reference)
        marker = tmp_path / "kill"
        marker.touch()
        killed = _interrupting(ev, tmp_path / "killed", marker, delay=0.3)
        report = killed.run(client)
    assert not marker.exists(), "a worker claimed the marker and killed itself"
    assert (report.computed, report.failed) == (5, 0)


def test_killed_local_worker_leaves_finished_cases_and_the_rerun_does_the_rest(ev, tmp_path):
    marker = tmp_path / "kill"
    marker.touch()
    study = _interrupting(ev, tmp_path / "store", marker, after_a_case=True)
    with pytest.raises(StudyInterrupted) as info:
        study.run("processes", workers=2)
    assert not marker.exists()
    state = study.status()
    finished = state["done"]
    assert state["failed"] == 0 and 1 <= finished <= 4 and info.value.report.not_run == 5 - finished
    for path in study.store.cases.iterdir():  # only whole case files
        meta, arrays = decode_case(path)
        assert path.name == f"{meta['case']['key']}.npz" and "mesh_force" in arrays.data
    rerun = study.run("processes", workers=2)
    assert (rerun.computed, rerun.reused, rerun.failed) == (5 - finished, finished, 0)
    assert study.status() == {"done": 5, "failed": 0, "missing": 0}


class _LostExecutor(cf.Executor):
    """An executor whose tasks fail outside the case (e.g. a worker that died)."""

    def __init__(self, error):
        self.error = error

    def submit(self, fn, /, *args, **kwargs):
        future = cf.Future()
        future.set_exception(self.error)
        return future


def test_executor_errors_are_failures_or_interruptions(ev, tmp_path):
    study = Study("static", ev, grid={"operating.input_torque": [100.0, 200.0]}, store=tmp_path)
    report = study.run(_LostExecutor(RuntimeError("worker lost")))
    assert report.failed == 2
    assert {f["error_type"] for f in study.failures()} == {"RuntimeError"}
    with pytest.raises(StudyInterrupted, match="lost its workers"):
        study.run(_LostExecutor(cf.BrokenExecutor("pool broken")), retry_failed=True)
    with pytest.raises(dm.ModelError, match="executor: must be None or 'serial'"):
        study.run(executor="cluster")


STUDY_FILE = """
schema_version = 1
name = "cli_modal"
model = "ev_two_stage"

[analysis]
name = "modal"
max_frequency = 3000.0

[grid]
"operating.input_torque" = [{torques}]
"bearings.B1.stiffness.radial" = {{ values = [150.0, 300.0], unit = "MPa" }}
"""


def test_cli_study_writes_tables_and_figures_and_resumes(tmp_path, capsys):
    path = tmp_path / "modal.toml"
    path.write_text(STUDY_FILE.format(torques="100.0, 320.0"))
    out = tmp_path / "out"
    assert main(["study", str(path), "--workers", "1", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "4 cases: 4 computed, 0 reused" in text
    for name in ("cases.csv", "mode.csv", "mode_mesh.csv", "frequency.png", "critical_speed.png"):
        assert (out / name).stat().st_size > 0, name
    import pandas as pd
    modes = pd.read_csv(out / "mode.csv")
    assert set(modes["bearings.B1.stiffness.radial"]) == {1.5e8, 3e8}
    assert {"operating.input_torque", "mode", "frequency", "label"} <= set(modes.columns)
    assert main(["study", str(path), "--workers", "1", "--out", str(out)]) == 0
    assert "0 computed, 4 reused" in capsys.readouterr().out
    assert main(["study", str(path), "--out", str(out), "--list"]) == 0
    assert capsys.readouterr().out.count("done") == 4


def test_cli_study_killed_by_sigterm_resumes_with_the_missing_cases(tmp_path, capsys):
    """SIGTERM to a running ``drivetrain-mbs study`` (serial): finished cases stay intact."""
    path = tmp_path / "modal.toml"
    path.write_text(STUDY_FILE.format(torques=", ".join(str(t) for t in range(60, 360, 60))))
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    proc = subprocess.Popen([sys.executable, "-m", "drivetrain_mbs.cli", "study", str(path),
                             "--workers", "1", "--out", str(out)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    cases = out / "store" / "cases"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list(cases.glob("*.npz"))) < 2:
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) == 5, proc.stderr.read().decode()  # documented: interrupted
    proc.stderr.close()
    finished = len(list(cases.glob("*.npz")))
    assert 2 <= finished < 10, "stopped mid-study"
    for file in cases.glob("*.npz"):
        decode_case(file)
    assert main(["study", str(path), "--workers", "1", "--out", str(out)]) == 0
    assert f"10 cases: {10 - finished} computed, {finished} reused, 0 failed" in (
        capsys.readouterr().out)


def test_cli_study_with_a_bad_case_exits_4_and_records_it(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text('schema_version = 1\n[analysis]\nname = "static"\n'
                    '[grid]\n"bearings.B1.stiffness.radial" = [2e8, -1.0]\n')
    out = tmp_path / "out"
    assert main(["study", str(path), "--workers", "1", "--out", str(out)]) == 4
    text = capsys.readouterr().out
    assert "1 computed" in text and "1 failed" in text
    assert "failed: bearings.B1.stiffness.radial=-1.0: ModelError: bearings.B1.stiffness.radial" in text
    import pandas as pd
    cases = pd.read_csv(out / "cases.csv")
    assert list(cases["status"]) == ["done", "failed"]
    assert cases["path"].iloc[1] == "bearings.B1.stiffness.radial"
    assert (out / "bearing.csv").exists() and (out / "bearing_radial.png").exists()
