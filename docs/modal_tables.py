"""Print the tables of docs/modal.md.

Run as ``OPENBLAS_NUM_THREADS=1 .venv/bin/python docs/modal_tables.py`` (about 2 s).

The EV modes at the nominal operating point next to the damping article's Table 4, and
the lateral frequencies of Friswell's rotor (Example 5.9.1, the rotor of
tests/test_rotor_modal.py) against the shaft element length, and the error of the
Campbell diagram's reduced basis against its size on both.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

import drivetrain_mbs as dm

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_rotor_modal import FRISWELL_0, friswell_rotor, lateral  # noqa: E402

TABLE_4 = [  # the damping article, Table 4 (KISSsoft): frequency Hz, input speed rpm, description
    (400.9, 1045.82, "Axial: Intermediate shaft"), (721.3, 1882.34, "Axial: Intermediate shaft"),
    (934.6, 2438.04, "Axial: Intermediate shaft"), (1152.5, 3006, "Bending YZ: Output shaft"),
    (1158.7, 3022.78, "Bending YZ: Output shaft"), (1357.7, 3541.7, "Bending YZ: Output shaft"),
    (1712.5, 4467.26, "Bending XY: Intermediate shaft"),
    (1793.1, 4677.70, "Bending XY: Input shaft"),
    (1862.1, 4857.64, "Bending YZ: Output shaft"), (2013.9, 5253.6, "Bending YZ: Output shaft"),
    (2151.7, 5613.16, "Bending YZ: Output shaft"), (2454.3, 6402.6, "Bending XY: Output shaft"),
    (2468.2, 6438.8, "Bending XY: Output shaft"), (2870.7, 7488.8, "Bending YZ: Output shaft"),
    (2892.5, 7545.6, "Bending XY, YZ: Output shaft"), (3133.7, 8174.86, "Torsion: Input shaft"),
    (3275.0, 8543.43, "Bending XY: Intermediate shaft"),
    (3697.8, 9646.3, "Bending XY, YZ: Input shaft"), (4103.2, 10704.11, "Bending YZ: Input shaft"),
]


def ev_table(rows: int = 20) -> str:
    """Our first modes of `ev_two_stage()` at 320 N m, 2,742 rpm beside Table 4."""
    box = dm.examples.ev_two_stage()
    modes = dm.modal(box, box.operating)
    speeds = modes.critical_speeds() * 30 / math.pi  # G1-G2, first harmonic, as Table 4
    lines = ["| No. | Table 4 Hz | rpm | Table 4 description | ours Hz | rpm | ours "
             "| mesh energy % |",
             "|---:|---:|---:|---|---:|---:|---|---:|"]
    for i in range(rows):
        article = TABLE_4[i] if i < len(TABLE_4) else ("", "", "")
        mesh, share = max(modes.mesh_energy[i].items(), key=lambda kv: kv[1])
        energy = f"{100 * share:.1f} ({mesh})" if share >= 5e-4 else f"{100 * share:.1f}"
        lines.append(f"| {i + 1} | {article[0]} | {article[1]} | {article[2]} | "
                     f"{modes.frequencies[i]:.1f} | {speeds[i]:.0f} | {modes.labels[i]} | "
                     f"{energy} |")
    return "\n".join(lines)


def friswell_table() -> str:
    """Lateral frequencies (rad/s, standstill) of Friswell's rotor against the element length."""
    lengths = (0.5, 0.25, 0.125, 0.0625)
    results = {}
    for length in lengths:
        options = dm.BuildOptions(max_element_length=length, input_boundary="torque")
        results[length] = lateral(dm.modal(friswell_rotor(), dm.OperatingPoint(0.0, 0.0),
                                           options=options))[:6] * 2 * math.pi
    finest = results[lengths[-1]]
    book = FRISWELL_0 * 2 * math.pi
    lines = ["| element length m | elements | w1 = w2 | w3 = w4 | w5 = w6 "
             "| max dev. from 24 elements | max dev. from the book |",
             "|---:|---:|---:|---:|---:|---:|---:|"]
    for length, w in results.items():
        lines.append(f"| {length} | {round(1.5 / length)} | {w[0]:.3f} | {w[2]:.3f} | "
                     f"{w[4]:.3f} | {np.max(np.abs(w / finest - 1)):.1e} | "
                     f"{np.max(np.abs(w / book - 1)):.1e} |")
    lines.append(f"| book | | {book[0]:.2f} | {book[2]:.2f} | {book[4]:.2f} | | |")
    return "\n".join(lines)


BASIS_CASES = {  # name: (gearbox, options, speeds (rpm), branches, rest-mode counts)
    "Friswell 5.9.1": (friswell_rotor, dm.BuildOptions(input_boundary="torque"), (0.0, 10_000.0),
                       12, (16, 20, 24, 32, 48)),
    "EV axle": (dm.examples.ev_two_stage, None, (100.0, 10_000.0), 20, (24, 30, 40, 60)),
}


def basis_table() -> str:
    """Reported error of dm.campbell at the top speed against the number of rest modes."""
    lines = ["| model | coordinates | branches | rest modes | basis vectors | error at the top speed |",
             "|---|---:|---:|---:|---:|---:|"]
    for name, (make, options, rpm, n_modes, sizes) in BASIS_CASES.items():
        box = make()
        coordinates = dm.linearize(box, dm.OperatingPoint(0.0, 0.0) if box.operating is None
                                   else None, options=options).size
        speeds = np.array(rpm) * math.pi / 30
        for size in (*sizes, None):
            r = dm.campbell(box, speeds=speeds, options=options, n_modes=n_modes, basis_size=size)
            rest = "auto (1e-5)" if size is None else str(size)
            lines.append(f"| {name} | {coordinates} | {n_modes} | {rest} | {r.basis_size} | "
                         f"{r.reduction_error:.1e} |")
    return "\n".join(lines)


if __name__ == "__main__":
    print(ev_table())
    print()
    print(friswell_table())
    print()
    print(basis_table())
