"""Ready-made gearboxes from the two reference documents.

- `ev_two_stage`: the damping article's two-stage electric-vehicle axle
  (its Tables 1-3), 320 N m at 2,742 rpm input.
- `ev_two_stage_rolling`: the same with the load- and speed-dependent
  rolling-element laws of its Table 3 bearings.
- `vehicle_3axis`: the housing-coupling paper's two-stage, three-axis vehicle
  gearbox in 4th gear, 888 N m at 2,000 rpm.

Each is built in Python here, with every assumption written down, and also
ships as a TOML model file (`model_file`) that loads to an equal gearbox.
Regenerate the files with ``python -m drivetrain_mbs.examples``.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from ..errors import ModelError
from ..gearbox import Gearbox
from .ev_axle import ev_two_stage
from .vehicle_gearbox import vehicle_3axis



def ev_two_stage_rolling() -> Gearbox:
    """The EV gearbox with rolling-element laws for B1-B8 (`ev_two_stage` with ``rolling=True``).

    Returns
    -------
    Gearbox
        The model: Table 3's bearings as deep-groove, cylindrical and
        tapered-roller laws, load- and speed-dependent.
    """
    return ev_two_stage(rolling=True)


BUILDERS = {"ev_two_stage": ev_two_stage, "ev_two_stage_rolling": ev_two_stage_rolling,
            "vehicle_3axis": vehicle_3axis}
"""Example name -> function building it."""


def model_file(name: str) -> Path:
    """Path of the bundled TOML model file of an example.

    Parameters
    ----------
    name : {"ev_two_stage", "vehicle_3axis"}
        Example name.

    Returns
    -------
    Path
        The file inside the installed package.
    """
    if name not in BUILDERS:
        raise ModelError(f"unknown example {name!r}; known: {', '.join(BUILDERS)}", "example")
    return Path(str(resources.files(__name__).joinpath(f"{name}.toml")))


def write_model_files(folder: Path | None = None) -> list[Path]:
    """Write the TOML files of all examples.

    Parameters
    ----------
    folder : Path, optional
        Target folder; default this package's folder.

    Returns
    -------
    list of Path
        The written files.
    """
    target = Path(__file__).parent if folder is None else Path(folder)
    out = []
    for name, build in BUILDERS.items():
        path = target / f"{name}.toml"
        build().save(path)
        out.append(path)
    return out


__all__ = ["BUILDERS", "ev_two_stage", "ev_two_stage_rolling", "model_file", "vehicle_3axis",
           "write_model_files"]
