"""Writing files so that a crash at any moment leaves the old file or the new one, whole.

`atomic_write` writes to a temporary file in the target's folder, flushes it
to disk, renames it over the target (`os.replace`, atomic on POSIX file
systems) and flushes the folder, so the rename itself survives a power cut.
The new file gets the old one's permissions, or the usual ones (0666 less
the umask) when there was none.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

TMP_PREFIX = ".tmp-"
"""Prefix of the temporary files (a folder's leftovers can be cleaned by it)."""


def atomic_write(path: str | Path, content: bytes, *, mode: int | None = None) -> None:
    """Replace ``path`` by ``content`` atomically and durably.

    Parameters
    ----------
    path : str or Path
        Target file; its folder must exist.
    content : bytes
        The new contents.
    mode : int, optional
        Permission bits; default those of the existing file, else 0666 less the umask.
    """
    path = Path(path)
    if mode is None:
        mode = _mode_of(path)
    fd, tmp = tempfile.mkstemp(prefix=f"{TMP_PREFIX}{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(content)
            f.flush()
            os.fchmod(f.fileno(), mode)
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _sync_folder(path.parent)


def _mode_of(path: Path) -> int:
    try:
        return stat.S_IMODE(path.stat().st_mode)
    except OSError:
        return 0o666 & ~_umask()


def _umask() -> int:
    try:  # Linux: read it without changing it (os.umask would, for every thread)
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    return 0o022


def _sync_folder(folder: Path) -> None:
    try:
        dir_fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)
