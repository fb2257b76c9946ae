"""Internal geometry of rolling bearings, given or estimated from catalog data.

Catalogs list bore d, outer diameter D, width B and the load ratings C and
C_0, but not the rolling elements. What is not given is estimated so that the
bearing reproduces its catalog static load rating by the definition of
ISO 76:2006 (C_0 is the load that raises the contact pressure at the most
loaded element to 4,200 MPa for ball bearings and 4,000 MPa for roller
bearings; the most loaded ball carries Q_max = 5 C_0 / (Z cos alpha),
Stribeck's factor):

- pitch diameter d_m = (d + D) / 2;
- groove conformities f_i = 0.52, f_o = 0.53: the values ISO 76 bases its
  f_0 factors on (the damping article's Table 3 confirms them: with the
  6210's and 6310's 12.7 and 19.05 mm balls, f_i + f_o - 1 = 0.05 turns its
  radial clearances into exactly its axial clearances);
- rolling-element diameter 0.30 (D - d) for balls, 0.25 (D - d) for rollers,
  to start from. Five deep-groove bearings with published internals (SKF
  6203 and 6205 of the Case Western Reserve University Bearing Data Center,
  Harris and Kotzalas's 209, the damping article's 6210 and 6310) have balls
  of 0.293-0.318 (D - d); from their catalog data the estimate gets their
  ball counts exactly (6203, 6205) or one ball more, the diameters within
  0.3 % or 3-7 % smaller and the stiffness within 0.1 % or 4-7 % high
  (`tests/test_bearing_published.py`). The roller proportion and fill are
  not yet checked against published roller internals;
- ball count from C_0 (rounded), then the ball diameter adjusted so that the
  4,200 MPa criterion gives C_0 exactly (Hertz contact, `hertz`);
- roller count from a pitch-circle fill of 80 %, then the effective roller
  length from ISO 76's roller formula C_0 = 44 (1 - D_we cos(alpha) / d_m)
  Z L_we D_we cos(alpha) (N, mm).

The estimate is uncertain by about one rolling element (a stiffness error of
some 5-10 %): give the manufacturer's internal data when you have them. With
the published internals, ISO 76's 4,200 MPa definition gives the catalog
C_0 of the five ball bearings within 6 % (the same test), which is what the
estimate rests on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

from ...errors import ModelError
from .hertz import ball_raceway_contacts

BALL_PRESSURE_C0 = 4200e6
"""ISO 76 contact pressure at the static load rating, ball bearings (Pa)."""
DEFAULT_CONFORMITY = (0.52, 0.53)
"""Inner and outer groove radius over ball diameter when not given (ISO 76 basis)."""
BALL_PROPORTION = 0.30
"""Estimated ball diameter over (D - d), before the C_0 adjustment (0.293-0.318 measured)."""
ROLLER_PROPORTION = 0.25
"""Estimated roller diameter over (D - d)."""
ROLLER_FILL = 0.80
"""Estimated fraction of the pitch circle filled by rollers."""


@dataclass(frozen=True)
class BallGeometry:
    """Internal geometry of a ball bearing (one row).

    Parameters
    ----------
    count : int
        Number of balls Z.
    diameter : float
        Ball diameter D_w (m).
    pitch_diameter : float
        Pitch diameter d_m (m).
    inner_conformity, outer_conformity : float
        Groove radius over ball diameter f_i, f_o (-).
    contact_angle : float
        Nominal contact angle alpha_0 (rad).
    estimated : tuple of str
        Names of the quantities estimated from catalog data.
    """

    count: int
    diameter: float
    pitch_diameter: float
    inner_conformity: float
    outer_conformity: float
    contact_angle: float
    estimated: tuple[str, ...] = ()

    @property
    def groove_distance(self) -> float:
        """Distance (f_i + f_o - 1) D_w between the groove curvature centres at contact (m)."""
        return (self.inner_conformity + self.outer_conformity - 1.0) * self.diameter

    def static_load_rating(self, modulus: float) -> float:
        """C_0 of this geometry by ISO 76's 4,200 MPa definition.

        Parameters
        ----------
        modulus : float
            Effective modulus E' (Pa).

        Returns
        -------
        float
            C_0 (N).
        """
        return _ball_c0(self.diameter, self.count, self.pitch_diameter, self.contact_angle,
                        self.inner_conformity, self.outer_conformity, modulus)


@dataclass(frozen=True)
class RollerGeometry:
    """Internal geometry of a roller bearing (one row).

    Parameters
    ----------
    count : int
        Number of rollers Z.
    diameter : float
        Mean roller diameter D_we (m).
    length : float
        Effective contact length L_we (m).
    pitch_diameter : float
        Pitch diameter d_m (m).
    contact_angle : float
        Contact angle alpha (rad), 0 for cylindrical rollers.
    estimated : tuple of str
        Names of the quantities estimated from catalog data.
    """

    count: int
    diameter: float
    length: float
    pitch_diameter: float
    contact_angle: float
    estimated: tuple[str, ...] = ()

    def static_load_rating(self) -> float:
        """C_0 of this geometry by ISO 76's roller formula.

        Returns
        -------
        float
            C_0 = 44 (1 - D_we cos(alpha) / d_m) Z L_we D_we cos(alpha) (N, with mm).
        """
        return _roller_c0(self.diameter, self.length, self.count, self.pitch_diameter,
                          self.contact_angle)


def _ball_c0(diameter, count, pitch, angle, f_i, f_o, modulus) -> float:
    inner, outer = ball_raceway_contacts(diameter, pitch, angle, f_i, f_o, modulus)
    q_max = min(c.load_for_pressure(BALL_PRESSURE_C0) for c in (inner, outer))
    return count * math.cos(angle) * q_max / 5.0


def _roller_c0(diameter, length, count, pitch, angle) -> float:
    gamma = diameter * math.cos(angle) / pitch
    return 44.0 * (1.0 - gamma) * count * (length * 1e3) * (diameter * 1e3) * math.cos(angle)


def _pitch(bore: float, outer: float, given: float | None) -> tuple[float, bool]:
    if given is None:
        return 0.5 * (bore + outer), True
    if not bore < given < outer:
        raise ModelError(f"pitch diameter {given * 1e3:g} mm must lie between the bore "
                         f"{bore * 1e3:g} mm and the outer diameter {outer * 1e3:g} mm",
                         "pitch_diameter")
    return given, False


def _check_section(bore, outer, pitch, diameter, count, element: str) -> None:
    name = f"{element}_diameter"
    section = 0.5 * (outer - bore)
    if diameter >= section:
        raise ModelError(f"a {element} of {diameter * 1e3:.4g} mm does not fit the ring section "
                         f"(D - d)/2 = {section * 1e3:.4g} mm", name)
    if pitch - diameter <= bore or pitch + diameter >= outer:
        raise ModelError(f"{element}s of {diameter * 1e3:.4g} mm on a {pitch * 1e3:.4g} mm pitch "
                         f"circle cut through the rings (d = {bore * 1e3:g}, "
                         f"D = {outer * 1e3:g} mm)", "pitch_diameter")
    if count < 3:
        raise ModelError(f"needs at least 3 {element}s, got {count}", f"{element}_count")
    if diameter >= pitch * math.sin(math.pi / count):
        raise ModelError(f"{count} {element}s of {diameter * 1e3:.4g} mm do not fit on the "
                         f"{pitch * 1e3:.4g} mm pitch circle", f"{element}_count")


def _check_estimated(bore, outer, pitch, diameter, count, element, estimated) -> None:
    """`_check_section`; an estimated count that does not fit blames the rating it came from."""
    try:
        _check_section(bore, outer, pitch, diameter, count, element)
    except ModelError as exc:
        if exc.path == f"{element}_count" and f"{element}_count" in estimated:
            raise ModelError(f"{exc.reason}: the static load rating asks for more {element}s "
                             "than the section holds; check C_0 or give the internal geometry",
                             "static_load_rating") from None
        raise


def ball_geometry(bore: float, outer_diameter: float, static_load_rating: float,
                  contact_angle: float, modulus: float, *, count: int | None = None,
                  diameter: float | None = None, pitch_diameter: float | None = None,
                  conformity: tuple[float | None, float | None] = (None, None)) -> BallGeometry:
    """Ball-bearing geometry from the given values, the rest estimated (see the module notes).

    Parameters
    ----------
    bore, outer_diameter : float
        Catalog bore d and outer diameter D (m).
    static_load_rating : float
        Catalog C_0 (N).
    contact_angle : float
        Nominal contact angle (rad).
    modulus : float
        Effective modulus E' (Pa).
    count : int, optional
        Number of balls.
    diameter : float, optional
        Ball diameter (m).
    pitch_diameter : float, optional
        Pitch diameter (m).
    conformity : (float or None, float or None), optional
        Inner and outer groove conformity.

    Returns
    -------
    BallGeometry
        The geometry, with the estimated names listed.
    """
    pitch, guessed_pitch = _pitch(bore, outer_diameter, pitch_diameter)
    f_i = DEFAULT_CONFORMITY[0] if conformity[0] is None else conformity[0]
    f_o = DEFAULT_CONFORMITY[1] if conformity[1] is None else conformity[1]
    estimated = ["pitch_diameter"] if guessed_pitch else []
    estimated += [n for n, v in zip(("inner_conformity", "outer_conformity"), conformity)
                  if v is None]

    def c0(d: float, z: float) -> float:
        return _ball_c0(d, z, pitch, contact_angle, f_i, f_o, modulus)

    section = 0.5 * (outer_diameter - bore)
    if diameter is None:
        if count is None:
            guess = min(BALL_PROPORTION * (outer_diameter - bore), 0.9 * section)
            count = max(3, round(static_load_rating / c0(guess, 1.0)))
            estimated.append("ball_count")
        diameter = _solve_size(lambda d: c0(d, count) - static_load_rating, section,
                               "static_load_rating", "ball")
        estimated.append("ball_diameter")
    elif count is None:
        count = max(3, round(static_load_rating / c0(diameter, 1.0)))
        estimated.append("ball_count")
    _check_estimated(bore, outer_diameter, pitch, diameter, count, "ball", estimated)
    return BallGeometry(count, diameter, pitch, f_i, f_o, contact_angle, tuple(estimated))


def _solve_size(residual, section: float, path: str, element: str) -> float:
    """Element diameter in (0, section) where ``residual`` changes sign."""
    lo, hi = 0.02 * section, 0.999 * section
    if residual(hi) < 0.0:
        raise ModelError(f"no {element} size that fits the ring section reaches this static "
                         "load rating: check C_0 and the dimensions", path)
    if residual(lo) > 0.0:
        raise ModelError(f"the static load rating is implausibly small for these dimensions "
                         f"({element}s below 2 % of the section would carry it)", path)
    return brentq(residual, lo, hi, xtol=1e-12, rtol=1e-12)


def roller_geometry(bore: float, outer_diameter: float, width: float,
                    static_load_rating: float, contact_angle: float, *,
                    count: int | None = None, diameter: float | None = None,
                    length: float | None = None,
                    pitch_diameter: float | None = None) -> RollerGeometry:
    """Roller-bearing geometry from the given values, the rest estimated (see the module notes).

    Parameters
    ----------
    bore, outer_diameter : float
        Catalog bore d and outer diameter D (m).
    width : float
        Catalog width B (m); bounds the roller length.
    static_load_rating : float
        Catalog C_0 (N).
    contact_angle : float
        Contact angle (rad).
    count : int, optional
        Number of rollers.
    diameter : float, optional
        Mean roller diameter (m).
    length : float, optional
        Effective roller length (m).
    pitch_diameter : float, optional
        Pitch diameter (m).

    Returns
    -------
    RollerGeometry
        The geometry, with the estimated names listed.
    """
    pitch, guessed_pitch = _pitch(bore, outer_diameter, pitch_diameter)
    estimated = ["pitch_diameter"] if guessed_pitch else []
    if diameter is None:
        diameter = ROLLER_PROPORTION * (outer_diameter - bore)
        estimated.append("roller_diameter")
    if count is None:
        if length is None:
            count = max(3, round(ROLLER_FILL * math.pi * pitch / diameter))
        else:
            unit = _roller_c0(diameter, length, 1, pitch, contact_angle)
            count = max(3, round(static_load_rating / unit))
        estimated.append("roller_count")
    if length is None:
        length = static_load_rating / _roller_c0(diameter, 1.0, count, pitch, contact_angle)
        estimated.append("roller_length")
        if length > width:
            raise ModelError(f"C_0 = {static_load_rating / 1e3:g} kN needs {count} rollers of "
                             f"{length * 1e3:.3g} mm, longer than the width {width * 1e3:g} mm: "
                             "check C_0 or give the roller geometry", "static_load_rating")
    elif length > width:
        raise ModelError(f"a roller length of {length * 1e3:.4g} mm exceeds the width "
                         f"{width * 1e3:g} mm", "roller_length")
    _check_estimated(bore, outer_diameter, pitch, diameter, count, "roller", estimated)
    return RollerGeometry(count, diameter, length, pitch, contact_angle, tuple(estimated))
