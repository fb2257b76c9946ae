"""Housing couplings of the Exudyn model: series bore compliance, flexible reduced housing.

``series``: the housing's static stiffness without inertia. With
``housing_series="coupled"`` (default) the Craig-Bampton stiffness without its
modes on massless bore nodes (`add_static_housing`; coupling between bores
included, any bearing law between journal and bore node); with ``housing_series="per_bore"`` every
bearing law is replaced by the law in series with the static compliance of its
bore (`SeriesStiffness`), moved from the bore centre to the bearing centre and
into the model frame, so each bearing sees its own bore only.

``flexible``: the `ReducedHousing` (Craig-Bampton, feet fixed) joins the model.
Its coordinates are six per bore (the bore centre's motion) and the modal
coordinates, with M q'' + D q' + K q = sum R_b^T f_b. Two Exudyn items:

- ``"matrix"`` (default): one rigid node per bore, placed at its bearing's
  centre in the model frame (q_node = T q_bore with the rigid offset and the
  frame rotation), one generic node for the modes, and one constant-matrix
  `ObjectGenericODE2` carrying T^-T (M, K, D) T^-1. Bearings connect the
  station node to the bore node directly.
- ``"ffrf"``: Exudyn's `ObjectFFRFreducedOrder` with its frame node held by
  coordinate constraints. Exudyn 1.13 drops the reduced matrices as well when
  ``computeFFRFterms=False`` (only user functions remain: measured, the static
  solve is singular), so the FFRF terms stay on with zero inertia-coupling
  matrices, which is exact for a frame at rest. Bearings act on a
  `MarkerSuperElementRigid` over virtual bore points (`BuildOptions.
  housing_points`). Same equations as ``"matrix"``, about 23 times its cost per
  step with 6-point markers (benchmarks/housing_transient.py).

A gearbox with `housing_mounts` puts the feet on elastic mounts instead
(`housing_mounts.add_mounted_housing`, a floating frame).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import exudyn as exu
import exudyn.itemInterface as ii
import numpy as np
from housing_models.catalog import resolve
from housing_models.reduced import ReducedHousing
from numpy.typing import ArrayLike

from ..components.bearings.series_stiffness import SeriesStiffness
from ..errors import ModelError
from ..gearbox import Gearbox
from .bearing_state import is_native
from .frame import ModelFrame
from .ground import Ground
from .housing_ffrf import add_ffrf_housing
from .housing_items import (HousingEntry, bore_nodes, mass_decoupled, matrix_element, modal_node,
                            offset_transform)
from .housing_mounts import add_mounted_housing
from .laws import BEARING_TO_MODEL
from .options import BuildOptions
from .series_damping import bore_damping_compliance

_CACHE: dict = {}


def load_housing(box: Gearbox, options: BuildOptions) -> ReducedHousing:
    """The gearbox's reduced housing, truncated to the options' mode count.

    Parameters
    ----------
    box : Gearbox
        Gearbox with a ``housing_model``.
    options : BuildOptions
        Build options (``housing_modes``).

    Returns
    -------
    ReducedHousing
        The housing (files are read once per path, modification time, size and inode).
    """
    if box.housing_model is None:
        raise ModelError("the series and flexible couplings need a housing_model "
                         "(a catalog name or a housing file)", "housing_model")
    path = Path(resolve(box.housing_model))
    st = path.stat()  # a file replaced (atomically: a new inode) within one mtime tick differs
    key = (str(path.resolve()), st.st_mtime_ns, st.st_size, st.st_ino)
    if key not in _CACHE:
        _CACHE.clear()
        _CACHE[key] = ReducedHousing.load(path)
    housing = _CACHE[key]
    if options.housing_modes is not None and options.housing_modes != housing.n_modes:
        if options.housing_modes > housing.n_modes:
            raise ModelError(f"the housing has {housing.n_modes} modes, asked for "
                             f"{options.housing_modes}", "options.housing_modes")
        housing = housing.truncated(options.housing_modes)
    return housing


def series_gearbox(box: Gearbox, housing: ReducedHousing, frame: ModelFrame) -> Gearbox:
    """The gearbox with every bearing law in series with its bore's static compliance.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    housing : ReducedHousing
        Its reduced housing.
    frame : ModelFrame
        The model frame.

    Returns
    -------
    Gearbox
        Same gearbox, bearings with `SeriesStiffness` laws.
    """
    bearings = [dataclasses.replace(b, stiffness=SeriesStiffness(
        b.stiffness, bearing_compliance(box, housing, frame, b.name)))
        for b in box.bearings.values()]
    return dataclasses.replace(box, bearings=bearings)


def bearing_compliance(box: Gearbox, housing: ReducedHousing, frame: ModelFrame,
                       name: str) -> np.ndarray:
    """Static compliance of a bearing's own bore at the bearing centre, in its law frame.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    housing : ReducedHousing
        Its reduced housing.
    frame : ModelFrame
        The model frame.
    name : str
        Bearing name.

    Returns
    -------
    numpy.ndarray, shape (5, 5)
        Compliance on (x, y radial, z axial, tilt x, tilt y) (m/N, m/(N m), rad/N,
        rad/(N m)); the other bores unloaded.
    """
    b = box.bearings[name]
    return _at_bearing(box, housing, frame, b, housing.bore_compliance(b.bore_name))


def series_damping_compliances(box: Gearbox, housing: ReducedHousing,
                               frame: ModelFrame) -> dict:
    """Per bearing its bore's damping compliance C_D in the bearing frame (per-bore series).

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    housing : ReducedHousing
        Its reduced housing.
    frame : ModelFrame
        The model frame.

    Returns
    -------
    dict
        Bearing name -> (5, 5) C_D (`series_damping.bore_damping_compliance`), moved
        to the bearing centre and into the law frame like the bore compliance.
    """
    return {b.name: _at_bearing(box, housing, frame, b,
                                bore_damping_compliance(housing, b.bore_name))
            for b in box.bearings.values()}


def _at_bearing(box, housing, frame, bearing, matrix6) -> np.ndarray:
    """A bore-centre 6x6 compliance (housing frame) at the bearing centre, law frame (5x5)."""
    bore = housing.bores[bearing.bore_name]
    point = box.shafts[bearing.shaft].point(bearing.position)
    t = offset_transform(frame.rotation, np.subtract(point, bore.position))
    return (t @ matrix6 @ t.T)[np.ix_(BEARING_TO_MODEL, BEARING_TO_MODEL)]


def add_flexible_housing(mbs: exu.MainSystem, ground: Ground, box: Gearbox,
                         housing: ReducedHousing, frame: ModelFrame,
                         options: BuildOptions) -> HousingEntry:
    """Add the reduced housing, grounded at its feet or on the gearbox's mounts, and one
    bearing marker per bore (mounted: see `housing_mounts`).

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system (shaft nodes already added, so the housing coordinates follow them).
    ground : Ground
        Ground body and markers.
    box : Gearbox
        The gearbox.
    housing : ReducedHousing
        The housing.
    frame : ModelFrame
        Model frame.
    options : BuildOptions
        ``housing_element``, ``housing_points``.

    Returns
    -------
    HousingEntry
        Items, markers and the coordinate transform.
    """
    seats = _seats(box, housing, laws=options.housing_element == "matrix")
    if box.housing_mounts is not None:  # feet on elastic mounts: a floating housing
        return add_mounted_housing(mbs, ground, housing, box.housing_mounts, frame, seats,
                                   options)
    if options.housing_element == "matrix":
        return _add_matrix_housing(mbs, housing, frame, seats)
    return add_ffrf_housing(mbs, ground, housing, frame, seats, options.housing_points)


def _seats(box, housing, laws: bool = True) -> dict:
    """Bore name -> (bearing name or None, point in the housing frame) of each bore.

    ``laws=False`` (the FFRF body: its bearings act on super-element markers, not on
    bore nodes) refuses non-constant bearing laws."""
    seats = {name: (None, np.asarray(b.position, dtype=float)) for name, b in housing.bores.items()}
    for b in box.bearings.values():
        if not laws and not is_native(b.stiffness):
            raise ModelError("the FFRF housing element takes constant bearing stiffness "
                             "(ConstantStiffness); with load-dependent bearing laws use "
                             "housing_element='matrix' (the default)",
                             f"bearings.{b.name}.stiffness")
        if seats[b.bore_name][0] is not None:
            raise ModelError(f"bore {b.bore_name!r} already carries bearing "
                             f"{seats[b.bore_name][0]!r}", f"bearings.{b.name}.bore")
        seats[b.bore_name] = (b.name, np.asarray(box.shafts[b.shaft].point(b.position)))
    return seats


def add_static_housing(mbs: exu.MainSystem, box: Gearbox, housing: ReducedHousing,
                       frame: ModelFrame) -> HousingEntry:
    """The housing's static stiffness and damping on massless bore nodes (coupled series).

    The Craig-Bampton stiffness without its modes is the housing's exact static
    stiffness on the bore coordinates (the constraint modes carry the static
    response), with the coupling between bores; no mass. Its damping is the
    full housing's on the bore coordinates (`static_damping`), so that each
    bearing's spring-damper acts in series with the housing's spring and
    damper through the bore node (comprehensive damping).

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    box : Gearbox
        The gearbox.
    housing : ReducedHousing
        The housing.
    frame : ModelFrame
        Model frame.

    Returns
    -------
    HousingEntry
        Items, bearing markers, transform; ``massless`` set.
    """
    damping = static_damping(housing)
    entry = _add_matrix_housing(mbs, housing.truncated(0), frame, _seats(box, housing),
                                massless=True, damping=damping)
    entry.own_damping = damping
    return entry


def static_damping(housing: ReducedHousing) -> np.ndarray:
    """The housing's damping seen by static bore motions: its bore-coordinate block.

    The flexible housing's dynamic stiffness on the bore coordinates b is the
    Schur complement of Z(w) = K + i w D - w^2 M over the modal coordinates q.
    Craig-Bampton constraint modes are static modes, K_bq = 0, so Z_bq = O(w) and

        Z_b(w) = K_bb + i w D_bb + O(w^2)

    (the O(w^2) terms: the inertia the static housing leaves out, and damping
    terms smaller by (f / f_1)^2 or of second order in D). D_bb is therefore the
    static housing's damping exact to first order in the frequency, as K_bb is its
    stiffness; Rayleigh damping beta K gives beta K_bb, a modal ratio the
    static-mode projection of the modal damping.

    Parameters
    ----------
    housing : ReducedHousing
        The housing with its modes (its `damping` model on the full matrices).

    Returns
    -------
    numpy.ndarray, shape (6 n_bores, 6 n_bores)
        D_bb (N s/m, N s, N m s/rad by coordinate).
    """
    m = 6 * len(housing.bores)
    return housing.damping_matrix()[:m, :m]


def _add_matrix_housing(mbs, housing, frame, seats, massless: bool = False,
                        damping: np.ndarray | None = None) -> HousingEntry:
    m, n_modes = housing.n_coordinates, housing.n_modes
    blocks, nodes, markers, bearing_nodes = bore_nodes(mbs, housing, frame, seats)
    t = np.eye(m)
    for k, block in enumerate(blocks):
        t[6 * k:6 * k + 6, 6 * k:6 * k + 6] = block
    if n_modes:
        nodes.append(modal_node(mbs, n_modes))
    zero = np.zeros((m, m))
    if not massless:
        t = mass_decoupled(t, housing.mass, n_modes)
    damping = housing.damping_matrix() if damping is None else damping
    element = matrix_element(mbs, nodes, t, zero if massless else housing.mass,
                             housing.stiffness, damping)
    return HousingEntry(housing, element, nodes, markers, t, m, massless=massless,
                        bearing_nodes=bearing_nodes)


def point_accelerations(entry: HousingEntry, q_tt: np.ndarray) -> dict:
    """Accelerations of the housing's measuring points from its node accelerations.

    Parameters
    ----------
    entry : HousingEntry
        The coupled housing.
    q_tt : numpy.ndarray, shape (n, size)
        Exudyn node coordinate accelerations over time.

    Returns
    -------
    dict
        Measuring point name -> (n, 3) acceleration in the housing frame (m/s^2).
    """
    q = entry.housing_coordinates(q_tt.T)
    return {name: (p.rows @ q).T for name, p in entry.housing.measuring_points.items()}


def surface_normal(housing: ReducedHousing, point: ArrayLike) -> np.ndarray:
    """Outward normal of the surface patch nearest to a point (housing frame).

    Parameters
    ----------
    housing : ReducedHousing
        The housing.
    point : array_like, shape (3,)
        Point on the surface (m).

    Returns
    -------
    numpy.ndarray, shape (3,)
        Unit normal (-).
    """
    patches = housing.patches
    i = int(np.argmin(np.linalg.norm(patches.centroids - np.asarray(point), axis=1)))
    n = np.asarray(patches.normals[i], dtype=float)
    return n / np.linalg.norm(n)


def housing_coordinates(model: BuiltModel, q: np.ndarray) -> np.ndarray:
    """The flexible housing's own coordinates in a model coordinate vector.

    Parameters
    ----------
    model : BuiltModel
        A model with a flexible housing.
    q : numpy.ndarray
        ODE2 coordinates of the model (m, rad, modal).

    Returns
    -------
    numpy.ndarray, shape (housing.n_coordinates,)
        Bore-centre motions (housing frame, m and rad) and modal coordinates.
    """
    entry = model.registry.housing
    if entry is None:
        raise ModelError("the model has no flexible housing", "options.housing")
    start = 6 * len(model.registry.stations())
    return entry.housing_coordinates(np.asarray(q)[start:start + entry.size])


def add_bearing_masses(mbs: exu.MainSystem, box: Gearbox, entry: HousingEntry | None) -> None:
    """The bearings' mass points (`Bearing.outer_mass`) on their bore nodes.

    Each is a constant mass matrix diag(m, m, m, 0, 0, 0) on the bore node at the
    bearing centre (translations of the model frame); the node moves with the
    flexible housing or, in the coupled series coupling, between the bearing and
    the static housing. A rigid housing holds the bore: the mass has no effect.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    box : Gearbox
        The gearbox (per-bore series: raises for a mass, there is no bore node).
    entry : HousingEntry or None
        The housing's entry (None: rigid housing or per-bore series).
    """
    for b in box.bearings.values():
        if not b.outer_mass:
            continue
        if isinstance(b.stiffness, SeriesStiffness):
            raise ModelError("a bearing mass point needs a bore node: the per-bore series "
                             "coupling has none (use housing_series='coupled' or the "
                             "flexible housing)", f"bearings.{b.name}.outer_mass")
        if entry is None:
            continue
        node = entry.bearing_nodes.get(b.name)
        if node is None:
            raise ModelError("the FFRF housing element has no bore nodes for mass points: "
                             "use housing_element='matrix'", f"bearings.{b.name}.outer_mass")
        m = float(b.outer_mass)
        mbs.AddObject(ii.ObjectGenericODE2(
            nodeNumbers=[node], massMatrix=exu.MatrixContainer(np.diag([m, m, m, 0.0, 0.0, 0.0])),
            stiffnessMatrix=exu.MatrixContainer(np.zeros((6, 6))),
            dampingMatrix=exu.MatrixContainer(np.zeros((6, 6)))))
