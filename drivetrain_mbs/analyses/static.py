"""Static load analysis: equilibrium under the operating torque."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.namemap import NameMap
from ..exudyn_model import build
from ..exudyn_model.housing_mounts import mount_loads
from ..exudyn_model.laws import BEARING_TO_MODEL
from ..exudyn_model.mesh_alignment import deflection_misalignment
from ..plotting import plot_deflections
from ..results import AXES, DOFS, Arrays, Tabulated, name_labels
from .argument_checks import check_box, check_optional_operating

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..components.excitation import OperatingPoint
    from ..components.gearing.misalignment import Misalignment
    from ..exudyn_model import BuildOptions
    from ..exudyn_model.model import BuiltModel, StaticSolution
    from ..gearbox import Gearbox


@dataclass(frozen=True)
class BearingLoad:
    """Load a shaft puts on one bearing, at the static state.

    Attributes
    ----------
    force : numpy.ndarray
        Force on the bearing in the housing frame (N).
    moment : numpy.ndarray
        Moment on the bearing in the housing frame (N m).
    radial : float
        Radial force magnitude (N).
    axial : float
        Axial force, positive along the shaft axis (N).
    tilting : float
        Tilting moment magnitude (N m).
    stiffness : numpy.ndarray
        Tangent 5x5 stiffness of the bearing law at this load and the shaft
        speed, bearing frame (N/m, N m/rad).
    """

    force: np.ndarray
    moment: np.ndarray
    radial: float
    axial: float
    tilting: float
    stiffness: np.ndarray


@dataclass(frozen=True)
class GearState:
    """Static displacement of a gear centre.

    Attributes
    ----------
    displacement : numpy.ndarray
        Translation of the gear centre, housing frame (m).
    tilt : numpy.ndarray
        Rotation vector of the gear without the spin component, housing frame (rad).
    """

    displacement: np.ndarray
    tilt: np.ndarray


@dataclass(frozen=True)
class MeshLoad:
    """Static load and alignment of one mesh.

    Attributes
    ----------
    force : float
        Normal force along the line of action (N).
    nominal_force : float
        Rigid-body value T_A / (r_bA cos(beta_b)) from the operating state (N).
    stiffness : float
        Mesh stiffness used (N/m).
    deflection : float
        Mesh compression along the line of action (m).
    misalignment : float
        Unsigned deflection misalignment of the mesh (m): the relative tilt of the
        gears about the normal of the plane of action times the common face width,
        the separation in the transverse plane (ISO 6336-1 f_sh; the name predates
        the signed `alignment`, equal to ``abs(alignment.in_plane) / cos(beta_b)``).
    alignment : Misalignment or None
        Signed f_sh along the normal line of action and f_beta_y across the plane
        of action (`drivetrain_mbs.exudyn_model.mesh_alignment`), in the sign
        convention of the contact grid, the one `transmission_error(...,
        misalignment=)` takes (m); `dm.mesh_alignment` iterates it with the contact.
    """

    force: float
    nominal_force: float
    stiffness: float
    deflection: float
    misalignment: float
    alignment: Misalignment | None = None


@dataclass(frozen=True)
class MountLoad:
    """Load a housing on elastic mounts puts on one mount, at the static state.

    Attributes
    ----------
    force : numpy.ndarray
        Force on the mount (transmitted to its support), housing frame (N).
    moment : numpy.ndarray
        Moment on the mount at the foot centre, housing frame (N m).
    """

    force: np.ndarray
    moment: np.ndarray


@dataclass(frozen=True)
class StaticResult(Tabulated):
    """Static equilibrium of a gearbox at an operating point.

    Attributes
    ----------
    operating : OperatingPoint
        The operating point.
    bearings : NameMap of BearingLoad
        Bearing loads by bearing name.
    meshes : NameMap of MeshLoad
        Mesh loads by mesh name.
    gears : NameMap of GearState
        Gear displacements and tilts by gear name.
    deflections : NameMap of numpy.ndarray
        Per shaft an (n, 7) array: position (m), translation (3, m) and
        rotation (3, rad, spin included) of each station, housing frame.
    mounts : NameMap of MountLoad
        Mount loads by foot name (a flexible housing on `Gearbox.housing_mounts`);
        empty otherwise.
    """

    operating: object
    bearings: NameMap[BearingLoad]
    meshes: NameMap[MeshLoad]
    gears: NameMap[GearState]
    deflections: NameMap[np.ndarray]
    mounts: NameMap[MountLoad] = field(default_factory=NameMap)

    def plot(self, ax: Axes | None = None) -> Figure:
        """Deflection lines of the shafts (radial translation vs position).

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_deflections(self, ax)

    def to_arrays(self) -> Arrays:
        """Bearing loads, mesh loads, gear displacements and shaft deflection lines.

        Returns
        -------
        Arrays
            Variables over ``bearing``, ``mesh``, ``gear``, ``axis`` and, per
            shaft, ``<shaft>_station`` x ``dof``.
        """
        b, m, g = self.bearings, self.meshes, self.gears
        data = {
            "bearing_force": (("bearing", "axis"), np.array([x.force for x in b.values()]), "N"),
            "bearing_moment": (("bearing", "axis"), np.array([x.moment for x in b.values()]), "N m"),
            "bearing_radial": (("bearing",), np.array([x.radial for x in b.values()]), "N"),
            "bearing_axial": (("bearing",), np.array([x.axial for x in b.values()]), "N"),
            "bearing_tilting": (("bearing",), np.array([x.tilting for x in b.values()]), "N m"),
            "mesh_force": (("mesh",), np.array([x.force for x in m.values()]), "N"),
            "mesh_nominal_force": (("mesh",), np.array([x.nominal_force for x in m.values()]), "N"),
            "mesh_stiffness": (("mesh",), np.array([x.stiffness for x in m.values()]), "N/m"),
            "mesh_deflection": (("mesh",), np.array([x.deflection for x in m.values()]), "m"),
            "mesh_misalignment": (("mesh",), np.array([x.misalignment for x in m.values()]), "m"),
            "mesh_f_sh": (("mesh",), np.array([x.alignment.in_plane for x in m.values()]), "m"),
            "mesh_f_beta_y": (("mesh",), np.array([x.alignment.across_plane
                                                   for x in m.values()]), "m"),
            "gear_displacement": (("gear", "axis"), np.array([x.displacement for x in g.values()]), "m"),
            "gear_tilt": (("gear", "axis"), np.array([x.tilt for x in g.values()]), "rad"),
        }
        coords = {"bearing": ("bearing", name_labels(b), "-"), "mesh": ("mesh", name_labels(m), "-"),
                  "gear": ("gear", name_labels(g), "-"), "axis": ("axis", AXES, "-"),
                  "dof": ("dof", DOFS, "m or rad")}
        for shaft, line in self.deflections.items():
            dim = f"{shaft}_station"
            data[f"deflection_{shaft}"] = ((dim, "dof"), line[:, 1:], "m or rad")
            coords[f"{shaft}_position"] = (dim, line[:, 0], "m")
        table = tuple(k for k in data if not k.startswith("deflection_"))
        return Arrays(data, coords, table)




def static(box: Gearbox, operating: OperatingPoint | None = None, *,
           options: BuildOptions | None = None) -> StaticResult:
    """Static equilibrium under the operating torque, the output torsion held.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    operating : OperatingPoint, optional
        Input speed (for speed-dependent laws) and torque; default the model's own.
    options : BuildOptions, optional
        Model options.

    Returns
    -------
    StaticResult
        Bearing loads, mesh forces and misalignments, gear displacements,
        shaft deflection lines.
    """
    operating = check_optional_operating(operating, "static")
    model = build(check_box(box), operating, options)
    return static_result(model, model.solve_static())


def static_result(model: BuiltModel, solution: StaticSolution) -> StaticResult:
    """Named static results from a built model and its static solution.

    Parameters
    ----------
    model : BuiltModel
        The model.
    solution : StaticSolution
        Its static solution.

    Returns
    -------
    StaticResult
        The results in the housing frame.
    """
    q = solution.coordinates
    frame = model.frame
    deflections = {}
    for name, entry in model.registry.shafts.items():
        rows = [np.concatenate([[st.position], frame.to_housing(model.station_coordinates(st, q)[:3]),
                                frame.to_housing(model.station_coordinates(st, q)[3:])])
                for st in entry.stations]
        deflections[name] = np.array(rows)
    gears = {}
    for name, part in model.registry.gears.items():
        u = model.station_coordinates(part.station, q)
        tilt = u[3:].copy()
        tilt[0] = 0.0  # model x is the shaft axis: drop the spin
        gears[name] = GearState(frame.to_housing(u[:3]), frame.to_housing(tilt))
    mounts = {}
    if getattr(model.registry.housing, "mounts", None):
        mounts = {n: MountLoad(v[:3], v[3:]) for n, v in mount_loads(model).items()}
    return StaticResult(model.operating, NameMap(_bearing_loads(model, solution).items()),
                        NameMap(_mesh_loads(model, solution, gears).items()),
                        NameMap(gears.items()), NameMap(deflections.items()),
                        NameMap(mounts.items()))


def _bearing_loads(model, solution) -> dict:
    out = {}
    for name, bearing in model.box.bearings.items():
        load = solution.bearing_loads[name]
        f, m = model.frame.to_housing(load[:3]), model.frame.to_housing(load[3:])
        axis = np.array(model.box.shafts[bearing.shaft].axis)
        axial = float(f @ axis)
        radial = float(np.linalg.norm(f - axial * axis))
        tilting = float(np.linalg.norm(m - (m @ axis) * axis))
        # law frame: load the inner ring carries = the reaction the bearing applies, reversed
        law_load = load[list(BEARING_TO_MODEL)]
        speed = model.state.shaft_speed[bearing.shaft]
        k = bearing.stiffness.stiffness_at(law_load, speed)
        out[name] = BearingLoad(f, m, radial, axial, tilting, k)
    return out


def _mesh_loads(model, solution, gears) -> dict:
    out = {}
    for name, mesh in model.registry.meshes.items():
        pair = model.box.meshes[name]
        n = model.frame.to_housing(mesh.line_of_action)
        axis = np.array(model.box.shafts[pair.gear_a.shaft].axis)
        # plane of action: spanned by n and the axis; misalignment: relative rotation about its normal
        normal = np.cross(n, axis)
        normal /= np.linalg.norm(normal)
        relative = gears[pair.gear_a.name].tilt - gears[pair.gear_b.name].tilt
        out[name] = MeshLoad(
            force=solution.mesh_forces[name],
            nominal_force=model.state.meshes[name].normal_force,
            stiffness=mesh.stiffness,
            deflection=solution.mesh_forces[name] / mesh.stiffness,
            misalignment=float(abs(relative @ normal) * pair.face_width),
            alignment=deflection_misalignment(model, name, solution.coordinates))
    return out
