"""Mode-set comparison: the modal assurance criterion (MAC) and paired frequencies.

MAC (Allemang and Brown, 1982; Allemang, "The modal assurance criterion - twenty
years of use and abuse", Sound and Vibration 37(8), 2003):

    MAC(a, b) = |a^H b|^2 / ((a^H a) (b^H b))

1 for shapes that are multiples of each other, 0 for orthogonal ones. A mode set is
anything with ``frequencies`` (Hz, one per mode) and ``shapes`` (n_dof, n_modes),
optionally ``dof_labels`` (one label per row): a `ModalResult`, a housing's modes or a
measured mode set read from a file. With labels on both sides the shapes are
compared on the labels they share (a test measures fewer points than a model has).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from drivetrain_base.validation import check_real
from ..errors import ModelError
from drivetrain_base.text_table import table
from ..plotting.correlation_plots import plot_mac
from ..results import Arrays
from .channels import check_labels

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def _shapes(value: Any, key: str) -> np.ndarray:
    shapes = np.asarray(value)
    if shapes.ndim == 1:
        shapes = shapes[:, None]
    if shapes.ndim != 2 or shapes.size == 0:
        raise ModelError(f"must be a non-empty (n_dof, n_modes) array, got shape "
                         f"{shapes.shape}", key)
    if not np.all(np.isfinite(shapes)):
        raise ModelError("contains NaN or infinite values", key)
    norms = np.sum(np.abs(shapes) ** 2, axis=0)
    if not norms.max() > 0 or np.any(norms <= 1e-24 * norms.max()):
        raise ModelError(f"mode {int(np.argmin(norms)) + 1} is zero (below 1e-12 of the "
                         "largest shape) on every compared degree of freedom", key)
    return shapes


def mac(shapes_a: np.ndarray, shapes_b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion between every pair of two sets of shapes.

    Parameters
    ----------
    shapes_a : array_like, shape (n_dof, n_a)
        First set, one mode per column (any unit; real or complex).
    shapes_b : array_like, shape (n_dof, n_b)
        Second set on the same degrees of freedom (any unit).

    Returns
    -------
    numpy.ndarray, shape (n_a, n_b)
        MAC values in [0, 1] (-).

    Examples
    --------
    >>> import numpy as np
    >>> round(float(mac(np.array([1.0, 0.0]), np.array([1.0, 1.0]))[0, 0]), 3)
    0.5
    """
    a = _shapes(shapes_a, "shapes_a")
    b = _shapes(shapes_b, "shapes_b")
    if len(a) != len(b):
        raise ModelError(f"the shapes have {len(a)} and {len(b)} degrees of freedom",
                         "shapes_b")
    cross = np.abs(a.conj().T @ b) ** 2
    return cross / np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))


@dataclass(frozen=True)
class ModePair:
    """One reference mode and the mode of the other set that matches it best.

    Attributes
    ----------
    reference : int
        Index of the reference mode (0-based).
    other : int or None
        Index of the matched mode (0-based); None if no MAC reached the threshold.
    reference_frequency : float
        Its frequency (Hz).
    other_frequency : float
        The matched mode's frequency (Hz); NaN when unmatched.
    mac : float
        MAC of the pair (-); the best one found when unmatched.
    """

    reference: int
    other: int | None
    reference_frequency: float
    other_frequency: float
    mac: float

    @property
    def frequency_shift(self) -> float:
        """Frequency difference, other minus reference, relative to the reference (%)."""
        return 100.0 * (self.other_frequency - self.reference_frequency) / self.reference_frequency


@dataclass(frozen=True)
class ModeComparison:
    """MAC matrix and paired frequency table of two mode sets.

    Attributes
    ----------
    mac : numpy.ndarray, shape (n_reference, n_other)
        MAC of every reference mode against every mode of the other set (-).
    reference_frequencies : numpy.ndarray
        Frequencies of the reference set (Hz).
    other_frequencies : numpy.ndarray
        Frequencies of the other set (Hz).
    pairs : tuple of ModePair
        For each reference mode, the other set's mode of largest MAC.
    dof_labels : tuple of str
        Degrees of freedom compared (labels, or ``"0"``, ``"1"``, ... by row).
    labels : tuple of str
        Names of the two sets, e.g. ``("model", "test")``.
    min_mac : float
        MAC below which a mode is reported unpaired (-).
    """

    mac: np.ndarray
    reference_frequencies: np.ndarray
    other_frequencies: np.ndarray
    pairs: tuple
    dof_labels: tuple
    labels: tuple
    min_mac: float

    def table(self) -> str:
        """Paired frequency table: both frequencies, their difference and the MAC.

        Returns
        -------
        str
            Plain-text table, one row per reference mode.
        """
        ref, other = self.labels
        rows = [[p.reference + 1, f"{p.reference_frequency:.2f}",
                 "-" if p.other is None else p.other + 1,
                 "-" if p.other is None else f"{p.other_frequency:.2f}",
                 "-" if p.other is None else f"{p.frequency_shift:+.2f}", f"{p.mac:.3f}"]
                for p in self.pairs]
        return table([f"{ref} mode", f"{ref} Hz", f"{other} mode", f"{other} Hz",
                      "shift %", "MAC"], rows)

    def to_arrays(self) -> Arrays:
        """The comparison as labelled arrays (for studies, files and reports).

        Returns
        -------
        Arrays
            ``mac`` over ``reference_mode`` x ``other_mode`` (-); per reference mode
            ``reference_frequency``, ``other_frequency`` (Hz; NaN when unpaired),
            ``paired_index`` (-1 when unpaired), ``pair_mac`` (-), ``frequency_shift`` (%).
        """
        ref = ("reference_mode",)
        index = np.array([-1 if p.other is None else p.other for p in self.pairs])
        data = {"mac": (("reference_mode", "other_mode"), self.mac, "-"),
                "reference_frequency": (ref, self.reference_frequencies, "Hz"),
                "other_frequency": (ref, np.array([p.other_frequency for p in self.pairs]),
                                    "Hz"),
                "paired_index": (ref, index, "-"),
                "pair_mac": (ref, np.array([p.mac for p in self.pairs]), "-"),
                "frequency_shift": (ref, np.array([p.frequency_shift for p in self.pairs]),
                                    "%")}
        coords = {"reference_mode": ("reference_mode", np.arange(1, len(self.pairs) + 1), "-"),
                  "other_mode": ("other_mode", np.arange(1, self.mac.shape[1] + 1), "-")}
        return Arrays(data, coords, tuple(k for k in data if k != "mac"))

    def describe(self) -> str:
        """How the comparison was computed.

        Returns
        -------
        str
            Plain text, one item per line.
        """
        return "\n".join([
            f"MAC = |a^H b|^2 / ((a^H a)(b^H b)) on {len(self.dof_labels)} shared degrees "
            "of freedom",
            f"each {self.labels[0]} mode paired with the {self.labels[1]} mode of largest MAC;"
            f" unpaired below MAC {self.min_mac:g}",
            f"shift = ({self.labels[1]} - {self.labels[0]}) / {self.labels[0]} frequency"])

    def plot(self, ax: Axes | None = None) -> Figure:
        """MAC matrix as a colour map, annotated with the values and both frequencies.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_mac(self.mac, self.reference_frequencies, self.other_frequencies,
                        self.labels, ax=ax)


def _frequencies(modes: Any, key: str) -> np.ndarray:
    if not hasattr(modes, "frequencies") or not hasattr(modes, "shapes"):
        raise ModelError("must have 'frequencies' (Hz) and 'shapes' (n_dof, n_modes)", key)
    freq = np.asarray(modes.frequencies, dtype=float).ravel()
    if freq.size == 0 or not np.all(np.isfinite(freq)) or np.any(freq < 0):
        raise ModelError("frequencies must be finite and >= 0 (Hz)", f"{key}.frequencies")
    return freq


def _labelled(modes: Any, key: str) -> tuple[np.ndarray, list[str] | None]:
    shapes = _shapes(modes.shapes, f"{key}.shapes")
    if shapes.shape[1] != len(np.ravel(modes.frequencies)):
        raise ModelError(f"{shapes.shape[1]} shapes for {len(np.ravel(modes.frequencies))} "
                         "frequencies", f"{key}.shapes")
    dofs = getattr(modes, "dof_labels", None)
    if dofs is None:
        return shapes, None
    dofs = [str(d) for d in dofs]
    if len(dofs) != len(shapes) or len(set(dofs)) != len(dofs):
        raise ModelError(f"needs {len(shapes)} distinct labels, one per shape row",
                         f"{key}.dof_labels")
    return shapes, dofs


def _common(reference: Any, other: Any) -> tuple[np.ndarray, np.ndarray, tuple]:
    a, dofs_a = _labelled(reference, "reference")
    b, dofs_b = _labelled(other, "other")
    if dofs_a is None or dofs_b is None:
        if len(a) != len(b):
            raise ModelError(f"{len(a)} and {len(b)} shape rows and no 'dof_labels' to "
                             "match them by", "other.dof_labels")
        return a, b, tuple(dofs_a or dofs_b or [str(i) for i in range(len(a))])
    shared = [d for d in dofs_a if d in set(dofs_b)]
    if not shared:
        raise ModelError("no degree of freedom label is shared with the reference",
                         "other.dof_labels")
    rows_b = {d: i for i, d in enumerate(dofs_b)}
    index_a = [dofs_a.index(d) for d in shared]
    return a[index_a], b[[rows_b[d] for d in shared]], tuple(shared)


def compare_modes(reference: Any, other: Any, *, min_mac: float = 0.5,
                  labels: tuple[str, str] = ("reference", "other")) -> ModeComparison:
    """MAC matrix and paired frequency table of two mode sets.

    Parameters
    ----------
    reference : object
        Mode set with ``frequencies`` (Hz) and ``shapes`` (n_dof, n_modes), optionally
        ``dof_labels`` (row labels): the model, or the first of two models.
    other : object
        Mode set of the same form: the measurement, or the second model.
    min_mac : float, optional
        Pairs below this MAC are reported unpaired (-).
    labels : tuple of str, optional
        Names of the two sets in tables and figures.

    Returns
    -------
    ModeComparison
        The MAC matrix, for each reference mode the other mode of largest MAC, the
        frequencies and their relative shift.
    """
    min_mac = check_real(min_mac, "min_mac", unit="-", minimum=0.0, maximum=1.0)
    check_labels(labels)
    f_ref, f_other = _frequencies(reference, "reference"), _frequencies(other, "other")
    a, b, dofs = _common(reference, other)
    matrix = mac(a, b)
    pairs = []
    for i, row in enumerate(matrix):
        j = int(np.argmax(row))
        ok = row[j] >= min_mac
        pairs.append(ModePair(i, j if ok else None, float(f_ref[i]),
                              float(f_other[j]) if ok else float("nan"), float(row[j])))
    return ModeComparison(matrix, f_ref, f_other, tuple(pairs), dofs, labels, min_mac)
