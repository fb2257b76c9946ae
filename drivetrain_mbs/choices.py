"""Typed choices: the one definition of every fixed set of option strings.

Each alias is a `typing.Literal`; the API annotates its parameters with it, the model
files and the command line take their allowed values from it (`values`), and validation
checks against the same values (``check_choice(value, path, values(HousingCoupling))``).
A new option value is added here once.
"""

from __future__ import annotations

from typing import Literal, get_args

HousingCoupling = Literal["rigid", "series", "flexible"]
"""Housing couplings: rigid ground, bearings in series with the bore compliance, or the
reduced elastic housing as part of the model."""
SeriesCoupling = Literal["coupled", "per_bore"]
"""Series couplings: the static housing with coupling between bores, or each bore alone."""
HousingElement = Literal["matrix", "ffrf"]
"""Exudyn item of a flexible housing: constant-matrix element on bore nodes, or
`ObjectFFRFreducedOrder` with super-element markers."""
ShaftElement = Literal["timoshenko", "beam3d"]
"""Shaft element kinds: consistent Timoshenko super-elements or Exudyn's beams."""
Boundary = Literal["speed", "torque"]
"""Drive boundary kinds: prescribed speed (torsion held) or prescribed torque (free)."""
MeshModel = Literal["linear", "nonlinear"]
"""Mesh elements: linear mean stiffness, or the full mesh law for time integration."""
MeshFunction = Literal["symbolic", "python"]
"""How the nonlinear mesh law is evaluated: Exudyn symbolic (native) or Python callback."""
MeshMisalignment = Literal["aligned", "static"]
"""Mesh laws of the dynamic model: aligned meshes, or the misalignment of the static
deflection iterated with the contact (`dm.mesh_alignment`)."""
DofSet = Literal["all", "torsion"]
"""Coordinates kept in linear analyses: all six per station, or the torsion only."""
BearingLawMode = Literal["auto", "compact", "exact", "tangent", "stepwise"]
"""Bearing laws in time integration: the better native form per bearing, the compact
closed form, the full law in a Python user function, the tangent at the static state, or the
full law re-linearized at the start of every time step (native within the step)."""
MeshDampingModel = Literal["constant", "proportional", "time_varying"]
"""Mesh damping models: a constant coefficient, or one from a damping ratio
(proportional to the mean or to the time-varying mesh stiffness)."""
RunStart = Literal["static", "steady"]
"""Initial state of a time-domain run: the static equilibrium at rest at t = 0, or the
linear steady state of the run's excitations shortly before the discarded start-up ends."""
Phase = Literal["static", "dynamic", "transient"]
"""Set-ups of a built model: statics, linearization (dynamic) and time integration."""
GearHand = Literal["right", "left"]
"""Helix hand of a gear."""
ReliefShape = Literal["linear", "arc"]
"""Shape of an end relief across the face: straight, or a circular arc tangent to the
unmodified flank at the start of the relief."""
DriveRole = Literal["input", "output"]
"""The two drive stations of a gearbox."""
ResponseMethod = Literal["modal", "direct"]
"""Forced-response solution: modal superposition or the direct complex solve."""
ErpConvention = Literal["power", "eq3"]
"""ERP over time: the instantaneous plane-wave power, or the damping article's Eq. (3)
applied to v(t) (half of it)."""


def values(alias: object) -> tuple[str, ...]:
    """The allowed strings of a choice alias.

    Parameters
    ----------
    alias : typing.Literal alias
        One of this module's aliases (e.g. `HousingCoupling`).

    Returns
    -------
    tuple of str
        Its values in definition order (for `check_choice` and argparse ``choices=``).
    """
    options = get_args(alias)
    if not options or not all(isinstance(v, str) for v in options):
        raise TypeError(f"{alias!r} is not a Literal alias of strings")
    return options
