"""One run at a time per result store: a lock file with the owner's host and process.

Two runs on one store would compute the same cases twice, and the second's
start-up clean would delete the first's half-written files. `run_lock`
creates ``<store>/run.lock`` exclusively for the duration of a run; a lock
left by a process that no longer exists on this host (a killed run) is
taken over, one held by a live process or by another host is refused with
`StoreLocked`.
"""

from __future__ import annotations

import contextlib
import json
import os
import socket
import time
from pathlib import Path

from ..errors import ModelError

LOCK_NAME = "run.lock"
"""File name of the lock inside the store folder."""


class StoreLocked(ModelError):
    """Another run holds the result store.

    Parameters
    ----------
    message : str
        Who holds the store (host, process, start) and what to do.
    path : str, optional
        The field: ``"store"``.
    """


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by another user
        return True
    return True


def _owner(lock: Path) -> dict:
    try:
        return json.loads(lock.read_text())
    except (OSError, ValueError):
        return {}


def _acquire(lock: Path, record: str) -> None:
    for _ in range(3):
        try:
            handle = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            owner = _owner(lock)
            here = owner.get("host") == socket.gethostname()
            if here and isinstance(owner.get("pid"), int) and not _alive(owner["pid"]):
                with contextlib.suppress(FileNotFoundError):
                    lock.unlink()  # left by a run that was killed
                continue
            who = f"process {owner.get('pid', '?')} on {owner.get('host', '?')}"
            raise StoreLocked(f"another run ({who}, started {owner.get('started', '?')}) is "
                              f"using this store; wait for it, or delete {lock} if no run is "
                              "active", "store") from None
        with os.fdopen(handle, "w") as out:
            out.write(record)
        return
    raise StoreLocked(f"could not take the lock {lock}", "store")


@contextlib.contextmanager
def run_lock(root):
    """Hold the store's run lock while the block runs.

    Parameters
    ----------
    root : str or Path
        Store folder (created when missing).

    Yields
    ------
    pathlib.Path
        The lock file.
    """
    folder = Path(root)
    folder.mkdir(parents=True, exist_ok=True)
    lock = folder / LOCK_NAME
    record = json.dumps({"pid": os.getpid(), "host": socket.gethostname(),
                         "started": time.strftime("%Y-%m-%d %H:%M:%S")})
    _acquire(lock, record)
    try:
        yield lock
    finally:
        if _owner(lock).get("pid") == os.getpid():
            with contextlib.suppress(FileNotFoundError):
                lock.unlink()
