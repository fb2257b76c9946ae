"""Periodic steady state of a time integration from the frequency domain.

A run from the static equilibrium at rest spends its first tenth of a second or more
in a start-up vibration that is then discarded. `steady_state` gives instead the state
(coordinates and velocities) at a start time ``t0`` of the steady response of the
model's linearization about the static state, in the time-integration phase of the
same model, to every periodic excitation of the run:

- the engine orders: the input torque's harmonics a_n cos(n Omega t + p_n) on the input
  torsion coordinate;
- each nonlinear mesh law's harmonics at the static mesh compression:
  F(phi) = k(phi) (delta_s - e(phi)) minus its mean, phi the mesh angle, on the
  mesh's auxiliary coordinate (`MeshLaw`; the mesh damping does not act at rest).

For each harmonic at w: (K - w^2 M + i w D) X = f in the null space of the
constraints (held drive speeds, the mesh coordinates' couplings), M, K, D the
linearization of the time-integration phase with the mesh laws at their mean
stiffness and damping. Superposed, q(t0) = q_s + Re sum X e^(i w t0),
v(t0) = Re sum i w X e^(i w t0). What the linearization misses (the parametric
terms of the time-varying mesh stiffness, nonlinear bearings) starts as a small
transient that decays (measured in docs/housing_coupling.md).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import exudyn as exu
import numpy as np
from scipy.linalg import null_space

from .damping import damped_law
from .settings import solver_settings

FORCE_SAMPLES = 256
"""Samples per mesh period for the harmonics of a mesh law's force (-); the laws carry
8 harmonics by default, so their products are resolved exactly."""


@dataclass(frozen=True)
class SteadyState:
    """Initial state of a run started in the steady state.

    Attributes
    ----------
    time : float
        Start time t0 (s).
    coordinates : numpy.ndarray
        ODE2 coordinates at t0 (m, rad).
    velocities : numpy.ndarray
        Their rates at t0 (m/s, rad/s).
    harmonics : int
        Number of harmonic excitations superposed (-).
    """

    time: float
    coordinates: np.ndarray
    velocities: np.ndarray
    harmonics: int


def steady_state(model: BuiltModel, t0: float) -> SteadyState:
    """The linear steady state at time t0 of a model in its transient phase.

    Parameters
    ----------
    model : BuiltModel
        The model, static solution solved and the transient phase set (constant
        speed: no run-up).
    t0 : float
        Start time (s).

    Returns
    -------
    SteadyState
        Coordinates and velocities at t0.
    """
    m, k, d, basis = _linearized(model)
    m, k, d = (basis.T @ a @ basis for a in (m, k, d))  # on the constraints' null space
    q0 = np.array(model.static_solution.coordinates, dtype=float)
    v0 = np.zeros_like(q0)
    loads = _engine_loads(model, q0.size) + _mesh_loads(model, q0.size)
    for w, f in loads:
        x = basis @ np.linalg.solve(k - w * w * m + 1j * w * d, basis.T @ f) * np.exp(1j * w * t0)
        q0 += x.real
        v0 += (1j * w * x).real
    return SteadyState(float(t0), q0, v0, len(loads))


def _linearized(model):
    """(M, K, D, null-space basis of the constraints) of the transient phase, mesh laws
    at their mean stiffness and damping."""
    springs = {n: e for n, e in model.registry.meshes.items() if e.spring is not None}
    saved = {}
    spec = model.transient_setup.damping
    for name, entry in springs.items():
        saved[name] = (model.mbs.GetObjectParameter(entry.spring, "springForceUserFunction"),
                       model.mbs.GetObjectParameter(entry.spring, "damping"))
        law = damped_law(model, name, entry.law, spec)
        model.mbs.SetObjectParameter(entry.spring, "springForceUserFunction", 0)
        model.mbs.SetObjectParameter(entry.spring, "damping", float(law.damping))
    try:
        model.mbs.systemData.SetODE2Coordinates(list(model.static_solution.coordinates),
                                               exu.ConfigurationType.Initial)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            m, k, d, c = exu.ComputeLinearizedSystem(
                model.mbs, solver_settings(model.n_coordinates),
                returnConstraintJacobian=True)[:4]
    finally:
        for name, (function, damping) in saved.items():
            model.mbs.SetObjectParameter(springs[name].spring, "springForceUserFunction",
                                         function)
            model.mbs.SetObjectParameter(springs[name].spring, "damping", damping)
    n = np.asarray(m).shape[0]
    c = np.asarray(c, dtype=float)
    if c.size == 0:
        return np.asarray(m), np.asarray(k), np.asarray(d), np.eye(n)
    c = c.T if c.shape[0] == n else c  # Exudyn: (ODE2, AE); C q = 0 takes (AE, ODE2)
    basis = null_space(c)
    return np.asarray(m), np.asarray(k), np.asarray(d), basis


def _engine_loads(model, n: int) -> list:
    """(w, complex load vector) of each engine order on the input torsion coordinate."""
    drive = model.registry.drives["input"]
    excitation = model.operating.excitation
    if excitation is None or drive.boundary != "torque":
        return []
    i = model.coordinate_index(drive.station) + 3
    direction = model.registry.shafts[drive.station.shaft].direction
    loads = []
    for order, amplitude, phase in zip(excitation.orders, excitation.amplitudes,
                                       excitation.phases):
        f = np.zeros(n, dtype=complex)
        f[i] = direction * amplitude * np.exp(1j * phase)
        loads.append((order * model.operating.input_speed, f))
    return loads


def _mesh_loads(model, n: int) -> list:
    """(w, complex load vector) of each harmonic of every nonlinear mesh law's force at
    the static compression, on the mesh's auxiliary coordinate."""
    loads = []
    spec = model.transient_setup.damping
    q_s = model.static_solution.coordinates
    for name, entry in model.registry.meshes.items():
        if entry.spring is None or entry.coordinate_node is None:
            continue
        law = damped_law(model, name, entry.law, spec)
        i = int(model.mbs.GetNodeODE2Index(entry.coordinate_node))
        delta = float(q_s[i])
        phi = 2.0 * np.pi * np.arange(FORCE_SAMPLES) / FORCE_SAMPLES
        force = law.stiffness_at(phi) * (delta - law.ste_at(phi))
        spectrum = np.fft.rfft(force) / FORCE_SAMPLES
        for h in range(1, FORCE_SAMPLES // 2):
            if abs(spectrum[h]) <= 1e-12 * abs(spectrum[0]):
                continue
            f = np.zeros(n, dtype=complex)
            f[i] = -2.0 * spectrum[h] * np.exp(1j * h * law.phase)
            loads.append((h * law.mesh_frequency, f))
    return loads
