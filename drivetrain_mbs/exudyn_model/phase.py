"""Analysis phases of a built model and the set-up of a time integration.

One Exudyn system serves three analyses; `BuiltModel.set_phase` switches its
boundaries, loads and laws between them:

- ``"static"``: one drive end held, the operating torque on the other, bearing
  laws at zero connector stiffness (the static Newton iteration carries them);
- ``"dynamic"``: the build options' speed boundaries held, no loads, every
  bearing at its tangent about the static state (linearization);
- ``"transient"``: as ``"dynamic"`` plus the torque boundaries loaded, the
  time-integration forms of the bearing and mesh laws, the gyroscopic and shaft
  damping matrices, engine orders and the loads of a run-up (`TransientSetup`).

Annotations name `DampingSpec` (`drivetrain_mbs.analyses.damping_spec`, a higher
layer) and `BuiltModel` (whose module imports the helpers) without importing them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Phase = Literal["static", "dynamic", "transient"]
"""Analysis phase of a built model."""
PHASES: tuple[Phase, ...] = ("static", "dynamic", "transient")
"""Every `Phase`, in the order of a time run (statics first)."""


@dataclass(frozen=True)
class TransientSetup:
    """What a time integration adds to the ``"transient"`` phase.

    Parameters
    ----------
    ramp : float, optional
        Angular acceleration of the nominal input speed for a run-up (rad/s^2).
    duration : float, optional
        Simulated time of the run (s); with ``ramp`` it gives the mean speed at
        which the gyroscopic matrix is taken.
    damping : DampingSpec or None, optional
        Damping of the run; None: the components' own damping.
    """

    ramp: float = 0.0
    duration: float = 0.0
    damping: DampingSpec | None = None

    @property
    def mean_speed_increase(self) -> float:
        """Mean input speed of the run minus its start speed (rad/s)."""
        return 0.5 * self.ramp * self.duration
