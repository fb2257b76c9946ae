"""The on-disk result store of a study: one file per finished or failed case.

Layout of a store folder::

    study.json                 the study (analysis, base model, grid, cases, arguments)
    cases/<key>.npz            a finished case: its arrays and, as the member
                               ``__meta__``, a JSON text (schema version, case
                               description, library version, model hash, timing,
                               array layout)
    cases/<key>.failed.json    a failed case: the error, its key path, the traceback
    damaged/<key>.npz.<n>      a case file found unreadable, moved aside by a run

Every file is written to a temporary name in the same folder, flushed to disk
and renamed (`os.replace`), so a study stopped at any moment leaves only whole
files; leftover temporary files are removed when a run starts. Files are read
with ``allow_pickle=False``. A case file counts as done only when it reads
back whole: every zip member's CRC-32 checks and the metadata and arrays
decode (`ResultStore.status` says ``"damaged"`` otherwise); a run moves a
damaged file to ``damaged/`` and computes the case again. A case's key
hashes the analysis, the overridden model and the arguments, so the store is
content-addressed: a changed study reuses every case it shares with the old
one.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
import zlib
from pathlib import Path

import numpy as np

from drivetrain_base.atomic_files import TMP_PREFIX, atomic_write
from ..errors import ModelError
from .arrays import Arrays

STORE_SCHEMA = 1
"""Version of the case-file layout written by this library."""

_META = "__meta__"
_TMP = TMP_PREFIX
_DAMAGED = "damaged"

# what reading a damaged file raises (truncated zip, bad CRC, broken JSON or npy header)
_DAMAGE = (zipfile.BadZipFile, zlib.error, EOFError, OSError, ValueError, KeyError, TypeError,
           AttributeError, IndexError)


class CaseDamaged(ModelError):
    """A case file of the store cannot be read back whole (truncated or corrupted).

    Parameters
    ----------
    message : str
        What failed while reading it.
    path : str, optional
        The file.
    """


def encode_case(meta: dict, arrays: Arrays) -> bytes:
    """The npz file of a finished case, as bytes.

    Parameters
    ----------
    meta : dict
        Plain metadata (the schema version and the array layout are added).
    arrays : Arrays
        The case's result.

    Returns
    -------
    bytes
        Compressed npz contents.
    """
    members, layout = arrays.to_npz()
    meta = dict(meta, schema_version=STORE_SCHEMA, layout=layout)
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **members, **{_META: np.array(json.dumps(meta))})
    return buffer.getvalue()


def decode_case(source) -> tuple[dict, Arrays]:
    """Metadata and arrays of a finished case file.

    Parameters
    ----------
    source : str or Path or file-like
        The npz file.

    Returns
    -------
    tuple of (dict, Arrays)
        Metadata and result.
    """
    try:
        with np.load(source, allow_pickle=False) as npz:
            meta = json.loads(str(npz[_META][()]))
            _check_schema(meta.get("schema_version"), str(source))
            arrays = Arrays.from_npz({k: npz[k] for k in npz.files if k != _META},
                                     meta["layout"])
    except ModelError as exc:
        if not isinstance(exc, CaseDamaged) and "newer" in exc.reason:
            raise
        raise CaseDamaged(f"unreadable case file ({exc.reason})", str(source)) from None
    except _DAMAGE as exc:
        raise CaseDamaged(f"unreadable case file ({type(exc).__name__}: {exc})",
                          str(source)) from None
    return meta, arrays


def _check_schema(version, where: str) -> None:
    if not isinstance(version, int) or version < 1:
        raise ModelError(f"not a drivetrain_mbs case file (schema {version!r})", where)
    if version > STORE_SCHEMA:
        raise ModelError(f"written by a newer drivetrain_mbs (schema {version}); this version "
                         f"reads schema {STORE_SCHEMA}", where)


class ResultStore:
    """A study's folder of case files.

    Parameters
    ----------
    root : str or Path
        Store folder (created when missing).
    """

    def __init__(self, root) -> None:
        self.root = Path(root)
        self.cases = self.root / "cases"
        self.cases.mkdir(parents=True, exist_ok=True)
        self._verdicts: dict = {}  # (path, inode, size, mtime) -> damage text or ""

    def __repr__(self) -> str:
        return f"ResultStore({str(self.root)!r})"

    def done_path(self, key: str) -> Path:
        """File of a finished case.

        Parameters
        ----------
        key : str
            Case key.

        Returns
        -------
        Path
            ``cases/<key>.npz``.
        """
        return self.cases / f"{key}.npz"

    def failed_path(self, key: str) -> Path:
        """File of a failed case.

        Parameters
        ----------
        key : str
            Case key.

        Returns
        -------
        Path
            ``cases/<key>.failed.json``.
        """
        return self.cases / f"{key}.failed.json"

    def status(self, key: str) -> str:
        """``"done"``, ``"failed"``, ``"damaged"`` or ``"missing"``.

        A case file is read back whole (CRC of every member, metadata and
        arrays decoded) the first time it is seen; ``"damaged"`` means it
        exists but cannot be read (a run moves it aside and computes the
        case again, see `quarantine`).

        Parameters
        ----------
        key : str
            Case key.

        Returns
        -------
        str
            The case's state in the store.
        """
        for path, state in ((self.done_path(key), "done"), (self.failed_path(key), "failed")):
            damage = self.damage(path)
            if damage is not None:
                return "damaged" if damage else state
        return "missing"

    def damage(self, path: Path) -> str | None:
        """Why a case or failure file cannot be read: None when missing, "" when whole.

        Parameters
        ----------
        path : Path
            A ``cases/`` file.

        Returns
        -------
        str or None
            The reading error, ``""`` for a whole file, None for no file.
        """
        try:
            st = path.stat()
        except FileNotFoundError:
            return None
        stamp = (str(path), st.st_ino, st.st_size, st.st_mtime_ns)
        if stamp not in self._verdicts:
            self._verdicts[stamp] = _read_error(path)
        return self._verdicts[stamp]

    def quarantine(self, key: str) -> list[Path]:
        """Move a case's damaged files to ``damaged/`` (never overwriting an earlier one).

        Parameters
        ----------
        key : str
            Case key.

        Returns
        -------
        list of Path
            Where the damaged files are now.
        """
        moved = []
        for path in (self.done_path(key), self.failed_path(key)):
            if self.damage(path):
                folder = self.root / _DAMAGED
                folder.mkdir(exist_ok=True)
                n = len(list(folder.glob(f"{path.name}.*")))
                target = folder / f"{path.name}.{n + 1}"
                os.replace(path, target)
                moved.append(target)
        return moved

    def write_done(self, key: str, content: bytes) -> Path:
        """Store a finished case atomically and drop its failure record, if any.

        Parameters
        ----------
        key : str
            Case key.
        content : bytes
            npz file contents (`encode_case`).

        Returns
        -------
        Path
            The case file.
        """
        path = self.done_path(key)
        _atomic_write(path, content)
        self.failed_path(key).unlink(missing_ok=True)
        return path

    def write_failed(self, key: str, record: dict) -> Path:
        """Store a failure record atomically.

        Parameters
        ----------
        key : str
            Case key.
        record : dict
            Plain failure description.

        Returns
        -------
        Path
            The record file.
        """
        path = self.failed_path(key)
        _atomic_write(path, json.dumps(dict(record, schema_version=STORE_SCHEMA),
                                       indent=1).encode("utf-8"))
        return path

    def read(self, key: str) -> tuple[dict, Arrays]:
        """Metadata and arrays of a finished case.

        Parameters
        ----------
        key : str
            Case key.

        Returns
        -------
        tuple of (dict, Arrays)
            See `decode_case`.
        """
        return decode_case(self.done_path(key))

    def read_meta(self, key: str) -> dict:
        """The metadata of a finished case, without its arrays.

        Parameters
        ----------
        key : str
            Case key.

        Returns
        -------
        dict
            Case description, versions, timing, array layout.
        """
        return decode_case(self.done_path(key))[0]

    def read_failure(self, key: str) -> dict:
        """The failure record of a case.

        Parameters
        ----------
        key : str
            Case key.

        Returns
        -------
        dict
            Error type, message, key path, traceback, case description.
        """
        return _failure(self.failed_path(key))

    def clean(self) -> int:
        """Remove temporary files left by an interrupted write.

        Returns
        -------
        int
            Number of files removed (-).
        """
        stale = list(self.cases.glob(f"{_TMP}*")) + list(self.root.glob(f"{_TMP}*"))
        for path in stale:
            path.unlink(missing_ok=True)
        return len(stale)

    def write_manifest(self, manifest: dict) -> None:
        """Write ``study.json`` atomically.

        Parameters
        ----------
        manifest : dict
            Plain study description.
        """
        text = json.dumps(dict(manifest, schema_version=STORE_SCHEMA), indent=1)
        _atomic_write(self.root / "study.json", text.encode("utf-8"))

    def read_manifest(self) -> dict:
        """The study description of this store.

        Returns
        -------
        dict
            As written by `write_manifest`.
        """
        path = self.root / "study.json"
        if not path.exists():
            raise ModelError("no study.json: not a study folder", str(self.root))
        hint = "run the study from its study file to rewrite it (finished cases are kept)"
        try:
            manifest = json.loads(path.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, ValueError) as exc:
            raise ModelError(f"unreadable study.json ({exc}); {hint}", str(path)) from None
        if not isinstance(manifest, dict):
            raise ModelError(f"study.json holds no study description; {hint}", str(path))
        _check_schema(manifest.get("schema_version"), str(path))
        return manifest


def _failure(path: Path) -> dict:
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(record, dict):
            raise ValueError("not a table")
    except (UnicodeDecodeError, ValueError) as exc:
        raise CaseDamaged(f"unreadable failure record ({exc})", str(path)) from None
    _check_schema(record.get("schema_version"), str(path))
    return record


def _read_error(path: Path) -> str:
    """The error reading a case or failure file whole raises ("" when it reads)."""
    try:
        if path.name.endswith(".npz"):
            decode_case(path)
        else:
            _failure(path)
    except CaseDamaged as exc:
        return exc.reason
    except ModelError:  # a newer schema: whole, but not for this version (read says so)
        return ""
    except OSError as exc:
        return f"{type(exc).__name__}: {exc}"
    return ""


def _atomic_write(path: Path, content: bytes) -> None:
    """Write to a temporary file in the target folder, fsync, then rename over the target."""
    atomic_write(path, content, mode=0o600)  # as tempfile makes them: private to the owner
