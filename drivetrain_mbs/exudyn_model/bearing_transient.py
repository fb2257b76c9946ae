"""Nonlinear bearing laws in time integration (`BuildOptions.bearing_laws`).

Rolling-bearing and data laws are not constant; in time integration their
connectors can carry

- ``"auto"`` (default): per bearing the better of ``"compact"`` and
  ``"tangent"``, judged by `BearingStiffness.compact_error` over load cases around
  the static load (0.8-1.25 times it, +-2 um, +-0.1 mrad): the largest diagonal
  stiffness error, a case the form cannot carry counting as failed. The power-law
  channels follow ball bearings' radial load well, but a strongly coupled bearing
  (tapered roller, angular contact at speed) can be worse off with them than with
  its tangent (measured on the EV axle's B7: 74 % and no equilibrium at half the
  load, against 7 % for the tangent). The choice and both errors are in
  ``model.bearing_law_choice``; a warning names a bearing neither form follows
  within 50 % (use ``"exact"`` there for large load swings);
- ``"compact"``: the law's compact closed form (`law.compact`, power
  laws with gaps per direction, fitted at the static displacement so that it is
  exact there) as an Exudyn symbolic user function, evaluated natively every
  Newton iteration;
- ``"exact"``: the full law through a Python user function (the reference; each
  call runs the element-load solve in the compiled kernels: about 0.9 ms per step
  for the EV axle's eight bearings against 0.1 ms with native forms,
  ``benchmarks/bearing_speed.py``); in a run-up at the shaft's instantaneous speed
  (`bearing_speeds`), where the native forms below keep the start speed (in a
  run-up their linearization error dominates the speed effect:
  docs/exudyn_model.md);
- ``"tangent"``: the law linearized at the static displacement, f = f_s + K_t (u - u_s)
  (a linear spring that keeps the static preload), natively;
- ``"stepwise"``: the full law re-linearized at the start of every time step,
  f = f(u_n) + K_t(u_n) (u - u_n) with u_n the bearing displacement the step starts
  from, as the native connector's stiffness and offset (`stepwise_update`): one law
  evaluation per bearing and step and no Python in the Newton iterations. The offset
  makes the force exact at u_n for the stiffness the connector has; the stiffness is
  set again only where the tangent has changed by more than `STIFFNESS_UPDATE`. The
  force is off by the law's curvature (and the tangent's change since it was set)
  times the motion within one step; `tests/test_series_jit.py` holds a run to the
  ``"exact"`` one.
  With the compiled series solve (`series_jit`) this is the real-time comprehensive
  stiffness of the per-bore series coupling (``benchmarks/housing_transient.py``
  prints its cost against ``"tangent"``).

Constant laws stay native spring-dampers in every mode.
"""

from __future__ import annotations

import inspect
import warnings
from collections.abc import Callable

import exudyn as exu
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction

from ..components.bearings.bearing import BearingStiffness
from ..components.bearings.compact_bearing import CompactStiffness
from .laws import BEARING_TO_MODEL, bearing_user_function
from .registry import Part


def transient_functions(model: BuiltModel, name: str, part: Part, law: BearingStiffness,
                        displacement5: np.ndarray) -> object:
    """The spring user function of one bearing for the model's ``bearing_laws`` mode.

    Parameters
    ----------
    model : BuiltModel
        The model (its connector damping is already set for the phase).
    name : str
        Bearing name.
    part : Part
        The bearing's registry entry.
    law : BearingStiffness
        The bearing's law.
    displacement5 : numpy.ndarray
        Static displacement in the law frame (m, rad).

    Returns
    -------
    object
        A user function for ``springForceTorqueUserFunction``.
    """
    mode = model.options.bearing_laws
    speed = part.extra["speed"]
    damping = np.asarray(model.mbs.GetObjectParameter(part.item, "damping"), dtype=float)
    if mode == "exact":   # follows the shaft speed of a run-up
        return bearing_user_function(law, speed, damping, shaft_acceleration(model, name))
    if mode == "stepwise":  # a native linear connector, updated by `stepwise_update`
        return 0

    def create():
        if mode == "auto":
            native, choice = _better_native_law(name, law, speed, displacement5)
            model.record_bearing_law_choice(name, choice)
        else:
            native = _native_law(law, mode, speed, displacement5)
        return _symbolic(model, part, native, damping)
    return model.cached_user_function(("bearing", name, damping.tobytes(), mode), create)


def shaft_acceleration(model: BuiltModel, name: str) -> float:
    """Angular acceleration of a bearing's shaft in the model's current run-up (rad/s^2).

    Parameters
    ----------
    model : BuiltModel
        The model (its `TransientSetup` ramp: the input speed's rate).
    name : str
        Bearing name.

    Returns
    -------
    float
        Speed ratio of the shaft times the input's angular acceleration; the
        bearing's speed at time t is ``part.extra["speed"] + this * t``.
    """
    shaft = model.box.bearings[name].shaft
    return float(model.transient_setup.ramp * model.box.topology.speed_ratio[shaft])


def bearing_speeds(model: BuiltModel, name: str, time: np.ndarray) -> np.ndarray:
    """A bearing's shaft speed at the times of a run, as its exact law sees it (rad/s).

    Parameters
    ----------
    model : BuiltModel
        The model that ran.
    name : str
        Bearing name.
    time : numpy.ndarray
        Times of the run (s).

    Returns
    -------
    numpy.ndarray
        Speed at each time (rad/s).
    """
    speed = model.registry.bearings[name].extra["speed"]
    return speed + shaft_acceleration(model, name) * np.asarray(time, dtype=float)


STIFFNESS_UPDATE = 1e-3
"""Change of a bearing's law tangent since it was last set as its connector's stiffness above
which `stepwise_update` sets it again: the largest |K_ij - Kc_ij| / sqrt(Kc_ii Kc_jj) (each
entry against its directions' own stiffness). Below it only the offset is updated, which keeps
the force exact at the step start for any stiffness set; the stale tangent only acts on the
motion within the step (its effect on the EV axle's loads: docs/housing_coupling.md)."""


def stepwise_update(model: BuiltModel, start: dict[str, np.ndarray]) -> Callable[[float], None]:
    """The per-step update of ``bearing_laws="stepwise"``: each bearing's law evaluated at its
    current displacement u_n and carried by its connector's stiffness and offset.

    With Kc the connector's stiffness, the offset o = u_n + Kc^+ f(u_n) on the directions Kc
    carries makes the connector carry Kc (u - o) = Kc (u - u_n) - f(u_n), the law's reaction
    f(u_n) in the connector's sign at u_n for any Kc. Kc is the law's tangent K_t(u_n) when
    it was last set; it is set again where K_t has changed by more than `STIFFNESS_UPDATE`
    or carries other directions.

    Parameters
    ----------
    model : BuiltModel
        The model (transient phase set up).
    start : dict of str to numpy.ndarray
        Bearings updated and the displacement (law frame, m, rad) each connector is
        linearized at before the first step (the static one; the run's initial
        accelerations are computed with it).

    Returns
    -------
    callable
        ``update(t)``; its ``stiffness_updates()`` counts the stiffnesses set so far.
    """
    from ..components.bearings import series_jit  # local: imports numba, for "stepwise" only
    mbs, index = model.mbs, np.array(BEARING_TO_MODEL, dtype=np.int64)
    entries = [(model.registry.bearings[n].item, _law_evaluation(model.box.bearings[n].stiffness,
                                                                 model.registry.bearings[n]),
                np.zeros((5, 5)), np.zeros((6, 6)), np.zeros(6)) for n in start]
    displacement = exu.OutputVariableType.DisplacementLocal
    rotation = exu.OutputVariableType.Rotation
    get, put = mbs.GetObjectOutput, mbs.SetObjectParameter
    connector = series_jit.stepwise_connector
    count = [0]

    def linearize(entry, u5: np.ndarray) -> None:
        item, evaluate, k_set, k6, offset6 = entry
        force, k = evaluate(u5)
        if connector(u5, force, k, k_set, index, k6, offset6, STIFFNESS_UPDATE):
            put(item, "stiffness", k6.tolist())  # lists convert fastest
            count[0] += 1
        put(item, "offset", offset6.tolist())

    def update(t: float) -> None:
        for entry in entries:
            u, r = get(entry[0], displacement), get(entry[0], rotation)
            linearize(entry, np.array((u[1], u[2], u[0], r[1], r[2])))

    for entry, u5 in zip(entries, start.values()):  # k_set zero: every stiffness is set
        linearize(entry, np.asarray(u5, dtype=float))
    update.stiffness_updates = lambda: count[0]
    return update


def _law_evaluation(law: BearingStiffness, part: Part) -> Callable:
    """u5 -> (forces, tangent) of a law at its bearing's speed (`SeriesStiffness.linearization`,
    whose solve ends earlier; `forces_and_stiffness` in one evaluation where the law has it)."""
    speed = part.extra["speed"]
    linearization = getattr(law, "linearization", None)
    if linearization is not None:
        return lambda u5: linearization(u5, speed)[:2]
    both = getattr(law, "forces_and_stiffness", None)
    if both is not None:
        return lambda u5: both(u5, speed)
    return lambda u5: (law.forces(u5, speed), law.stiffness_matrix(u5, speed))


WARN_ERROR = 0.5
"""Stiffness error of the better native form above which ``"auto"`` warns (fraction)."""


def _better_native_law(name: str, law, speed: float, u5: np.ndarray) -> tuple:
    """The compact or the tangent form, whichever follows the law better near the static load,
    and the choice with both forms' errors (``{"law": ..., "compact": e, "tangent": e}``)."""
    forms, errors = {}, {}
    for mode in ("compact", "tangent"):
        try:
            forms[mode] = _native_law(law, mode, speed, u5)
            errors[mode] = _form_error(law, forms[mode], speed)
        except (ValueError, ArithmeticError, RuntimeError):   # ModelError, SolverError
            errors[mode] = float("inf")
    # the tangent on a tie; a form that could not be built is never chosen
    choice = min(forms, key=lambda m: (errors[m], m != "tangent"))
    if errors[choice] > WARN_ERROR:
        warnings.warn(f"bearing {name}: neither native form follows its law within "
                      f"{WARN_ERROR:.0%} around the static load (compact "
                      f"{errors['compact']:.0%}, tangent {errors['tangent']:.0%}); "
                      "BuildOptions(bearing_laws='exact') evaluates the full law",
                      stacklevel=6)  # BuiltModel.set_phase
    return forms[choice], {"law": choice, **errors}


NEAR_CASES = ("0.8 x", "1 x", "1.2 x", "operating +")
"""Load cases of `stiffness_law.reference_cases` that judge a native form: 0.8-1.25 times the
static load and the vibration amplitudes about it (not the torque-range cases 0.5 and 1.5)."""


def _form_error(law, native, speed: float) -> float:
    """Largest diagonal-stiffness error of a native form over the `NEAR_CASES` about its
    operating load; infinite if it cannot carry one of them."""
    report = law.compact_error(speed, compact=native)
    near = np.array([label.startswith(NEAR_CASES) for label in report.labels])
    if not near.any():
        return float("inf")
    if not np.all(np.isfinite(report.displacement_error[near])):
        return float("inf")
    return float(np.max(report.stiffness_error[near]))


def _native_law(law, mode: str, speed: float, u5: np.ndarray):
    """The compact form fitted at the static displacement, or the law linearized there."""
    if mode == "tangent":
        k = law.stiffness_matrix(u5, speed)
        force = law.forces(u5, speed)
        return CompactStiffness(matrix=tuple(tuple(float(v) for v in row) for row in k),
                                offset=tuple(float(v) for v in force),
                                origin=tuple(float(v) for v in u5), speed=speed,
                                reference=tuple(float(-v) for v in force))
    if _takes_displacement(law):
        return law.compact(speed, displacement=u5)
    return law.compact(speed)


def _takes_displacement(law) -> bool:
    return "displacement" in inspect.signature(law.compact).parameters


def _symbolic(model, part, compact, damping: np.ndarray):
    """Native symbolic user function: damping D v plus the compact law's reaction."""
    sym = exu.symbolic
    idx = list(BEARING_TO_MODEL)

    def force(mbs, t, item, displacement, rotation, velocity, angularVelocity, stiffness,
              damping_arg, rotJ0, rotJ1, offset):
        u6 = [displacement[0], displacement[1], displacement[2],
              rotation[0], rotation[1], rotation[2]]
        v6 = [velocity[0], velocity[1], velocity[2],
              angularVelocity[0], angularVelocity[1], angularVelocity[2]]
        out = []
        for i in range(6):
            terms = [damping[i, j] * v6[j] for j in range(6) if damping[i, j] != 0.0]
            total = sym.Real(0.0)
            for term in terms:
                total = total + term
            out.append(total)
        reaction = compact.expression([u6[i] for i in idx], sym)
        for k, i in enumerate(idx):
            out[i] = out[i] - reaction[k]
        return out

    return CreateSymbolicUserFunction(model.mbs, force, "springForceTorqueUserFunction",
                                      part.item)
