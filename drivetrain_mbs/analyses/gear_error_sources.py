"""Frequency-domain sources of the gears' manufacturing deviations (`Gear.errors`).

Each loaded mesh whose gears carry deviations gets one `Source` per kept rotation
order n of each such gear (`ErrorExcitation.selected_orders`: orders 1 to 3 and
three sidebands on each side of every mesh harmonic): the transmission-error
coefficient c_n (`drivetrain_mbs.components.gearing.error_excitation`, carried by
the STE harmonics as the mesh sources are) acts like a mesh harmonic, load
k_m c_n along the mesh row, at n times the gear's shaft speed. The mesh force is
then k_m (delta - c_n) + i w c_m delta, as for the mesh sources
(`forced_response`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..components.gearing.error_excitation import error_excitation
from .harmonic_solver import ZERO_HARMONIC, Source

if TYPE_CHECKING:
    from .linearization import Linearization

KIND = "gear_error"
"""`Source.kind` of these sources."""


def gear_error_sources(lin: Linearization, harmonics: int, *, low: int = 3, sidebands: int = 3,
                       points: int = 180) -> list[Source]:
    """Sources of the pitch deviations and eccentricities of every loaded mesh's gears.

    Parameters
    ----------
    lin : Linearization
        The linear model.
    harmonics : int
        Mesh harmonics whose sidebands are kept (-).
    low : int, optional
        Lowest rotation orders kept (-).
    sidebands : int, optional
        Sidebands kept per side of each mesh harmonic (-).
    points : int, optional
        Samples per mesh period of the contact solutions (-).

    Returns
    -------
    list of Source
        Named ``"<mesh> <gear> order <n>"``, kind ``"gear_error"``, ``excitation``
        the coefficient c_n (m); none without deviations.
    """
    model, box = lin.model, lin.model.box
    out = []
    for name, pair in box.meshes.items():
        torque = abs(model.state.meshes[name].torque_a)
        gears = [g for g in (pair.gear_a, pair.gear_b) if g.errors is not None
                 and not g.errors.is_zero]
        if torque == 0.0 or not gears:
            continue
        excitation = error_excitation(pair, torque, harmonics=harmonics, points=points)
        load = model.registry.meshes[name].stiffness * lin.mesh_row(name).astype(complex)
        for side, gear in zip("ab", (pair.gear_a, pair.gear_b)):
            if gear in gears:
                out += _gear_sources(lin, name, gear, side, excitation, load, harmonics,
                                     low, sidebands)
    return out


def _gear_sources(lin, mesh, gear, side, excitation, load, harmonics, low, sidebands):
    """The sources of one gear's kept orders in one mesh."""
    ratio = abs(lin.model.box.topology.speed_ratio[gear.shaft])
    orders = excitation.selected_orders(side, harmonics, low=low, sidebands=sidebands)
    scale = max((abs(excitation.coefficient(side, n)) for n in orders), default=0.0)
    out = []
    for n in orders:
        c = excitation.coefficient(side, n)
        out.append(Source(f"{mesh} {gear.name} order {n}", KIND, mesh, n * ratio, c * load,
                          c, zero=bool(abs(c) <= ZERO_HARMONIC * scale)))
    return out

