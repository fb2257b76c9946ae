"""Mode sets in and out: `ModeSet` (frequencies, damping, node geometry, shapes with DOF
labels), from a `ModalResult`, and UFF 15 (nodes) + 55 (modes) + 82 (trace lines)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..analyses.modal import ModalResult
from ..errors import ModelError
from drivetrain_base.atomic_files import atomic_write
from drivetrain_base.text_table import table
from .signals_io import csv_text, read_csv_table
from .uff_files import read_sets, write_sets

WRITER = "drivetrain_mbs"
"""ID line 5 of the datasets 55 this library writes (its ID line 2 is then the exact frequency)."""

AXES = ("x", "y", "z", "rx", "ry", "rz")
"""Direction names of UFF directions 1..6 (translations, then rotations)."""


@dataclass(frozen=True)
class ModeSet:
    """Modes at discrete nodes: a measured (EMA) or exported model mode set.

    Attributes
    ----------
    frequencies : numpy.ndarray
        Natural (or damped) frequency of each mode (Hz).
    shapes : numpy.ndarray
        Shapes, (n_dof, n_modes), real or complex, one row per entry of `dof_labels`
        (m for translations, rad for rotations, any common scale per mode).
    dof_labels : tuple of str
        ``"<node>:<axis>"`` of each row, axis in `AXES`, e.g. ``"12:z"``.
    nodes : numpy.ndarray
        Node numbers (int).
    coordinates : numpy.ndarray
        Node positions, (n_nodes, 3), housing frame (m).
    damping : numpy.ndarray or None
        Viscous damping ratio of each mode (-); None when not known (model modes).
    traces : tuple of tuple of int
        Node sequences drawn as lines (shafts, wire frames); may be empty.
    node_names : tuple of str
        A name per node (``"<shaft>@<mm>"`` for model stations), or empty; kept in
        memory only (dataset 15 has no names).
    """

    frequencies: np.ndarray
    shapes: np.ndarray
    dof_labels: tuple
    nodes: np.ndarray
    coordinates: np.ndarray
    damping: np.ndarray | None = None
    traces: tuple = ()
    node_names: tuple = ()

    def __post_init__(self):
        n_dof, n_modes = np.shape(self.shapes) if np.ndim(self.shapes) == 2 else (-1, -1)
        if n_modes != len(self.frequencies) or n_dof != len(self.dof_labels):
            raise ModelError(f"shapes {np.shape(self.shapes)} do not match "
                             f"{len(self.dof_labels)} DOF labels x {len(self.frequencies)} modes",
                             "shapes")
        if np.shape(self.coordinates) != (len(self.nodes), 3):
            raise ModelError(f"coordinates {np.shape(self.coordinates)} for "
                             f"{len(self.nodes)} nodes", "coordinates")
        if self.damping is not None and len(self.damping) != n_modes:
            raise ModelError(f"{len(self.damping)} damping ratios for {n_modes} modes", "damping")
        if self.node_names and len(self.node_names) != len(self.nodes):
            raise ModelError(f"{len(self.node_names)} names for {len(self.nodes)} nodes",
                             "node_names")

    @property
    def n_modes(self) -> int:
        """Number of modes (-)."""
        return len(self.frequencies)

    def table(self) -> str:
        """Mode number, frequency and damping ratio of every mode.

        Returns
        -------
        str
            Plain-text table.
        """
        zeta = ["-"] * self.n_modes if self.damping is None else [
            f"{z:.4f}" for z in self.damping]
        rows = [[str(j + 1), f"{f:.2f}", z]
                for j, (f, z) in enumerate(zip(self.frequencies, zeta))]
        return table(["mode", "frequency (Hz)", "damping ratio (-)"], rows)

    def select(self, dof_labels: Sequence[str]) -> np.ndarray:
        """Shape rows of some DOFs, in the order given (to pair with another set).

        Parameters
        ----------
        dof_labels : sequence of str
            DOF labels of this set.

        Returns
        -------
        numpy.ndarray, shape (len(dof_labels), n_modes)
            The rows.
        """
        index = {label: i for i, label in enumerate(self.dof_labels)}
        missing = [d for d in dof_labels if d not in index]
        if missing:
            raise ModelError(f"unknown DOFs {missing[:5]}", "dof_labels")
        return self.shapes[[index[d] for d in dof_labels]]


def mode_set_of(modal: ModalResult) -> ModeSet:
    """The modes of a `ModalResult` at the shaft stations, housing frame.

    Nodes are the shaft stations, numbered shaft after shaft from 1 and named
    ``"<shaft>@<mm>"``, at their reference positions; each has six DOFs
    (translations, rotations). Damping is None: a `ModalResult` carries
    frequencies, not damping ratios.

    Parameters
    ----------
    modal : ModalResult
        Model modes.

    Returns
    -------
    ModeSet
        The mode set, one trace line per shaft.
    """
    model = modal.linearization.model
    rows, points, traces, labels, names = [], [], [], [], []
    for entry in model.registry.shafts.values():
        trace = []
        for station in entry.stations:
            node = len(points) + 1
            names.append(f"{entry.name}@{station.position * 1e3:g}")
            i = model.coordinate_index(station)
            points.append(model.frame.to_housing(station.point))
            for block in (slice(i, i + 3), slice(i + 3, i + 6)):
                rows.append(model.frame.to_housing(modal.shapes[block].T).T)
            labels += [f"{node}:{a}" for a in AXES]
            trace.append(node)
        traces.append(tuple(trace))
    return ModeSet(np.asarray(modal.frequencies, dtype=float), np.vstack(rows), tuple(labels),
                   np.arange(1, len(points) + 1), np.array(points), None, tuple(traces),
                   tuple(names))


def write_modes_uff(path: str | Path, modes: ModeSet | ModalResult) -> None:
    """Write nodes (dataset 15), trace lines (82) and one dataset 55 per mode.

    Shapes that `real_shapes` turns real are written as normal modes (analysis type 2,
    six DOFs per node, viscous damping ratio; 0 when the set has none); truly complex
    ones (whirling modes of a spinning model) as complex modes (type 3, eigenvalue
    -zeta w + i w sqrt(1 - zeta^2)) with the three translations per node only (pyuff
    reads no complex rotations). Nodes with only some DOFs get zeros in the others.
    Values carry six significant digits (the format's E13.5).

    Parameters
    ----------
    path : str or Path
        Target file, replaced atomically.
    modes : ModeSet or ModalResult
        The modes.
    """
    modes = mode_set_of(modes) if isinstance(modes, ModalResult) else modes
    c = np.asarray(modes.coordinates, dtype=float)
    sets = [dict(type=15, node_nums=np.asarray(modes.nodes), def_cs=np.zeros(len(c), int),
                 disp_cs=np.zeros(len(c), int), color=np.ones(len(c), int),
                 x=c[:, 0], y=c[:, 1], z=c[:, 2])]
    sets += [dict(type=82, trace_num=k + 1, n_nodes=len(t), color=1, id=f"trace {k + 1}",
                  nodes=np.asarray(t)) for k, t in enumerate(modes.traces)]
    shapes = real_shapes(modes.shapes)
    complex_shapes = shapes is None
    shapes = modes.shapes if complex_shapes else shapes
    table = _node_table(modes, 3 if complex_shapes else 6)
    for j in range(modes.n_modes):
        sets.append(_mode_set(modes, shapes[:, j], table, j, complex_shapes))
    write_sets(path, sets, description="mode set: nodes, trace lines, modes")


def write_modes_csv(path: str | Path, modes: ModeSet | ModalResult) -> None:
    """Write a mode set as CSV with a unit header: one row per DOF, two columns per mode.

    Columns: ``node``, ``axis`` (1..6 for x, y, z, rx, ry, rz), the node's ``x``, ``y``,
    ``z`` (m, housing frame), then ``mode<k>.re`` and ``mode<k>.im`` (m or rad) of every
    mode. The frequencies (Hz) and damping ratios (-, empty when unknown) stand in two
    comment lines with 17 digits, so the file round-trips exactly.

    Parameters
    ----------
    path : str or Path
        Target file, replaced atomically.
    modes : ModeSet or ModalResult
        The modes.
    """
    modes = mode_set_of(modes) if isinstance(modes, ModalResult) else modes
    where = {int(n): i for i, n in enumerate(modes.nodes)}
    node_axis = [label.split(":") for label in modes.dof_labels]
    nodes = np.array([int(n) for n, _ in node_axis])
    rows = np.column_stack([nodes, [AXES.index(a) + 1 for _, a in node_axis],
                            np.asarray(modes.coordinates, float)[[where[n] for n in nodes]]])
    shapes = np.asarray(modes.shapes, dtype=complex)
    values = np.column_stack([rows] + [np.column_stack([shapes[:, j].real, shapes[:, j].imag])
                                       for j in range(modes.n_modes)])
    names = ["node", "axis", "x", "y", "z"] + [f"mode{j + 1}.{part}"
                                              for j in range(modes.n_modes)
                                              for part in ("re", "im")]
    units = ["-", "-", "m", "m", "m"] + ["m or rad"] * (2 * modes.n_modes)
    damping = "" if modes.damping is None else " ".join(f"{z:.17g}" for z in modes.damping)
    head = (f"# frequencies (Hz): {' '.join(f'{f:.17g}' for f in modes.frequencies)}\n"
            f"# damping ratios (-): {damping}\n")
    atomic_write(path, (head + csv_text(names, units, values)).encode())


def read_modes_csv(path: str | Path) -> ModeSet:
    """Read a mode set written by `write_modes_csv` (or laid out the same way).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    ModeSet
        The modes; nodes and coordinates from the DOF rows.
    """
    names, _, values = read_csv_table(path)
    comments = dict(line[1:].split(":", 1) for line in Path(path).read_text().splitlines()
                    if line.startswith("# ") and ":" in line)
    try:
        frequencies = np.array(comments[" frequencies (Hz)"].split(), dtype=float)
        damping_text = comments.get(" damping ratios (-)", "").split()
    except (KeyError, ValueError):
        raise ModelError("needs a '# frequencies (Hz): ...' comment line",
                         f"{path}:frequencies") from None
    if names[:5] != ["node", "axis", "x", "y", "z"] or len(names) != 5 + 2 * len(frequencies):
        raise ModelError(f"columns {names[:6]}... do not match {len(frequencies)} modes",
                         f"{path}:header")
    nodes, first = np.unique(values[:, 0].astype(int), return_index=True)
    labels = tuple(f"{int(n)}:{AXES[int(a) - 1]}" for n, a in values[:, :2])
    shapes = values[:, 5::2] + 1j * values[:, 6::2]
    shapes = shapes.real if not np.any(shapes.imag) else shapes
    return ModeSet(frequencies, shapes, labels, nodes, values[first, 2:5],
                   np.array(damping_text, dtype=float) if damping_text else None)


def real_shapes(shapes: np.ndarray, tolerance: float = 1e-6) -> np.ndarray | None:
    """Shapes turned real by one phase per mode, or None if some mode is truly complex.

    Each column is multiplied by the conjugate phase of its largest entry; the set is
    real when every imaginary remainder is below `tolerance` times the column's
    largest entry (damped modes of nearly proportional damping; not whirling modes).

    Parameters
    ----------
    shapes : numpy.ndarray, shape (n_dof, n_modes)
        Mode shapes.
    tolerance : float, optional
        Relative imaginary remainder accepted (-).

    Returns
    -------
    numpy.ndarray or None
        Real shapes, or None.
    """
    if not np.iscomplexobj(shapes):
        return np.asarray(shapes, dtype=float)
    peak = shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]
    turned = shapes * np.where(peak == 0, 1.0, np.conj(peak) / np.abs(peak))
    scale = np.abs(turned).max(axis=0)
    return turned.real if np.all(np.abs(turned.imag).max(axis=0) <= tolerance * scale) else None


def _node_table(modes: ModeSet, per_node: int) -> dict:
    """(node, axis index) -> row of the shapes, for the first `per_node` axes."""
    out = {}
    for row, label in enumerate(modes.dof_labels):
        node, axis = _parse_label(label)
        if axis < per_node:
            out[(node, axis)] = row
    return out


def _mode_set(modes: ModeSet, shape: np.ndarray, table: dict, j: int,
              complex_shapes: bool) -> dict:
    """Dataset 55 of mode j (complex: translations only, as pyuff reads 3 per node)."""
    zeta = 0.0 if modes.damping is None else float(modes.damping[j])
    f = float(modes.frequencies[j])
    per_node = 3 if complex_shapes else 6
    values = np.zeros((len(modes.nodes), per_node), dtype=shape.dtype)
    index = {n: k for k, n in enumerate(np.asarray(modes.nodes).tolist())}
    for (node, axis), row in table.items():
        values[index[node], axis] = shape[row]
    out = dict(type=55, id1=f"mode {j + 1}", id2=f"{f!r} Hz",
               id3="damping not known" if modes.damping is None else "viscous damping ratio",
               id4="housing frame, m and rad", id5=WRITER, model_type=1,
               analysis_type=3 if complex_shapes else 2, data_ch=2, spec_data_type=8,
               load_case=1, mode_n=j + 1, node_nums=np.asarray(modes.nodes),
               **{f"r{k + 1}": values[:, k] for k in range(per_node)})
    if complex_shapes:
        w = 2 * math.pi * f
        out.update(eig=complex(-zeta * w, w * math.sqrt(max(1 - zeta * zeta, 0.0))),
                   modal_a=0j, modal_b=0j)
    else:
        out.update(freq=f, modal_m=0.0, modal_damp_vis=zeta, modal_damp_his=0.0)
    return out


def read_modes_uff(path: str | Path) -> ModeSet:
    """Read a measured or exported mode set: nodes (15), modes (55), trace lines (82).

    Parameters
    ----------
    path : str or Path
        The file; datasets 55 of analysis type 2 (normal modes) or 3 (complex modes).

    Returns
    -------
    ModeSet
        The modes, every DOF the datasets 55 carry (3 or 6 per node), frequencies
        ascending as in the file; damping None when every ratio is 0 in a normal-mode file.
    """
    sets = read_sets(path)
    nodes = [s for s in sets if s.get("type") == 15]
    shapes = [s for s in sets if s.get("type") == 55 and s.get("analysis_type") in (2, 3)]
    if not nodes:
        raise ModelError("no node dataset (15)", f"{path}:dataset 15")
    if not shapes:
        raise ModelError("no mode dataset (55, analysis type 2 or 3)", f"{path}:dataset 55")
    numbers = np.concatenate([np.asarray(s["node_nums"], dtype=int) for s in nodes])
    coordinates = np.vstack([np.column_stack([s["x"], s["y"], s["z"]]) for s in nodes])
    freqs, damping, columns, labels = _modes_of(shapes, set(numbers.tolist()), path)
    traces = tuple(tuple(int(n) for n in s["nodes"]) for s in sets if s.get("type") == 82)
    damping = None if np.all(damping == 0.0) else damping
    return ModeSet(freqs, np.column_stack(columns), tuple(labels), numbers, coordinates,
                   damping, traces)


def _modes_of(shapes: list[dict], known: set, path) -> tuple:
    """Frequencies, damping ratios, shape columns and DOF labels of datasets 55."""
    freqs, damping, columns, labels = [], [], [], None
    for s in shapes:
        f, zeta = _frequency(s)
        nodes = np.asarray(s["node_nums"], dtype=int)
        unknown = sorted(set(nodes.tolist()) - known)
        if unknown:
            raise ModelError(f"nodes {unknown[:5]} are not in dataset 15",
                             f"{path}:datasets[{s['index']}].node_nums")
        per_node = int(s.get("n_data_per_node", 3))
        rows = np.column_stack([s[f"r{i + 1}"] for i in range(per_node)])
        these = [f"{n}:{AXES[i]}" for n in nodes for i in range(per_node)]
        if labels is not None and these != labels:
            raise ModelError("modes are given at different nodes",
                             f"{path}:datasets[{s['index']}].node_nums")
        labels = these
        freqs.append(f), damping.append(zeta), columns.append(rows.reshape(-1))
    return np.array(freqs), np.array(damping), columns, labels


def _frequency(dataset: dict) -> tuple[float, float]:
    """Frequency (Hz) and viscous damping ratio of a dataset 55; the frequency exact
    from ID line 2 when the library wrote it there (the record has six digits)."""
    if dataset["analysis_type"] == 2:
        f, zeta = float(dataset["freq"]), float(dataset.get("modal_damp_vis", 0.0))
    else:
        s = complex(dataset["eig"])
        f, zeta = abs(s.imag) / (2 * math.pi), (-s.real / abs(s) if abs(s) > 0 else 0.0)
    words = str(dataset.get("id2", "")).split()
    if len(words) == 2 and words[1] == "Hz" and str(dataset.get("id5", "")).strip() == WRITER:
        f = float(words[0])
    return f, zeta


def _parse_label(label: str) -> tuple[int, int]:
    """``"12:z"`` -> (12, 2)."""
    node, _, axis = str(label).partition(":")
    if axis not in AXES or not node.lstrip("-").isdigit():
        raise ModelError(f"DOF label {label!r} is not '<node>:<axis>' with axis in {AXES}",
                         "dof_labels")
    return int(node), AXES.index(axis)
