"""One run at a time per result store: a kernel lock on ``run.lock``, with the owner's record.

Two runs on one store would compute the same cases twice, and the second's
start-up clean would delete the first's half-written files. `run_lock` holds
an exclusive ``flock`` on ``<store>/run.lock`` for the duration of a run. The
kernel drops that lock when its process ends in any way (``kill -9``
included), so there is no stale lock to take over and no window in which two
runs hold it: the one that gets the kernel lock is the owner, every other
run is refused with `StoreLocked`. The file holds the owner's host, process
and start time, written after the lock is taken, for the refusal message.

Taking the lock checks that the locked file is still the one at the path
(a releasing run deletes it; a run that opened the old file and locked it
after the deletion tries again). A record found under a free kernel lock is
left by a run that ended without releasing: empty or unreadable (killed
between creating and writing the file), or naming a process that no longer
exists; it is taken over. A record naming a live process on this host, or
a process on another host (a run of an older drivetrain_mbs, which wrote the
record without a kernel lock, or a file system without ``flock``) is
respected and the run refused.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import socket
import time
from collections.abc import Iterator
from pathlib import Path

from ..errors import ModelError

try:
    import fcntl
except ImportError:  # pragma: no cover  (Windows: a byte-range lock, also dropped at exit)
    fcntl = None
    import msvcrt

LOCK_NAME = "run.lock"
"""File name of the lock inside the store folder."""

_LOG = logging.getLogger(__name__)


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


def _record(fd: int) -> dict | None:
    """The owner record in an open lock file; None when empty or unreadable."""
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        data = os.read(fd, 4096)
        record = json.loads(data.decode("utf-8"))
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) else None


def _who(record: dict | None) -> str:
    if record is None:
        return "a run whose owner record is not written yet or unreadable"
    return (f"process {record.get('pid', '?')} on {record.get('host', '?')}, started "
            f"{record.get('started', '?')}")


def _refuse(lock: Path, record: dict | None) -> StoreLocked:
    return StoreLocked(f"another run ({_who(record)}) is using this store; wait for it, or "
                       f"delete {lock} if no run is active", "store")


def _left_by_live_run(record: dict | None) -> bool:
    """A record found under a free kernel lock that still names a possible owner."""
    if record is None:
        return False
    if record.get("host") != socket.gethostname():
        return True  # another host's process cannot be checked
    pid = record.get("pid")
    return not isinstance(pid, int) or isinstance(pid, bool) or _alive(pid)


def _open(lock: Path) -> tuple[int, bool]:
    """An fd of the file at ``lock`` (created when missing) and whether it was there before."""
    while True:
        try:
            return os.open(lock, os.O_RDWR | os.O_CREAT | os.O_EXCL, 0o644), False
        except FileExistsError:
            pass
        try:
            return os.open(lock, os.O_RDWR), True
        except FileNotFoundError:  # deleted in between by a releasing run
            continue


def _try_lock(fd: int) -> bool:
    """Take the exclusive kernel lock of an open file without waiting; False when held."""
    if fcntl is None:  # pragma: no cover
        try:
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
        except OSError:
            return False
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return False
    return True


def _lock_open(lock: Path) -> tuple[int, bool] | None:
    """(fd, found) of the file at ``lock`` holding its kernel lock; None when another holds it."""
    while True:
        fd, found = _open(lock)
        try:
            held = _try_lock(fd)
        except BaseException:
            os.close(fd)
            raise
        if not held:
            os.close(fd)
            return None
        try:
            same = os.stat(lock).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            return fd, found
        os.close(fd)  # locked a file a releasing run had deleted: try the new one


def _acquire(lock: Path, record: str) -> int:
    opened = _lock_open(lock)
    if opened is None:
        owner = None
        with contextlib.suppress(OSError, ValueError):
            owner = json.loads(lock.read_text(encoding="utf-8"))
        raise _refuse(lock, owner if isinstance(owner, dict) else None) from None
    fd, found = opened
    try:
        previous = _record(fd)
        if _left_by_live_run(previous):
            raise _refuse(lock, previous)
        if found:
            who = _who(previous) if previous else "a run (empty or unreadable record)"
            _LOG.warning("taking over the lock %s left by %s, which ended without releasing it",
                         lock, who)
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, record.encode("utf-8"))
        os.fsync(fd)
    except BaseException:
        os.close(fd)
        raise
    return fd


@contextlib.contextmanager
def run_lock(root: str | Path) -> Iterator[None]:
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
    fd = _acquire(lock, record)
    try:
        yield lock
    finally:
        try:  # delete while still holding the kernel lock, then release it
            with contextlib.suppress(FileNotFoundError, PermissionError):  # Windows: kept
                if os.stat(lock).st_ino == os.fstat(fd).st_ino:
                    lock.unlink()
        finally:
            os.close(fd)
