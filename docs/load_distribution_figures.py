"""Draw the figure of docs/mesh_stiffness.md's load-distribution section.

``.venv/bin/python docs/load_distribution_figures.py`` writes
``docs/load_distribution_ev.png``: both EV pairs at the nominal 320 N m input with their
Table 2 flanks under F_beta_x = 20 um, the Hertzian pressure over gear A's flank and the
line load along the face (the picture to compare with the damping article's Fig. 2).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import drivetrain_mbs as dm  # noqa: E402
from drivetrain_mbs.units import um  # noqa: E402

HERE = Path(__file__).parent


def ev_load_distribution() -> None:
    box = dm.examples.ev_two_stage()
    state = box.operating_state()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.6))
    for row, (name, pair) in zip(axes, box.meshes.items()):
        torque = abs(state.meshes[name].torque_a)
        dist = dm.load_distribution(pair, torque, misalignment=dm.Misalignment(20 * um))
        dist.plot(row)
        row[0].set_title(f"{name}: {row[0].get_title()}")
    fig.tight_layout()
    fig.savefig(HERE / "load_distribution_ev.png", dpi=100)


if __name__ == "__main__":
    ev_load_distribution()
