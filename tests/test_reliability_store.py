"""Reliability of the study store: damaged case files, the run lock, killed runs and workers.

Issue 16 items 1, 2 and 8. References: the store's own guarantees
(docs/reliability.md): a case file counts only when it reads back whole; at
no moment do two runs hold a store's lock; a lock left by a run that died is
never an obstacle; a killed run leaves only whole files and the next run
computes exactly the cases not stored; local workers end with their parent.
Results of recomputed cases are compared with the serial run of the same
study (bit-identical: same code, same BLAS threading).
"""

import json
import logging
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.cli import main
from drivetrain_mbs.studies import Study, StoreLocked
from drivetrain_mbs.studies.lock import LOCK_NAME, run_lock
from drivetrain_mbs.studies.store import CaseDamaged, decode_case

from race_tools import STALE, trial

TORQUES = [80.0, 120.0, 160.0, 200.0, 240.0, 280.0, 320.0, 360.0]

STUDY_FILE = """
schema_version = 1
name = "reliability"
model = "ev_two_stage"

[analysis]
name = "{analysis}"

[grid]
"operating.input_torque" = [{torques}]
"""


@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


@pytest.fixture(scope="module")
def finished(ev, tmp_path_factory):
    """An 8-case static study run serially, and its results."""
    root = tmp_path_factory.mktemp("reference")
    study = Study("static", ev, grid={"operating.input_torque": TORQUES}, store=root / "store")
    study.run()
    return root / "store", study.results()


def _copy(store: Path, to: Path) -> Study:
    import shutil
    shutil.copytree(store, to)
    return Study.open(to)


@pytest.mark.parametrize("damage", ["truncate", "flip", "empty"])
def test_a_damaged_case_file_is_reported_moved_aside_and_recomputed(finished, tmp_path, damage):
    """Reproducer of item 1: a truncated file was reused forever and crashed every read."""
    store, reference = finished
    study = _copy(store, tmp_path / "store")
    path = study.store.done_path(study.cases[3].key)
    data = bytearray(path.read_bytes())
    if damage == "truncate":
        data = data[: len(data) // 2]
    elif damage == "flip":  # one bit inside the compressed arrays: only the CRC sees it
        data[len(data) // 3] ^= 0x10
    else:
        data = b""
    path.write_bytes(bytes(data))
    with pytest.raises(CaseDamaged, match="unreadable case file"):
        decode_case(path)
    reopened = Study.open(study.store.root)
    assert reopened.status() == {"done": 7, "failed": 0, "missing": 1}
    table = reopened.table()
    assert list(table["status"]).count("damaged") == 1 and table["status"].iloc[3] == "damaged"
    assert "unreadable case file" in table["message"].iloc[3]
    ds = reopened.results()
    assert ds["status"].values[3] == "damaged"
    assert np.isnan(ds["bearing_radial"].sel({"operating.input_torque": TORQUES[3]})).all()
    report = reopened.run()
    assert (report.computed, report.reused, report.damaged, report.failed) == (1, 7, 1, 0)
    assert "1 damaged (moved to damaged/" in str(report)
    (aside,) = (study.store.root / "damaged").iterdir()
    assert aside.name == f"{path.name}.1" and aside.read_bytes() == bytes(data)
    assert reopened.results().identical(reference)
    again = reopened.run()
    assert (again.computed, again.reused, again.damaged) == (0, 8, 0)


def test_cli_lists_and_recovers_a_truncated_case(finished, tmp_path, capsys):
    """``--list`` shows the damaged case; the rerun exits 0 with 1 computed, 7 reused."""
    store, _ = finished
    out = tmp_path / "out"
    study = _copy(store, out / "store")
    path = tmp_path / "s.toml"
    path.write_text(STUDY_FILE.format(analysis="static", torques=", ".join(map(str, TORQUES))))
    victim = study.store.done_path(study.cases[5].key)
    victim.write_bytes(victim.read_bytes()[:200])
    assert main(["study", str(path), "--out", str(out), "--list"]) == 0
    text = capsys.readouterr().out
    assert text.count("done") == 7 and "damaged: operating.input_torque=280.0: unreadable" in text
    assert main(["study", str(path), "--workers", "1", "--out", str(out)]) == 0
    assert "8 cases: 1 computed, 7 reused, 0 failed" in capsys.readouterr().out
    assert main(["study", str(path), "--workers", "1", "--out", str(out), "--retry-failed"]) == 0
    assert "0 computed, 8 reused" in capsys.readouterr().out


def test_a_garbage_failure_record_is_damaged_not_fatal(ev, tmp_path):
    study = Study("static", ev, grid={"bearings.B3.stiffness.radial": [2e8, -5.0]},
                  store=tmp_path / "store")
    assert study.run().failed == 1
    study.store.failed_path(study.cases[1].key).write_text('{"status": "fai')
    assert study.table()["status"].tolist() == ["done", "damaged"]
    assert study.failures() == []
    report = study.run()  # moved aside and run again: it fails again, for its own reason
    assert (report.failed, report.damaged) == (1, 1)
    assert study.failures()[0]["path"] == "bearings.B3.stiffness.radial"


def test_a_garbage_study_json_is_a_model_error(finished, tmp_path):
    store, _ = finished
    study = _copy(store, tmp_path / "store")
    (study.store.root / "study.json").write_text('{"name": ')
    with pytest.raises(dm.ModelError, match="unreadable study.json"):
        Study.open(study.store.root)


# ---------------------------------------------------------------- the run lock
def test_three_runs_racing_over_a_stale_lock_never_hold_it_together(tmp_path):
    """Reproducer of item 2 (7 of 60 trials had two holders): 100 trials, 3 processes each.

    benchmarks/lock_race.py runs 500 and more.
    """
    results = [trial(tmp_path / str(i), STALE[i % len(STALE)]) for i in range(100)]
    assert sum(r["overlaps"] for r in results) == 0
    assert all(r["holders"] >= 1 for r in results), "a stale lock must never block"
    assert not any(r["left"] for r in results)
    assert all("using this store" in m for r in results for m in r["refusals"])


@pytest.mark.parametrize("content", [b"", b"\x00\x01garbage", b'{"pid": 4', b"[1, 2]"])
def test_an_empty_or_unreadable_lock_file_is_taken_over(tmp_path, caplog, content):
    """A run killed between creating and writing its lock blocked the store for good."""
    (tmp_path / LOCK_NAME).write_bytes(content)
    with caplog.at_level(logging.WARNING, logger="drivetrain_mbs.studies.lock"):
        with run_lock(tmp_path) as lock:
            record = json.loads(lock.read_text())
            assert record["pid"] == os.getpid()
    assert "ended without releasing it" in caplog.text
    assert not (tmp_path / LOCK_NAME).exists()


def test_a_holder_still_writing_its_record_is_named_clearly(tmp_path):
    """The kernel lock is held but the record is still empty: refused, and said so."""
    import fcntl
    fd = os.open(tmp_path / LOCK_NAME, os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        with pytest.raises(StoreLocked, match="owner record is not written yet or unreadable"):
            with run_lock(tmp_path):
                pass
    finally:
        os.close(fd)
    with run_lock(tmp_path):  # released with the fd: free again
        pass


def test_a_killed_holder_releases_the_lock(tmp_path):
    """kill -9 of a holder: the kernel drops its lock; the next run takes it at once."""
    code = ("import sys, time; from drivetrain_mbs.studies.lock import run_lock\n"
            "with run_lock(sys.argv[1]):\n    print('held', flush=True); time.sleep(60)\n")
    proc = subprocess.Popen([sys.executable, "-c", code, str(tmp_path)], stdout=subprocess.PIPE,
                            text=True)
    try:
        assert proc.stdout.readline().strip() == "held"
        with pytest.raises(StoreLocked, match=f"process {proc.pid} on "):
            with run_lock(tmp_path):
                pass
    finally:
        proc.kill()
        proc.wait()
        proc.stdout.close()
    with run_lock(tmp_path) as lock:
        assert json.loads(lock.read_text())["pid"] == os.getpid()


# ---------------------------------------------------------- killed runs, workers
def _children(pid: int) -> set[int]:
    """Every process whose parent is ``pid`` (from /proc)."""
    out = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.add(int(entry.name))
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _cli(path: Path, out: Path, workers: int) -> subprocess.Popen:
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    return subprocess.Popen([sys.executable, "-m", "drivetrain_mbs.cli", "study", str(path),
                             "--workers", str(workers), "--out", str(out), "--no-progress"],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_kill_9_of_a_study_leaves_no_worker_alive(tmp_path):
    """Reproducer of item 8: both workers and the resource tracker outlived the parent."""
    path = tmp_path / "s.toml"
    path.write_text(STUDY_FILE.format(analysis="modal",
                                      torques=", ".join(str(t) for t in range(40, 400, 20))))
    proc = _cli(path, tmp_path / "out", workers=2)
    deadline = time.monotonic() + 120
    children: set[int] = set()
    while time.monotonic() < deadline and len(children) < 3:  # 2 workers + resource tracker
        children = _children(proc.pid)
        time.sleep(0.1)
    assert len(children) >= 3, f"workers not started: {children}"
    proc.kill()
    proc.wait()
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and any(_alive(p) for p in children):
        time.sleep(0.1)
    assert not [p for p in children if _alive(p)], "processes outlived the killed study"


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_kill_and_resume_at_random_moments(finished, tmp_path, seed):
    """SIGKILL of the CLI (serial or 2 workers) at a random moment, twice; then the rest.

    After every kill each stored case reads back whole; the last run computes
    exactly the cases not stored and gives the serial run's results.
    """
    _, reference = finished
    rng = random.Random(seed)
    path = tmp_path / "s.toml"
    path.write_text(STUDY_FILE.format(analysis="static", torques=", ".join(map(str, TORQUES))))
    out = tmp_path / "out"
    cases = out / "store" / "cases"
    for _ in range(2):
        proc = _cli(path, out, workers=rng.choice([1, 2]))
        time.sleep(rng.uniform(1.0, 8.0))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        for file in cases.glob("*.npz") if cases.exists() else ():
            decode_case(file)
    stored = len(list(cases.glob("*.npz"))) if cases.exists() else 0
    study = Study("static", dm.examples.ev_two_stage(),
                  grid={"operating.input_torque": TORQUES}, store=out / "store")
    report = study.run()
    assert (report.computed, report.reused, report.damaged) == (8 - stored, stored, 0)
    assert study.results().identical(reference)
