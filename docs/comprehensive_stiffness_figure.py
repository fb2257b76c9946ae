"""Draw the figure of docs/housing_coupling.md's stiffness section (the paper's Fig. 12).

``.venv/bin/python docs/comprehensive_stiffness_figure.py`` writes
``docs/housing_coupling/comprehensive_stiffness.png``: the vehicle gearbox with each
bearing's catalog entry as a deep-groove ball bearing law, evaluated exactly in series
with its own bore (``housing="series", housing_series="per_bore"``), 2,000 rpm, 60 ms
run (the first 10 ms dropped): radial bearing and comprehensive stiffness of B3 and B7
and their radial bore deformation (about 2 minutes).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import drivetrain_mbs as dm  # noqa: E402
from drivetrain_mbs.errors import ResolutionWarning  # noqa: E402
from drivetrain_mbs.exudyn_model import BuildOptions  # noqa: E402

HERE = Path(__file__).parent


def comprehensive_stiffness() -> None:
    options = BuildOptions(housing="series", housing_series="per_bore", bearing_laws="exact",
                           mesh_model="nonlinear", input_boundary="torque",
                           output_boundary="speed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResolutionWarning)
        run = dm.simulate(dm.examples.vehicle_3axis(rolling=True), duration=0.06, step=5e-5,
                          discard=0.01, options=options, progress=False)
    fig = run.plot_stiffness(["B3", "B7"])
    fig.savefig(HERE / "housing_coupling" / "comprehensive_stiffness.png", dpi=100)


if __name__ == "__main__":
    comprehensive_stiffness()
