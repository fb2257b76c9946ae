"""Matrices of a built model for the linear analyses (mixed into `BuiltModel`)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..components.bearings.bearing_damping import BearingDamping
from ..errors import ModelError
from .bearing_state import bearing_displacement, is_native, tangent_6x6
from .kinematics import mesh_coefficients, shaft_transform
from .laws import BEARING_TO_MODEL, bearing_damping_6x6, bearing_stiffness_6x6
from .series_damping import series_damping


class ModelMatrices:
    """Mesh rows, gyroscopic, shaft, bearing stiffness and damping matrices of a model.

    A mixin of `BuiltModel`: it uses the model's registry, coordinates
    (`coordinate_index`, `station_indices`, `n_coordinates`), `static_solution` and
    its shaft-stiffness cache.
    """

    def mesh_vector(self, name: str) -> np.ndarray:
        """Row vector c with mesh compression delta = c . q (linearized flank kinematics).

        Parameters
        ----------
        name : str
            Mesh name.

        Returns
        -------
        numpy.ndarray, shape (n_coordinates,)
            The vector (- and m/rad); see `mesh_coefficients`.
        """
        mesh = self.registry.meshes[name]
        sa, sb = (self.registry.gears[g].station for g in mesh.gears)
        local = mesh_coefficients(mesh.contact, mesh.line_of_action, sa.point, sb.point)
        c = np.zeros(self.n_coordinates)
        for station, part in ((sa, local[:6]), (sb, local[6:])):
            i = self.coordinate_index(station)
            c[i:i + 6] += part
        return c

    def bearing_stiffness(self, name: str, load: ArrayLike,
                          speed: float) -> tuple[np.ndarray, np.ndarray]:
        """A bearing's tangent stiffness placed in full coordinates.

        Constant laws ignore the load; other laws are differentiated at the
        static displacement of the bearing (the state the load came from),
        which fixes every direction, tilt included.

        Parameters
        ----------
        name : str
            Bearing name.
        load : array_like, shape (6,)
            Load on the bearing in model coordinates (N, N m), as in
            `StaticSolution.bearing_loads` (used when no static state exists).
        speed : float
            Shaft speed (rad/s).

        Returns
        -------
        tuple of numpy.ndarray
            (indices (6,), 6x6 stiffness) of the bearing's station coordinates.
        """
        part = self.registry.bearings[name]
        law = self.box.bearings[name].stiffness
        static = self.static_solution
        if not is_native(law) and static is not None:
            k = tangent_6x6(law, bearing_displacement(self, name, static.coordinates), speed)
        else:
            law_load = np.asarray(load)[list(BEARING_TO_MODEL)]
            k = bearing_stiffness_6x6(law, law_load, speed)
        return np.arange(6) + self.coordinate_index(part.station), k

    def shaft_stiffness(self, group: str) -> np.ndarray:
        """Stiffness of all shaft elements for one kind of deformation, full coordinates.

        Parameters
        ----------
        group : {"bending", "torsion", "axial"}
            Deformation kind (the element matrices decouple them).

        Returns
        -------
        numpy.ndarray, shape (n_coordinates, n_coordinates)
            Stiffness (N/m, N m/rad) of that kind, for Kelvin-Voigt damping.
        """
        cache = self._shaft_stiffness
        if group in cache:
            return cache[group]
        offsets = {"axial": (0,), "torsion": (3,), "bending": (1, 2, 4, 5)}[group]
        out = np.zeros((self.n_coordinates, self.n_coordinates))
        for entry in self.registry.shafts.values():
            n = len(entry.stations)
            t = shaft_transform(n, entry.direction)
            mask = np.zeros(6 * n, dtype=bool)
            for o in offsets:
                mask[o::6] = True
            k = t.T @ (entry.fe.stiffness * np.outer(mask, mask)) @ t
            idx = self.station_indices(entry.stations)
            out[np.ix_(idx, idx)] += k
        cache[group] = out
        return out

    def bearing_damping(self, name: str, damping: BearingDamping | None,
                        housing: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """A viscous bearing damping placed in full coordinates.

        With the per-bore series coupling the bearing's damper acts in series with
        its bore's spring and damper (`series_damping`): the comprehensive damping
        of the connector, at the bearing's tangent at the static state.

        Parameters
        ----------
        name : str
            Bearing name.
        damping : BearingDamping or None
            Translational (x, y radial, z axial) and rotational components; None for
            no bearing damper (the per-bore series keeps the bore's damper).
        housing : bool, optional
            Include the housing's own damping in the per-bore series
            (`DampingSpec.housing`); the bearing damper stays in series with the
            bore's spring either way.

        Returns
        -------
        tuple of numpy.ndarray
            (indices (6,), 6x6 damping in model coordinates) (N s/m, N m s/rad).
        """
        part = self.registry.bearings[name]
        d = np.zeros((6, 6)) if damping is None else bearing_damping_6x6(damping)
        c_d = part.extra.get("bore_damping_compliance")
        if c_d is not None:
            idx = list(BEARING_TO_MODEL)
            d[np.ix_(idx, idx)] = self._series_damping(name, d[np.ix_(idx, idx)],
                                                       c_d if housing else 0.0 * c_d)
        return np.arange(6) + self.coordinate_index(part.station), d

    def _series_damping(self, name: str, d5: np.ndarray, c_d: np.ndarray) -> np.ndarray:
        """Per-bore series damping at the bearing law's tangent in the static state."""
        law = self.box.bearings[name].stiffness          # SeriesStiffness
        static, speed = self.static_solution, self.registry.bearings[name].extra["speed"]
        u5 = (np.zeros(5) if static is None
              else bearing_displacement(self, name, static.coordinates))
        k_b = law.law.stiffness_matrix(law.deformation(u5, speed), speed)
        return series_damping(k_b, law.compliance, d5, c_d)

    def bearing_selector(self, name: str) -> np.ndarray:
        """Rows giving a bearing's journal motion relative to its seat: station minus bore.

        Parameters
        ----------
        name : str
            Bearing name.

        Returns
        -------
        numpy.ndarray, shape (6, n_coordinates)
            u_rel = S q in model coordinates (-); the station alone on a rigid housing.
        """
        s = np.zeros((6, self.n_coordinates))
        i = self.coordinate_index(self.registry.bearings[name].station)
        s[:, i:i + 6] = np.eye(6)
        node = self.bore_node(name)
        if node is not None:
            j = int(self.mbs.GetNodeODE2Index(node))
            s[:, j:j + 6] -= np.eye(6)
        return s

    def place_bearing_block(self, name: str, block: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """A bearing's 6x6 stiffness or damping placed on its coordinates.

        Parameters
        ----------
        name : str
            Bearing name.
        block : numpy.ndarray, shape (6, 6)
            Stiffness or damping on the relative motion (N/m, N s/m, ...).

        Returns
        -------
        tuple of numpy.ndarray
            (indices, matrix): the station's 6 coordinates and the block on a rigid
            housing; station and bore node (12) and [[B, -B], [-B, B]] on a flexible one.
        """
        i = np.arange(6) + self.coordinate_index(self.registry.bearings[name].station)
        node = self.bore_node(name)
        if node is None:
            return i, block
        j = np.arange(6) + int(self.mbs.GetNodeODE2Index(node))
        return np.concatenate([i, j]), np.block([[block, -block], [-block, block]])

    def housing_selector(self) -> np.ndarray:
        """Rows giving the flexible housing's own coordinates from the model's.

        Returns
        -------
        numpy.ndarray, shape (housing.n_coordinates, n_coordinates)
            H with q_housing = H q (bore-centre motions in the housing frame, modal).
        """
        entry = self.registry.housing
        if entry is None:
            raise ModelError("the model has no flexible housing", "options.housing")
        start = 6 * len(self.registry.stations()) + entry.skip
        h = np.zeros((entry.housing.n_coordinates, self.n_coordinates))
        h[:, start:start + len(entry.transform)] = np.linalg.inv(entry.transform)
        return h

    def bore_node(self, bearing: str) -> int | None:
        """The bore node a bearing's connector acts on (flexible or series housing).

        Parameters
        ----------
        bearing : str
            Bearing name.

        Returns
        -------
        int or None
            Exudyn node of the bore; None on a rigid housing or the FFRF body.
        """
        entry = self.registry.housing
        return None if entry is None else entry.bearing_nodes.get(bearing)

    def gyroscopic(self, input_speed: float | None = None) -> np.ndarray:
        """Gyroscopic matrix G, M q'' + (D + G) q' + K q = f.

        Shaft elements contribute their consistent gyroscopic matrices, gears
        and disks J_p Omega on the tilts of their station.

        Parameters
        ----------
        input_speed : float, optional
            Input speed (rad/s); default the operating point's. Every shaft
            turns at its speed ratio times it.

        Returns
        -------
        numpy.ndarray, shape (n_coordinates, n_coordinates)
            Skew-symmetric G (N m s/rad).
        """
        g = np.zeros((self.n_coordinates, self.n_coordinates))
        speed_in = self.operating.input_speed if input_speed is None else input_speed
        speeds = {s: speed_in * r for s, r in self.box.topology.speed_ratio.items()}
        for name, entry in self.registry.shafts.items():
            # G per unit spin about the shaft's own axis, turned into model coordinates
            t = shaft_transform(len(entry.stations), entry.direction)
            local = t.T @ entry.fe.gyroscopic @ t * speeds[name]
            idx = self.station_indices(entry.stations)
            g[np.ix_(idx, idx)] += local
        for part in list(self.registry.gears.values()) + list(self.registry.disks.values()):
            spin = speeds[part.station.shaft] * self.registry.shafts[part.station.shaft].direction
            i = self.coordinate_index(part.station)
            jw = part.extra["polar_inertia"] * spin
            g[i + 4, i + 5] += jw
            g[i + 5, i + 4] -= jw
        return g
