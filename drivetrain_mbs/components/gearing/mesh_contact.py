"""Contact cells of a gear pair over one mesh period: positions, compliances, gaps.

The face width b is cut into S transverse slices of width db = b / S, each a
thin spur gear; slice centres z_j run from -b/2 to b/2 about the middle of
the common face. On the transverse line of action, measured from gear A's
base-circle tangent point T_A, tooth pair k of slice j touches at

    s = s_A + r_bA phi + k p_bt + h_A z_j tan(beta_b),

phi the rotation angle of gear A in its driving sense, s_A the start of the
path of contact (gear B's tip circle), p_bt the transverse base pitch and
h_A = +1 / -1 for a right / left hand gear A (0 for spur gears): phi = 0 is
the instant a tooth pair enters contact in the middle transverse section.
A cell (k, j) is in the geometric contact zone while part of its contact
line, s -+ db tan(beta_b) / 2 across the slice, lies in s_A <= s < s_E (s_E:
gear A's tip circle); only that part of the slice width carries load, so a
contact line enters and leaves a slice gradually (this makes the ripple of a
helical pair converge with the square of the slice width, not linearly).

Compliance of a cell along the normal line of action (the direction of
`GearPair.line_of_action`): the transverse tooth compliances of both gears
times cos^2(beta_b), and the Hertzian compliance of its contact line of
length db / cos(beta_b). Optionally the tooth parts of neighbouring cells of
one tooth pair are coupled by shear springs (a Pasternak layer with decay
length lambda): k_c = k_t lambda^2 / db^2 between adjacent slices.

The load sharing of the cells is solved in `drivetrain_mbs.components.gearing.contact_solver`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .gear_pair import GearPair
from .microgeometry import PairModifications, flank_gap
from .misalignment import Misalignment
from .tooth_compliance import ToothCompliance, hertz_compliance


@dataclass(frozen=True)
class MeshGrid:
    """Contact cells (angle p, tooth pair k, slice j) of a pair over one mesh period.

    Attributes
    ----------
    angle : numpy.ndarray, shape (P,)
        Rotation angle of gear A over one mesh period (rad).
    axial : numpy.ndarray, shape (S,)
        Axial slice centres from the middle of the face (m).
    slice_width : float
        Width db of a slice (m).
    roll_a : numpy.ndarray, shape (P, K, S)
        Roll length of the contact on gear A (m), middle of the part of the
        slice inside the contact zone.
    active : numpy.ndarray of bool, shape (P, K, S)
        Cells inside the geometric contact zone.
    fraction : numpy.ndarray, shape (P, K, S)
        Part of each slice's width inside the contact zone (-).
    tooth : numpy.ndarray, shape (P, K, S)
        Tooth compliance of both gears along the normal line of action (m/N).
    hertz : numpy.ndarray, shape (P, K, S)
        Hertzian compliance along the normal line of action (m/N).
    coupling_length : float
        Decay length lambda of the slice coupling, 0 for independent slices (m).
    """

    angle: np.ndarray
    axial: np.ndarray
    slice_width: float
    roll_a: np.ndarray
    active: np.ndarray
    fraction: np.ndarray
    tooth: np.ndarray
    hertz: np.ndarray
    coupling_length: float


def contact_path(pair: GearPair) -> dict[str, float]:
    """Transverse path of contact of a pair, from gear A's base tangent point (m).

    Parameters
    ----------
    pair : GearPair
        The pair.

    Returns
    -------
    dict
        ``start`` s_A and ``end`` s_E of the path of contact, ``length``
        T_A T_B of the line of action between the base circles (m).
    """
    a, b = pair.gear_a, pair.gear_b
    line = pair.working_center_distance * math.sin(pair.working_pressure_angle)
    r_bb = b.base_diameter / 2.0
    r_ba = a.base_diameter / 2.0
    start = line - math.sqrt((b.outside_diameter / 2.0) ** 2 - r_bb ** 2)
    end = math.sqrt((a.outside_diameter / 2.0) ** 2 - r_ba ** 2)
    return {"start": start, "end": end, "length": line}


def contact_cells(pair: GearPair, slices: int, points: int) -> dict[str, np.ndarray]:
    """Geometry of the contact cells over one mesh period (no compliance).

    Parameters
    ----------
    pair : GearPair
        The pair.
    slices : int
        Number of transverse slices S (-).
    points : int
        Number of angles P over one mesh period (-).

    Returns
    -------
    dict of numpy.ndarray
        ``angle`` (P,) (rad), ``axial`` (S,) slice centres (m), ``roll_a``
        (P, K, S) contact roll lengths on gear A at the middle of the part of
        the slice inside the contact zone (m), ``fraction`` (P, K, S) that part
        of the slice width (-), ``active`` (P, K, S) cells with a part inside.
    """
    ga = pair.gear_a
    path = contact_path(pair)
    angle = np.arange(points) * (2.0 * math.pi / ga.teeth) / points
    width = pair.face_width
    axial = -0.5 * width + (np.arange(slices) + 0.5) * (width / slices)
    stagger = ga.helix_sign * math.tan(pair.base_helix_angle) * axial
    # tooth pairs k = 0, 1, ... entered one base pitch apart; the stagger of the
    # slices moves them by up to eps_beta / 2 pitches either way. Pairs that
    # never touch the zone are dropped below.
    reach = pair.transverse_contact_ratio + pair.overlap_ratio / 2.0 + 2.0
    ks = np.arange(-math.ceil(pair.overlap_ratio / 2.0) - 2, math.ceil(reach) + 1)
    roll = (path["start"] + ga.base_diameter / 2.0 * angle[:, None, None]
            + pair.base_pitch * ks[None, :, None] + stagger[None, None, :])
    # the contact line crosses a slice over a roll interval of this length
    spread = math.tan(pair.base_helix_angle) * width / slices
    if spread == 0.0:
        fraction = ((roll >= path["start"]) & (roll < path["end"])).astype(float)
        inside = roll
    else:
        lo = np.maximum(roll - spread / 2.0, path["start"])
        hi = np.minimum(roll + spread / 2.0, path["end"])
        fraction = np.clip((hi - lo) / spread, 0.0, 1.0)
        inside = np.where(fraction > 0.0, 0.5 * (lo + hi), roll)
    active = fraction > 0.0
    keep = np.any(active, axis=(0, 2))
    return {"angle": angle, "axial": axial,
            "roll_a": np.ascontiguousarray(inside[:, keep, :]),
            "active": np.ascontiguousarray(active[:, keep, :]),
            "fraction": np.ascontiguousarray(fraction[:, keep, :])}


def build_grid(pair: GearPair, slices: int, points: int, plane_strain: bool = False,
               coupling_length: float = 0.0) -> MeshGrid:
    """Contact cells and their compliances over one mesh period.

    Parameters
    ----------
    pair : GearPair
        The pair.
    slices : int
        Number of transverse slices S (-).
    points : int
        Number of angles P over one mesh period (-).
    plane_strain : bool, optional
        Plane-strain modulus for the teeth (see `ToothCompliance`).
    coupling_length : float, optional
        Decay length of the shear coupling between slices (m); 0 for none.

    Returns
    -------
    MeshGrid
        The cells.
    """
    ga, gb = pair.gear_a, pair.gear_b
    path = contact_path(pair)
    cells = contact_cells(pair, slices, points)
    beta_b, dz = pair.base_helix_angle, pair.face_width / slices
    s = np.clip(cells["roll_a"], path["start"], path["end"])
    teeth = (ToothCompliance.of(ga, plane_strain).total(s)
             + ToothCompliance.of(gb, plane_strain).total(path["length"] - s))
    width = dz * np.where(cells["active"], cells["fraction"], 1.0)
    tooth = teeth * math.cos(beta_b) ** 2 / width
    hertz = hertz_compliance(ga.material, gb.material) * math.cos(beta_b) / width
    return MeshGrid(angle=cells["angle"], axial=cells["axial"], slice_width=dz,
                    roll_a=cells["roll_a"], active=cells["active"],
                    fraction=cells["fraction"], tooth=tooth, hertz=hertz,
                    coupling_length=float(coupling_length))


def cell_gaps(pair: GearPair, grid: MeshGrid, mods: PairModifications | None,
              misalignment: Misalignment | None = None) -> np.ndarray:
    """Gap of every cell from both gears' microgeometry and the misalignment (m).

    Parameters
    ----------
    pair : GearPair
        The pair.
    grid : MeshGrid
        Its cells.
    mods : PairModifications or None
        The modifications.
    misalignment : Misalignment, optional
        Mesh misalignment F_beta_x (`Misalignment.gap`); None for an aligned pair.

    Returns
    -------
    numpy.ndarray, shape (P, K, S)
        Gap along the line of action (m); 0 for an aligned pair without modifications.
    """
    tilt = np.zeros_like(grid.roll_a)
    if misalignment is not None:
        tilt = tilt + misalignment.gap(np.broadcast_to(grid.axial, tilt.shape), pair.face_width)
    if mods is None:
        return tilt
    path = contact_path(pair)
    s_a = grid.roll_a
    z = np.broadcast_to(grid.axial, s_a.shape)
    active_a = (path["start"], path["end"])
    active_b = (path["length"] - path["end"], path["length"] - path["start"])
    return (tilt + flank_gap(mods.gear_a, pair.gear_a, s_a, z, active_a, pair.face_width)
            + flank_gap(mods.gear_b, pair.gear_b, path["length"] - s_a, z, active_b,
                        pair.face_width))


def cell_compliance(grid: MeshGrid, p: int) -> tuple[np.ndarray, np.ndarray]:
    """Compliance matrix of the cells in contact at angle index p.

    Parameters
    ----------
    grid : MeshGrid
        The cells.
    p : int
        Angle index.

    Returns
    -------
    tuple
        (C of shape (n, n) in m/N, flat indices of the n cells into (K, S)).
    """
    act = grid.active[p]
    index = np.flatnonzero(act)
    tooth, hertz = grid.tooth[p].ravel()[index], grid.hertz[p].ravel()[index]
    if grid.coupling_length == 0.0:
        return np.diag(tooth + hertz), index
    n_slices = act.shape[1]
    c = np.zeros((index.size, index.size))
    pairs = index // n_slices
    for k in np.unique(pairs):
        sel = np.flatnonzero(pairs == k)
        c[np.ix_(sel, sel)] = np.linalg.inv(_coupled_stiffness(
            1.0 / tooth[sel], index[sel] % n_slices, grid))
    return c + np.diag(hertz), index


def _coupled_stiffness(k_tooth: np.ndarray, slice_index: np.ndarray,
                       grid: MeshGrid) -> np.ndarray:
    """diag(k_t) plus shear springs k_t lambda^2 / db^2 between adjacent slices."""
    k = np.diag(k_tooth)
    factor = (grid.coupling_length / grid.slice_width) ** 2
    for i in range(len(k_tooth) - 1):
        if slice_index[i + 1] == slice_index[i] + 1:
            kc = factor * 0.5 * (k_tooth[i] + k_tooth[i + 1])
            k[i, i] += kc
            k[i + 1, i + 1] += kc
            k[i, i + 1] -= kc
            k[i + 1, i] -= kc
    return k
