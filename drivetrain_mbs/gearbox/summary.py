"""Readable text summaries of a gearbox (``drivetrain-mbs describe``)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

from drivetrain_base.text_table import table

if TYPE_CHECKING:
    from ..components.excitation import OperatingPoint
    from . import Gearbox

_MM = 1e-3
_RPM = math.pi / 30.0


def _shafts(box, state) -> str:
    rows = []
    for s in box.shafts.values():
        speed = f"{state.shaft_speed[s.name] / _RPM:.1f}" if state else "-"
        torque = f"{state.shaft_torque[s.name]:.1f}" if state else "-"
        rows.append([s.name, f"{s.length / _MM:.1f}", len(s.segments),
                     f"{s.mass:.2f}", f"{box.topology.speed_ratio[s.name]:+.4f}", speed, torque])
    return table(["shaft", "length mm", "segments", "mass kg", "speed ratio", "speed rpm",
                  "torque N m"], rows)


def _gears(box) -> str:
    rows = []
    for g in box.gears.values():
        rows.append([g.name, g.shaft, f"{g.position / _MM:.1f}", g.teeth,
                     f"{g.normal_module / _MM:.3f}", f"{math.degrees(g.helix_angle):.2f}",
                     g.hand if g.helix_angle else "spur", f"{g.profile_shift:+.4f}",
                     f"{g.reference_diameter / _MM:.3f}", f"{g.base_diameter / _MM:.3f}",
                     f"{g.outside_diameter / _MM:.3f}", f"{g.root_diameter / _MM:.3f}",
                     f"{g.tip_thickness / g.normal_module:.2f}"])
    return table(["gear", "shaft", "at mm", "z", "m_n mm", "beta deg", "hand", "x", "d mm",
                  "d_b mm", "d_a mm", "d_f mm", "s_an/m_n"], rows)


def _meshes(box, state) -> str:
    rows = []
    for m in box.meshes.values():
        ms = state.meshes[m.name] if state else None
        rows.append([m.name, f"{m.ratio:.4f}", f"{m.working_center_distance / _MM:.3f}",
                     f"{math.degrees(m.working_pressure_angle):.3f}",
                     f"{m.transverse_contact_ratio:.3f}", f"{m.overlap_ratio:.3f}",
                     f"{m.total_contact_ratio:.3f}",
                     f"{ms.mesh_frequency:.1f}" if ms else "-",
                     f"{ms.tangential_force:.0f}" if ms else "-",
                     ms.driving_gear if ms else "-"])
    return table(["mesh", "ratio", "a mm", "alpha_wt deg", "eps_alpha", "eps_beta",
                  "eps_gamma", "f_mesh Hz", "F_t N", "driving"], rows)


def _bearings(box) -> str:
    rows = []
    for b in box.bearings.values():
        c = b.catalog
        k = b.stiffness
        stiff = (f"{k.radial:.3g} / {k.axial:.3g}" if isinstance(getattr(k, "radial", None), float)
                 else k.kind)
        rows.append([b.name, b.shaft, f"{b.position / _MM:.1f}",
                     c.designation if c and c.designation else "-",
                     f"{c.bore / _MM:.0f}x{c.outer_diameter / _MM:.0f}x{c.width / _MM:.0f}"
                     if c else "-", f"{c.dynamic_load_rating / 1e3:.1f}" if c else "-",
                     stiff, "yes" if b.damping else "no"])
    return table(["bearing", "shaft", "at mm", "type", "d x D x B mm", "C kN",
                  "k_r / k_a N/m", "damping"], rows)


def describe(box: Gearbox, operating: OperatingPoint | None = None) -> str:
    """Summary of a gearbox: shafts, gears, meshes, bearings, operating state.

    Parameters
    ----------
    box : Gearbox
        The model.
    operating : OperatingPoint, optional
        Operating point; default the model's nominal one, if any.

    Returns
    -------
    str
        Multi-line text.
    """
    op = operating if operating is not None else box.operating
    state = box.operating_state(op) if op is not None else None
    head = [f"Gearbox {box.name!r}: {len(box.shafts)} shafts, {len(box.gears)} gears, "
            f"{len(box.meshes)} meshes, {len(box.bearings)} bearings, housing {box.housing}"]
    if box.description:
        head.append(box.description)
    head.append(f"Torque path: {' -> '.join(box.torque_path)}; overall ratio {box.ratio:+.4f}")
    if state is not None:
        head.append(f"Operating point: {op.input_speed / _RPM:.1f} rpm, "
                    f"{op.input_torque:.1f} N m at the input ({op.power / 1e3:.1f} kW); "
                    f"output {state.output_speed / _RPM:.1f} rpm, {state.output_torque:.1f} N m")
        if op.excitation is not None:
            orders = ", ".join(f"order {n:g}: {a:.1f} N m at {f:.1f} Hz" for n, a, f in zip(
                op.excitation.orders, op.excitation.amplitudes,
                op.excitation.frequencies(op.input_speed)))
            head.append(f"Input torque harmonics: {orders}")
    parts = ["\n".join(head), "Shafts\n" + _shafts(box, state), "Gears\n" + _gears(box),
             "Meshes\n" + _meshes(box, state), "Bearings\n" + _bearings(box)]
    if box.disks:
        parts.append("Disks\n" + table(
            ["disk", "shaft", "at mm", "mass kg", "J_p kg m^2", "J_d kg m^2"],
            [[d.name, d.shaft, f"{d.position / _MM:.1f}", f"{d.mass:.3f}",
              f"{d.polar_inertia:.4g}", f"{d.diametral_inertia:.4g}"] for d in box.disks.values()]))
    return "\n\n".join(parts) + "\n"
