"""Gearbox -> Exudyn MainSystem: the model's items are created here.

Only the exudyn_model package creates Exudyn items: this module, the housing
modules it calls (`housing`, `housing_ffrf`, `housing_mounts`), the sensors of
a time integration (`time_integration`) and the benchmark helpers of `cost`.

The model is a vibration model about the nominal operating state: nodes carry
small displacements and rotations, the torsion coordinate being the deviation
from the nominal spin. Shafts are beam super-elements on `NodeRigidBodyRxyz`
stations; gears and disks are rigid inertias lumped on their station nodes; a mesh
is a linear element k c c^T on the two gear stations, c the linearized
flank kinematics along the fixed line of action (`mesh_coefficients`); a bearing is a 6-component spring-damper between its station and
the housing. See docs/exudyn_model.md.
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import exudyn as exu
import exudyn.itemInterface as ii
import numpy as np

from ..components.excitation import OperatingPoint
from ..components.shaft_fe import ShaftModel, station_positions
from ..errors import ModelError
from ..gearbox import Gearbox
from .containers import matrix
from .frame import ModelFrame
from .ground import Ground
from .housing import (add_bearing_masses, add_flexible_housing, add_static_housing,
                      load_housing, series_damping_compliances, series_gearbox)
from .kinematics import mesh_coefficients, shaft_transform
from .laws import bearing_damping_6x6, bearing_stiffness_6x6
from .mesh_friction import add_mesh_friction
from .mesh_alignment import MeshPlacement, align_meshes
from .mesh_law import mesh_law_for
from .model import BuiltModel
from .options import BuildOptions
from .registry import DriveEntry, MeshEntry, Part, Registry, ShaftEntry, Station


def build(box: Gearbox, operating: OperatingPoint | None = None,
          options: BuildOptions | None = None) -> BuiltModel:
    """Build the Exudyn model of a gearbox.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    operating : OperatingPoint, optional
        Operating point (loaded flanks, static torque); default the model's own,
        else zero speed and torque.
    options : BuildOptions, optional
        Discretization, shaft elements, boundaries.

    Returns
    -------
    BuiltModel
        The assembled model with its name registry.
    """
    options = BuildOptions() if options is None else options
    if not isinstance(options, BuildOptions):
        raise ModelError("must be a BuildOptions", "options")
    coupling = options.housing or box.housing
    frame = ModelFrame.for_axis(box.shafts[box.input_shaft].axis)
    op = operating or box.operating or OperatingPoint(0.0, 0.0)
    placements = _static_alignment(box, op, options)
    housing = None if coupling == "rigid" else load_housing(box, options)
    if coupling == "series" and options.housing_series == "per_bore":
        box = series_gearbox(box, housing, frame)
    state = box.operating_state(op)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    reg = Registry()
    ground = Ground(mbs)
    for shaft in box.shafts.values():
        reg.shafts[shaft.name] = _add_shaft(mbs, box, shaft, frame, options)
    if coupling == "flexible":  # its coordinates follow the stations' (n_coordinates)
        reg.housing = add_flexible_housing(mbs, ground, box, housing, frame, options)
    elif coupling == "series" and options.housing_series == "coupled":
        reg.housing = add_static_housing(mbs, box, housing, frame)
    _add_bodies(mbs, box, reg)
    add_bearing_masses(mbs, box, reg.housing)
    for bearing in box.bearings.values():
        speed = state.shaft_speed[bearing.shaft]
        reg.bearings[bearing.name] = _add_bearing(mbs, ground, bearing, reg, speed)
    if coupling == "series" and options.housing_series == "per_bore":  # comprehensive damping
        for name, c_d in series_damping_compliances(box, housing, frame).items():
            reg.bearings[name].extra["bore_damping_compliance"] = c_d
    for name, pair in box.meshes.items():
        reg.meshes[name] = _add_mesh(mbs, ground, pair, state.meshes[name], reg, frame, options,
                                     placements.get(name))
        add_mesh_friction(mbs, box, state, reg, frame, options, name)
    _add_drives(mbs, ground, box, reg, options)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        mbs.Assemble()
    return BuiltModel(sc, mbs, box, op, options, frame, reg, state)


def _static_alignment(box, op, options: BuildOptions) -> dict[str, MeshPlacement]:
    """Converged mesh placements of ``mesh_misalignment="static"`` (`align_meshes` on an
    aligned linear build of the same gearbox), else none."""
    if options.mesh_misalignment != "static":
        return {}
    aligned = build(box, op, replace(options, mesh_model="linear", mesh_misalignment="aligned"))
    return align_meshes(aligned).placements


def _required_positions(box, shaft, options) -> list[float]:
    items = [c.position for c in box.components_on(shaft.name)]
    if shaft.name == box.input_shaft:
        items.append(options.input_position or 0.0)
    if shaft.name == box.output_shaft:
        items.append(shaft.length if options.output_position is None else options.output_position)
    for p in items:
        if p > shaft.length + 1e-9:
            raise ModelError(f"drive position {p:g} m is beyond the end of shaft {shaft.name!r}",
                             "options.output_position")
    return items


def _add_shaft(mbs, box, shaft, frame: ModelFrame, options: BuildOptions) -> ShaftEntry:
    positions = station_positions(shaft, _required_positions(box, shaft, options),
                                  options.max_element_length)
    fe = ShaftModel.assemble(shaft, positions)
    direction = float(np.sign(np.dot(frame.rotation[0], shaft.axis)))
    stations = []
    for p in positions:
        point = frame.to_model(shaft.point(p))
        node = mbs.AddNode(ii.NodeRigidBodyRxyz(referenceCoordinates=list(point) + [0.0, 0.0, 0.0]))
        stations.append(Station(shaft.name, float(p), node, point))
    entry = ShaftEntry(shaft.name, fe, stations, direction)
    nodes = [st.node for st in stations]
    if options.shaft_elements == "timoshenko":
        t = shaft_transform(len(nodes), direction)
        k, m = t.T @ fe.stiffness @ t, t.T @ fe.mass @ t
        entry.objects.append(mbs.AddObject(ii.ObjectGenericODE2(
            nodeNumbers=nodes, massMatrix=matrix(m), stiffnessMatrix=matrix(k))))
    else:
        entry.objects.extend(_add_beams(mbs, shaft, fe, nodes))
    return entry


def _add_beams(mbs, shaft, fe: ShaftModel, nodes) -> list[int]:
    """Exudyn geometrically exact beams between consecutive stations."""
    mat = shaft.material
    out = []
    for i, (a, b) in enumerate(zip(fe.positions[:-1], fe.positions[1:])):
        seg = shaft.segments_between(a, b)[0]
        kappa = seg.shear_coefficient(mat.poissons_ratio)
        e, g = mat.youngs_modulus, mat.shear_modulus
        section = exu.BeamSection()
        section.stiffnessMatrix = np.diag([e * seg.area, g * seg.area * kappa, g * seg.area * kappa,
                                           g * seg.polar_moment, e * seg.second_moment,
                                           e * seg.second_moment])
        section.massPerLength = mat.density * seg.area
        section.inertia = mat.density * np.diag([seg.polar_moment, seg.second_moment,
                                                 seg.second_moment])
        out.append(mbs.AddObject(ii.ObjectBeamGeometricallyExact(
            nodeNumbers=[nodes[i], nodes[i + 1]], length=float(b - a), sectionData=section)))
    return out


def _add_bodies(mbs, box, reg: Registry) -> None:
    """Gears and disks as rigid inertias lumped on their station nodes.

    Per shaft one constant-matrix element (`ObjectGenericODE2`) carries the masses
    and inertias diag(m, m, m, J_p, J_d, J_d) of its gears and disks (exact for the
    small rotations of the model, and constant, unlike an `ObjectRigidBody` on a
    Tait-Bryan node, whose mass matrix is recomputed every step) and, in time
    integration, the shaft's gyroscopic matrix.
    """
    inertia: dict[str, list] = {name: [] for name in reg.shafts}
    for gear in box.gears.values():
        station = reg.shafts[gear.shaft].station(gear.position)
        shaft = box.shafts[gear.shaft]
        half = gear.face_width / 2
        seat = shaft.outer_diameter_at(gear.position - half, gear.position + half)
        mass, polar, diametral = gear.blank_mass_properties(max(gear.bore_diameter, seat))
        inertia[gear.shaft].append((station, mass, polar, diametral))
        reg.gears[gear.name] = Part(gear.name, station, -1, {"polar_inertia": polar, "mass": mass})
    for disk in box.disks.values():
        station = reg.shafts[disk.shaft].station(disk.position)
        inertia[disk.shaft].append((station, disk.mass, disk.polar_inertia, disk.diametral_inertia))
        reg.disks[disk.name] = Part(disk.name, station, -1, {"polar_inertia": disk.polar_inertia,
                                                             "mass": disk.mass})
    for name, entry in reg.shafts.items():
        n = 6 * len(entry.stations)
        lumped = np.zeros((n, n))
        index = {st.node: i for i, st in enumerate(entry.stations)}
        for station, mass, polar, diametral in inertia[name]:
            i = 6 * index[station.node]
            lumped[i:i + 6, i:i + 6] += np.diag([mass, mass, mass, polar, diametral, diametral])
        entry.lumped = mbs.AddObject(ii.ObjectGenericODE2(
            nodeNumbers=[st.node for st in entry.stations], massMatrix=matrix(lumped),
            stiffnessMatrix=matrix(np.zeros((n, n))), dampingMatrix=matrix(np.zeros((n, n)))))
        for part in list(reg.gears.values()) + list(reg.disks.values()):
            if part.station.shaft == name:
                part.item = entry.lumped


def _add_bearing(mbs, ground: Ground, bearing, reg: Registry, speed: float) -> Part:
    """Spring-damper station -> housing; its stiffness is the law's tangent at zero load
    until the static solution replaces it (see `BuiltModel.solve_static`)."""
    station = reg.shafts[bearing.shaft].station(bearing.position)
    k = bearing_stiffness_6x6(bearing.stiffness, None, speed)
    d = np.zeros((6, 6)) if bearing.damping is None else bearing_damping_6x6(bearing.damping)
    if reg.housing is not None:
        m_ground = reg.housing.markers[bearing.name]
    else:
        m_ground = ground.marker_at(station.point)
    m_node = mbs.AddMarker(ii.MarkerNodeRigid(nodeNumber=station.node))
    connector = mbs.AddObject(ii.ObjectConnectorRigidBodySpringDamper(
        markerNumbers=[m_ground, m_node], stiffness=k, damping=d))
    return Part(bearing.name, station, connector,
                {"ground_marker": m_ground, "node_marker": m_node, "speed": speed})


def _add_mesh(mbs, ground, pair, mesh_state, reg: Registry, frame: ModelFrame,
              options: BuildOptions, placement: MeshPlacement | None = None) -> MeshEntry:
    """The mesh element at the middle of the face, or at the load centre of a placement
    (`mesh_alignment`) with the law of the contact under its misalignment."""
    sa, sb = reg.gears[pair.gear_a.name].station, reg.gears[pair.gear_b.name].station
    centre = 0.0 if placement is None else placement.load_centre
    misalignment = None if placement is None else placement.misalignment
    axis = np.asarray(reg.shafts[pair.gear_a.shaft].fe.shaft.axis, dtype=float)
    contact = frame.to_model(mesh_state.pitch_point + centre * axis)
    n = frame.to_model(mesh_state.line_of_action)
    c = mesh_coefficients(contact, n, sa.point, sb.point)
    computed: list = []
    law = (options.mesh_laws or {}).get(pair.name) or mesh_law_for(
        pair, mesh_state, options.mesh_harmonics, ste=computed, misalignment=misalignment)
    linear = options.mesh_model == "linear"
    element = mbs.AddObject(ii.ObjectGenericODE2(
        nodeNumbers=[sa.node, sb.node], massMatrix=exu.MatrixContainer(np.zeros((12, 12))),
        stiffnessMatrix=exu.MatrixContainer(law.stiffness * np.outer(c, c) if linear
                                            else np.zeros((12, 12))),
        dampingMatrix=exu.MatrixContainer(law.damping * np.outer(c, c) if linear
                                          else np.zeros((12, 12)))))
    entry = MeshEntry(pair.name, element, n, contact, law.stiffness,
                      (pair.gear_a.name, pair.gear_b.name), law,
                      transmission_error=computed[0] if computed else None,
                      misalignment=misalignment)
    if not linear:
        _add_mesh_coordinate(mbs, ground, entry, c, (sa, sb))
    return entry


def _add_mesh_coordinate(mbs, ground, entry: MeshEntry, c: np.ndarray, stations) -> None:
    """Auxiliary coordinate delta = c . q (linear constraint) carrying the mesh spring."""
    node = mbs.AddNode(ii.NodeGenericODE2(numberOfODE2Coordinates=1, referenceCoordinates=[0.0],
                                          initialCoordinates=[0.0], initialCoordinates_t=[0.0]))
    m_gears = mbs.AddMarker(ii.MarkerObjectODE2Coordinates(objectNumber=entry.connector))
    m_delta = mbs.AddMarker(ii.MarkerNodeCoordinates(nodeNumber=node))
    # delta = c . q; the object marker delivers the stations' coordinates including
    # their reference values, which the offset removes (measured: tests/test_transient_mesh.py)
    sa, sb = stations
    reference = np.concatenate([np.concatenate([sa.point, np.zeros(3)]),
                                np.concatenate([sb.point, np.zeros(3)])])
    mbs.AddObject(ii.ObjectConnectorCoordinateVector(
        markerNumbers=[m_gears, m_delta], scalingMarker0=[[float(v) for v in c]],
        scalingMarker1=[[1.0]], offset=[-float(c @ reference)]))
    m_coord = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    entry.spring = mbs.AddObject(ii.ObjectConnectorCoordinateSpringDamper(
        markerNumbers=[ground.coordinate, m_coord], stiffness=entry.law.stiffness,
        damping=entry.law.damping))
    entry.coordinate_node = node


def _add_drives(mbs, ground: Ground, box, reg: Registry, options: BuildOptions) -> None:
    """Torsion constraints (active per analysis phase) and static torque loads."""
    ends = {"input": (box.input_shaft, options.input_position or 0.0, options.input_boundary),
            "output": (box.output_shaft, options.output_position, options.output_boundary)}
    for role, (shaft_name, position, boundary) in ends.items():
        entry = reg.shafts[shaft_name]
        station = entry.station(entry.fe.shaft.length if position is None else position)
        m_coord = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=station.node, coordinate=3))
        constraint = mbs.AddObject(ii.CoordinateConstraint(markerNumbers=[ground.coordinate, m_coord],
                                                           activeConnector=False))
        m_rigid = mbs.AddMarker(ii.MarkerNodeRigid(nodeNumber=station.node))
        load = mbs.AddLoad(ii.LoadTorqueVector(markerNumber=m_rigid, loadVector=[0.0, 0.0, 0.0]))
        # time-varying torque (engine orders) on the torsion coordinate, set in time integration
        excitation = mbs.AddLoad(ii.LoadCoordinate(markerNumber=m_coord, load=0.0))
        reg.drives[role] = DriveEntry(role, station, constraint, load, boundary, excitation)
