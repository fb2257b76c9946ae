"""Gear-pair modal check and the EV example's modal table.

The torsional mesh mode of two gears on stiff, nearly massless shafts has omega^2 = k / m_e, m_e = J1 J2 / (J1 r2^2 + J2 r1^2) (base radii; the
classic single-degree-of-freedom gear model, e.g. Ozguven & Houser, J. Sound Vib. 121
(1988) 383-411, eq. 1).
"""

import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.units import deg, mm, rpm


def stiff_pair():
    common = dict(normal_module=3 * mm, pressure_angle=20 * deg, face_width=20 * mm)
    g1 = dm.Gear("G1", 30, shaft="a", position=10 * mm, bore_diameter=60 * mm, **common)
    g2 = dm.Gear("G2", 50, shaft="b", position=10 * mm, bore_diameter=60 * mm, **common)
    pair = dm.GearPair(g1, g2)
    k = dm.ConstantStiffness(radial=1e12, axial=1e10, tilting=1e10)
    seg = [dm.ShaftSegment(20 * mm, 60 * mm)]
    # stiff, nearly massless shafts, bearings at the faces: only the gear inertias take part
    # (with 40 mm x 40 mm shafts their lateral shear compliance alone lowered the mode by 0.8 %)
    light = dm.Material("stiff_light", 1.4e12, 0.3, 100.0)
    return dm.Gearbox(
        shafts=[dm.Shaft("a", seg, material=light),
                dm.Shaft("b", seg, origin=(pair.working_center_distance, 0, 0), material=light)],
        gears=[g1, g2], meshes=[pair],
        bearings=[dm.Bearing(n, s, p, k) for n, s, p in
                  (("B1", "a", 0.0), ("B2", "a", 0.02), ("B3", "b", 0.0), ("B4", "b", 0.02))],
        input_shaft="a", output_shaft="b")


def test_torsional_mesh_frequency_of_a_stiff_pair():
    box = stiff_pair()
    options = dm.BuildOptions(input_boundary="torque", output_boundary="torque",
                              max_element_length=0.005)
    result = dm.modal(box, dm.OperatingPoint(0.0, 100.0), options=options)
    model = result.linearization.model
    k = model.registry.meshes["G1-G2"].stiffness
    j = []
    for name in ("G1", "G2"):
        gear = box.gears[name]
        shaft = box.shafts[gear.shaft]
        j_shaft = shaft.material.density * sum(s.polar_moment * s.length for s in shaft.segments)
        j.append(gear.blank_mass_properties()[1] + j_shaft)
    r1, r2 = (box.gears[n].base_diameter / 2 for n in ("G1", "G2"))
    m_e = j[0] * j[1] / (j[0] * r2 ** 2 + j[1] * r1 ** 2)
    expected = math.sqrt(k / m_e) / (2 * math.pi)
    torsion = [f for f, kind in zip(result.frequencies, result.kinds) if kind == "torsion"]
    assert result.kinds[0] == "rigid"  # both ends free: the rigid-body rotation of the train
    assert torsion[0] == pytest.approx(expected, rel=5e-3)
    assert max(result.mesh_energy[result.frequencies.tolist().index(torsion[0])].values()) > 0.95


@pytest.fixture(scope="module")
def ev_modes():
    return dm.modal(dm.examples.ev_two_stage())


def test_ev_modal_table(ev_modes):
    """At least 20 labelled modes below 10 kHz, the kinds of the damping article's Table 4."""
    r = ev_modes
    assert len(r.frequencies) >= 20 and r.frequencies[-1] <= 10_000
    assert {"axial", "torsion", "bending XY", "bending YZ"} <= set(r.kinds)
    assert set(r.shafts) == {"input", "intermediate", "output"}
    # Table 4 starts with axial modes of the intermediate shaft (400.9 Hz): same kind, same range
    assert r.kinds[0] == "axial" and r.shafts[0] == "intermediate"
    assert 200 < r.frequencies[0] < 800
    # its bending modes lie between 1.15 and 4.1 kHz; ours from 0.9 kHz (assumed shafts)
    bending = [f for f, k in zip(r.frequencies, r.kinds) if k.startswith("bending")]
    assert 800 < bending[0] < 1800 and sum(800 < f < 4200 for f in bending) >= 8
    table = r.table()
    assert len(table.splitlines()) == len(r.frequencies) + 2 and "Axial: intermediate" in table


def test_critical_speeds_map_frequency_to_mesh_order(ev_modes):
    r = ev_modes
    speeds = r.critical_speeds("G1-G2", 1)
    assert speeds == pytest.approx(2 * math.pi * r.frequencies / 23)
    speeds_2 = r.critical_speeds("G3-G4", 2)
    ratio = 23 / 53
    assert speeds_2 == pytest.approx(2 * math.pi * r.frequencies / (2 * 23 * ratio))
    with pytest.raises(dm.ModelError):
        r.critical_speeds("G9-G8")
    with pytest.raises(dm.ModelError):
        r.critical_speeds("G1-G2", 0)


def test_mode_shape_plot(ev_modes):
    fig = ev_modes.plot_mode(5)
    assert len(fig.axes) == 3 and "mode 6" in fig.axes[0].get_title()
