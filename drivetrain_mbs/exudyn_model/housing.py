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
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ModelError
from .laws import BEARING_TO_MODEL

_CACHE: dict = {}


def load_housing(box, options):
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
    from housing_models import ReducedHousing
    from housing_models.catalog import resolve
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


def offset_transform(rotation: np.ndarray, offset) -> np.ndarray:
    """Six bore coordinates (housing frame, at the bore centre) -> a point's, model frame.

    Parameters
    ----------
    rotation : numpy.ndarray, shape (3, 3)
        v_model = rotation @ v_housing (-).
    offset : array_like, shape (3,)
        Point minus bore centre, housing frame (m).

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        T with (u_p, theta)_model = T (t, theta)_housing; u_p = t + theta x r.
    """
    r = np.asarray(offset, dtype=float)
    skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    rigid = np.block([[np.eye(3), -skew], [np.zeros((3, 3)), np.eye(3)]])
    r6 = np.kron(np.eye(2), rotation)
    return r6 @ rigid


def series_gearbox(box, housing, frame):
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
    from ..components.bearings.series_stiffness import SeriesStiffness
    bearings = []
    for b in box.bearings.values():
        bore = housing.bores[b.bore_name]
        point = box.shafts[b.shaft].point(b.position)
        t = offset_transform(frame.rotation, np.subtract(point, bore.position))
        c_model = t @ housing.bore_compliance(b.bore_name) @ t.T
        c5 = c_model[np.ix_(BEARING_TO_MODEL, BEARING_TO_MODEL)]
        bearings.append(dataclasses.replace(b, stiffness=SeriesStiffness(b.stiffness, c5)))
    return dataclasses.replace(box, bearings=bearings)


@dataclass
class HousingEntry:
    """The flexible housing in a built model.

    Attributes
    ----------
    housing : ReducedHousing
        The reduced housing.
    element : int
        Exudyn object (generic element or FFRF body).
    nodes : list of int
        Exudyn nodes whose coordinates are the housing's, in order.
    markers : dict
        Bearing name -> rigid marker its connector acts on.
    transform : numpy.ndarray
        T, Exudyn node coordinates = T @ housing coordinates.
    size : int
        Number of ODE2 coordinates of the housing nodes (-).
    skip : int
        Leading node coordinates that are not housing coordinates (the held FFRF
        frame) (-).
    massless : bool
        The static housing of the coupled series coupling (no mass: Exudyn's
        initial accelerations are then not computed, the run starts at rest).
    bearing_nodes : dict
        Bearing name -> its bore node (``"matrix"`` element only).
    damping_off : bool
        The housing's own damping is switched off (a time integration with
        ``DampingSpec(housing=False)``).
    """

    housing: object
    element: int
    nodes: list
    markers: dict = field(default_factory=dict)
    transform: np.ndarray | None = None
    size: int = 0
    skip: int = 0
    massless: bool = False
    bearing_nodes: dict = field(default_factory=dict)
    damping_off: bool = False

    def housing_coordinates(self, q_nodes: np.ndarray) -> np.ndarray:
        """Housing coordinates from the Exudyn node coordinates (any trailing shape).

        Parameters
        ----------
        q_nodes : numpy.ndarray, shape (size, ...)
            Node coordinates (m, rad, modal).

        Returns
        -------
        numpy.ndarray
            Housing coordinates q (bore motions in the housing frame, modal).
        """
        return np.linalg.solve(self.transform, np.asarray(q_nodes)[self.skip:])

    def set_damping(self, mbs, damping: np.ndarray) -> None:
        """Set the housing's damping matrix on its Exudyn item.

        Parameters
        ----------
        mbs : exudyn.MainSystem
            The system.
        damping : numpy.ndarray, shape (m, m)
            Damping on the housing coordinates (N s/m by coordinate).
        """
        import exudyn as exu
        if self.skip == 0:  # the constant-matrix element, on the node coordinates
            t_inv = np.linalg.inv(self.transform)
            mbs.SetObjectParameter(self.element, "dampingMatrix",
                                   exu.MatrixContainer(t_inv.T @ damping @ t_inv))
        else:
            mbs.SetObjectParameter(self.element, "dampingMatrixReduced",
                                   exu.MatrixContainer(damping))


def add_flexible_housing(mbs, ground, box, housing, frame, options) -> HousingEntry:
    """Add the reduced housing, grounded at its feet or on the gearbox's mounts, and one
    bearing marker per bore (mounted: see `housing_mounts`).

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system (shaft nodes already added, so the housing coordinates follow them).
    ground : _Ground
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
        from .housing_mounts import add_mounted_housing
        return add_mounted_housing(mbs, ground, housing, box.housing_mounts, frame, seats,
                                   options)
    if options.housing_element == "matrix":
        return _add_matrix_housing(mbs, housing, frame, seats)
    from .housing_ffrf import add_ffrf_housing
    return add_ffrf_housing(mbs, ground, housing, frame, seats, options.housing_points)


def _seats(box, housing, laws: bool = True) -> dict:
    """Bore name -> (bearing name or None, point in the housing frame) of each bore.

    ``laws=False`` (the FFRF body: its bearings act on super-element markers, not on
    bore nodes) refuses non-constant bearing laws."""
    from .bearing_state import is_native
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


def add_static_housing(mbs, box, housing, frame) -> HousingEntry:
    """The housing's static stiffness on massless bore nodes (coupled series coupling).

    The Craig-Bampton stiffness without its modes is the housing's exact static
    stiffness on the bore coordinates (the constraint modes carry the static
    response), with the coupling between bores; no mass, no damping.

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
    return _add_matrix_housing(mbs, housing.truncated(0), frame, _seats(box, housing),
                               massless=True)


def bore_nodes(mbs, housing, frame, seats) -> tuple[list, list, dict, dict]:
    """One rigid node per bore at its bearing's centre (model frame) and the bearing markers.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    housing : ReducedHousing
        The housing.
    frame : ModelFrame
        Model frame.
    seats : dict
        Bore name -> (bearing name or None, bearing centre in the housing frame (m)).

    Returns
    -------
    (list, list, dict, dict)
        Per bore the 6x6 `offset_transform` (node coordinates = T bore-centre motion),
        the nodes, bearing name -> marker, and bearing name -> node.
    """
    import exudyn.itemInterface as ii
    transforms, nodes, markers, bearing_nodes = [], [], {}, {}
    for bore_name, bore in housing.bores.items():
        bearing, point = seats[bore_name]
        transforms.append(offset_transform(frame.rotation, point - bore.position))
        node = mbs.AddNode(ii.NodeRigidBodyRxyz(
            referenceCoordinates=[float(c) for c in frame.to_model(point)] + [0.0, 0.0, 0.0]))
        nodes.append(node)
        if bearing is not None:
            markers[bearing] = mbs.AddMarker(ii.MarkerNodeRigid(nodeNumber=node))
            bearing_nodes[bearing] = node
    return transforms, nodes, markers, bearing_nodes


def modal_node(mbs, count: int) -> int:
    """A generic node for ``count`` modal coordinates, at rest.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    count : int
        Number of coordinates (-).

    Returns
    -------
    int
        The node.
    """
    import exudyn.itemInterface as ii
    return mbs.AddNode(ii.NodeGenericODE2(
        numberOfODE2Coordinates=count, referenceCoordinates=[0.0] * count,
        initialCoordinates=[0.0] * count, initialCoordinates_t=[0.0] * count))


def matrix_element(mbs, nodes, transform: np.ndarray, mass, stiffness, damping) -> int:
    """Constant-matrix element of (M, K, D) on housing coordinates z, nodes x = T z.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    nodes : list of int
        The element's nodes, whose coordinates are x.
    transform : numpy.ndarray
        T (-, m).
    mass, stiffness, damping : numpy.ndarray
        Matrices on z (kg, N/m, N s/m by coordinate).

    Returns
    -------
    int
        The `ObjectGenericODE2` carrying T^-T (M, K, D) T^-1.
    """
    import exudyn as exu
    import exudyn.itemInterface as ii
    t_inv = np.linalg.inv(transform)

    def moved(a):
        return exu.MatrixContainer(t_inv.T @ a @ t_inv)
    return mbs.AddObject(ii.ObjectGenericODE2(
        nodeNumbers=nodes, massMatrix=moved(mass), stiffnessMatrix=moved(stiffness),
        dampingMatrix=moved(damping)))


def _add_matrix_housing(mbs, housing, frame, seats, massless: bool = False) -> HousingEntry:
    m, n_modes = housing.n_coordinates, housing.n_modes
    blocks, nodes, markers, bearing_nodes = bore_nodes(mbs, housing, frame, seats)
    t = np.eye(m)
    for k, block in enumerate(blocks):
        t[6 * k:6 * k + 6, 6 * k:6 * k + 6] = block
    if n_modes:
        nodes.append(modal_node(mbs, n_modes))
    zero = np.zeros((m, m))
    element = matrix_element(mbs, nodes, t, zero if massless else housing.mass,
                             housing.stiffness, zero if massless else housing.damping_matrix())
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


def surface_normal(housing, point) -> np.ndarray:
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


def housing_coordinates(model, q: np.ndarray) -> np.ndarray:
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
