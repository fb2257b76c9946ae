"""Many runs taking one store's run lock at once: does any moment have two holders?

Used by tests/test_reliability_store.py (a bounded number of trials) and by
benchmarks/lock_race.py (500 and more). Each trial leaves a lock file as a
run that died without releasing it would (a dead process's record, an empty
file, garbage), then forks ``contenders`` processes that wait for a common
start time and call `run_lock`. A holder records the monotonic clock
(system-wide on Linux) when it has the lock and when it lets go; the
intervals of all holders of a trial must not overlap. A holder also creates
a marker file exclusively while it holds the lock, which fails at once when
another holder's marker is there.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import time
from pathlib import Path

from drivetrain_mbs.studies.lock import LOCK_NAME, StoreLocked, run_lock

STALE = ("dead", "empty", "garbage", "none")
"""What the lock file of a trial holds before the contenders start."""


def _dead_pid() -> int:
    child = multiprocessing.get_context("fork").Process(target=os._exit, args=(0,))
    child.start()
    child.join()
    return child.pid


def _stale_lock(store: Path, kind: str) -> None:
    import socket
    lock = store / LOCK_NAME
    if kind == "dead":
        lock.write_text(json.dumps({"pid": _dead_pid(), "host": socket.gethostname(),
                                    "started": "then"}))
    elif kind == "empty":
        lock.write_bytes(b"")
    elif kind == "garbage":
        lock.write_bytes(b"\x00{\"pid\": 12")


def _contend(store: str, start: float, hold: float, out: str) -> None:
    while time.monotonic() < start:
        pass
    try:
        with run_lock(store):
            got = time.monotonic()
            try:
                marker = os.open(Path(store) / "holder", os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                clash = True
            else:
                clash = False
                os.close(marker)
            time.sleep(hold)
            if not clash:
                os.unlink(Path(store) / "holder")
            left = time.monotonic()
        Path(out).write_text(json.dumps({"held": [got, left], "clash": clash}))
    except StoreLocked as exc:
        Path(out).write_text(json.dumps({"refused": str(exc)}))


def trial(folder: Path, kind: str, contenders: int = 3, hold: float = 0.002) -> dict:
    """One race on a fresh store.

    Parameters
    ----------
    folder : Path
        Empty folder for this trial.
    kind : {"dead", "empty", "garbage", "none"}
        The lock file left before the race.
    contenders : int
        Processes racing (-).
    hold : float
        How long a holder keeps the lock (s).

    Returns
    -------
    dict
        ``holders`` (number that got the lock), ``overlaps`` (pairs of holders
        whose intervals overlap, plus marker clashes), ``refusals`` (messages),
        ``left`` (whether a lock file is left behind).
    """
    store = folder / "store"
    store.mkdir(parents=True)
    _stale_lock(store, kind)
    ctx = multiprocessing.get_context("fork")
    start = time.monotonic() + 0.05
    outs = [folder / f"out{i}.json" for i in range(contenders)]
    procs = [ctx.Process(target=_contend, args=(str(store), start, hold, str(o))) for o in outs]
    for p in procs:
        p.start()
    for p in procs:
        p.join(30)
    results = [json.loads(o.read_text()) for o in outs]
    held = sorted(r["held"] for r in results if "held" in r)
    overlaps = sum(1 for a, b in zip(held, held[1:]) if b[0] < a[1])
    overlaps += sum(1 for r in results if r.get("clash"))
    return {"holders": len(held), "overlaps": overlaps,
            "refusals": [r["refused"] for r in results if "refused" in r],
            "left": (store / LOCK_NAME).exists()}
