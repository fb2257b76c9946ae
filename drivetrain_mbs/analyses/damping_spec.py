"""Damping added to the linearized gearbox for frequency-domain analyses.

Sources (the damping article, "Damping Model"):

- shaft material damping, Kelvin-Voigt sigma = E (eps + k_w eps'): a damping
  matrix k_w K_s of the shaft elements, with separate k_w for bending, torsion
  and axial deformation (in harmonic motion the complex stiffness
  K_s (1 + i omega k_w));
- mesh damping along the line of action (`drivetrain_mbs.MeshDamping` models or
  a coefficient);
- bearing viscous damping, six components (`BearingDamping`, presets D1-D4);
- optionally a modal damping ratio on every mode.

The default `DampingSpec()` is the article's typical values: shaft k_w = 1e-5 s,
mesh 1,000 N s/m (the middle of its 1e2-1e4 N s/m range and its damped
analysis), bearings 10 N s/m and 1 N m s/rad in every direction (its "Typical
values" of the bearing damping model, which is Table 5's case D4). The article's
damped response analysis (Figures 11-13) takes bearing case D3 instead: that is
``article_cases()["combined"]``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.validation import check_instance, check_real
from ..components.bearings.bearing import BearingDamping
from ..components.gearing.mesh_damping import MeshDamping, mesh_damping
from ..errors import ModelError

if TYPE_CHECKING:
    from .linearization import Linearization


@dataclass(frozen=True)
class DampingSpec:
    """Damping of shafts, meshes and bearings, and an optional modal ratio.

    Parameters
    ----------
    shaft : float or (float, float, float), optional
        Kelvin-Voigt coefficient k_w of the shafts (s), one value or
        (bending, torsion, axial).
    mesh : float or MeshDamping or None, optional
        Mesh damping: a constant coefficient (N s/m) for every mesh, a
        `MeshDamping` model applied to every mesh, or None for each pair's own
        ``damping`` (none if unset).
    bearing : BearingDamping or str or None, optional
        Viscous damping of every bearing, or a preset name ``"D1"``-``"D4"``;
        None for each bearing's own ``damping`` (none if unset).
    modal_ratio : float, optional
        Damping ratio added to every mode (-).
    housing : bool, optional
        Include a flexible housing's own damping (`ReducedHousing.damping`).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> dm.DampingSpec().shaft, dm.DampingSpec.none().mesh
    ((1e-05, 1e-05, 1e-05), 0.0)
    """

    shaft: tuple[float, float, float] = (1e-5, 1e-5, 1e-5)
    mesh: object = 1000.0
    bearing: object = "D4"
    modal_ratio: float = 0.0
    housing: bool = True

    def __post_init__(self) -> None:
        shaft = self.shaft
        if isinstance(shaft, (int, float)) and not isinstance(shaft, bool):
            shaft = (shaft,) * 3
        if not isinstance(shaft, (tuple, list)) or len(shaft) != 3:
            raise ModelError("must be one k_w or (bending, torsion, axial) (s)", "damping.shaft")
        object.__setattr__(self, "shaft", tuple(
            check_real(v, f"damping.shaft[{i}]", unit="s", minimum=0.0, plausible=(1e-9, 1e-2))
            for i, v in enumerate(shaft)))
        if isinstance(self.mesh, (int, float)) and not isinstance(self.mesh, bool):
            object.__setattr__(self, "mesh", check_real(self.mesh, "damping.mesh", unit="N s/m",
                                                        minimum=0.0, plausible=(1.0, 1e6)))
        elif self.mesh is not None:
            check_instance(self.mesh, "damping.mesh", MeshDamping, "a coefficient or a MeshDamping")
        if isinstance(self.bearing, str):
            object.__setattr__(self, "bearing", BearingDamping.preset(self.bearing))
        elif self.bearing is not None:
            check_instance(self.bearing, "damping.bearing", BearingDamping,
                           "a BearingDamping or a preset name")
        object.__setattr__(self, "modal_ratio", check_real(
            self.modal_ratio, "damping.modal_ratio", unit="-", minimum=0.0, maximum=1.0))
        if not isinstance(self.housing, bool):
            raise ModelError(f"must be true or false, got {self.housing!r}", "damping.housing")

    @classmethod
    def none(cls) -> "DampingSpec":
        """No damping at all (the undamped case).

        Returns
        -------
        DampingSpec
            Zero shaft, mesh, bearing, modal and housing damping.
        """
        return cls(shaft=0.0, mesh=0.0, bearing=BearingDamping((0.0,) * 3, (0.0,) * 3),
                   housing=False)

    def matrix(self, lin: Linearization) -> np.ndarray:
        """The viscous damping matrix of this specification on a linearization.

        Parameters
        ----------
        lin : Linearization
            The linear model.

        Returns
        -------
        numpy.ndarray, shape (lin.size, lin.size)
            D (N s/m, N m s/rad) without the modal part (see `modal_ratio`).
        """
        model = lin.model
        n = model.n_coordinates
        d = np.zeros((n, n))
        for k_w, group in zip(self.shaft, ("bending", "torsion", "axial")):
            if k_w:
                d += k_w * model.shaft_stiffness(group)
        for name, pair in model.box.meshes.items():
            c = _mesh_coefficient(self.mesh, pair, lin)
            if c:
                row = model.mesh_vector(name)
                d += c * np.outer(row, row)
        for name, bearing in model.box.bearings.items():
            spec = self.bearing if self.bearing is not None else bearing.damping
            d_b = model.bearing_damping(name, spec, housing=self.housing)[1]
            if np.any(d_b):        # none, or per bore the bore's damper alone
                idx, block = model.place_bearing_block(name, d_b)
                d[np.ix_(idx, idx)] += block
        if self.housing and model.registry.housing is not None:
            h = model.housing_selector()
            d += h.T @ model.registry.housing.housing.damping_matrix() @ h
        return d[np.ix_(lin.free, lin.free)]


def _mesh_coefficient(spec, pair, lin) -> float:
    """Mean mesh damping coefficient of one pair under a specification (N s/m)."""
    if isinstance(spec, float):
        return spec
    model = spec if spec is not None else pair.damping
    if model is None:
        return 0.0
    torque = abs(lin.model.state.meshes[pair.name].torque_a)
    return float(mesh_damping(pair, model, torque=torque or None, points=90).mean)


_ZERO_BEARING = BearingDamping((0.0,) * 3, (0.0,) * 3)


def article_cases() -> dict[str, DampingSpec]:
    """The damping article's twelve cases: undamped, three shaft, three mesh, four bearing
    levels and the combination (shaft 1e-5 s, mesh 1,000 N s/m, bearings D3).

    The article names the top shaft level (1e-5 s) and the mesh levels (500, 1,000,
    2,000 N s/m); the two lower shaft levels (1e-7 and 1e-6 s) are this library's
    choice.

    Returns
    -------
    dict
        Case name -> DampingSpec, the undamped case first.
    """
    none = dict(shaft=0.0, mesh=0.0, bearing=_ZERO_BEARING)
    cases = {"undamped": DampingSpec.none()}
    for k_w in (1e-7, 1e-6, 1e-5):
        cases[f"shaft {k_w:g} s"] = DampingSpec(**dict(none, shaft=k_w))
    for c in (500.0, 1000.0, 2000.0):
        cases[f"mesh {c:g} N s/m"] = DampingSpec(**dict(none, mesh=c))
    for preset in ("D1", "D2", "D3", "D4"):
        cases[f"bearing {preset}"] = DampingSpec(**dict(none, bearing=preset))
    cases["combined"] = DampingSpec(shaft=1e-5, mesh=1000.0, bearing="D3")
    return cases
