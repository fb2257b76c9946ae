"""Field checks shared by all model components.

Each check takes the value and the key path of the field (``gears.G1.teeth``),
returns the value normalised (float, int, tuple) and raises
`~drivetrain_mbs.errors.ModelError` naming that path otherwise. Nothing from
numpy or deeper ever escapes for bad input: types are checked before use.
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from .errors import ModelError

# Alternative units a user may have meant when an SI value is implausible:
# SI unit -> ((name, factor to SI), ...).
_ALTERNATIVES: dict[str, tuple[tuple[str, float], ...]] = {
    "m": (("mm", 1e-3), ("um", 1e-6), ("cm", 1e-2)),
    "rad": (("deg", math.pi / 180.0),),
    "Pa": (("MPa = N/mm^2", 1e6), ("GPa", 1e9), ("kN/mm^2", 1e9)),
    "kg/m^3": (("g/cm^3", 1e3), ("kg/mm^3", 1e9), ("t/mm^3", 1e12)),
    "N": (("kN", 1e3),),
    "N/m": (("N/mm", 1e3), ("N/um", 1e6), ("kN/mm", 1e6)),
    "N m/rad": (("N mm/rad", 1e-3), ("kN m/rad", 1e3)),
    "kg m^2": (("kg mm^2", 1e-6), ("g cm^2", 1e-7)),
    "kg": (("g", 1e-3), ("t", 1e3)),
    "rad/s": (("rpm", math.pi / 30.0),),
}

_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_+\-]*$")


def _describe(value: Any) -> str:
    if isinstance(value, str):
        return f"the text {value!r}"
    if isinstance(value, bool):
        return f"the boolean {value}"
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, (list, tuple)):
        return "a list"
    return f"{type(value).__name__} {value!r}"


def check_name(value: Any, path: str) -> str:
    """Check a component name: letters, digits, ``_``, ``+`` and ``-``.

    Parameters
    ----------
    value : Any
        Candidate name.
    path : str
        Key path for the error message.

    Returns
    -------
    str
        The name.
    """
    if not isinstance(value, str):
        raise ModelError(f"a name must be text, got {_describe(value)}", path)
    if not _NAME.match(value):
        raise ModelError(
            f"invalid name {value!r}: use letters, digits, '_', '+' or '-' "
            "(no spaces or dots; the name must not start with '+' or '-')", path)
    return value


def check_real(value: Any, path: str, *, unit: str,
               minimum: float | None = None, maximum: float | None = None,
               strict_minimum: bool = False, strict_maximum: bool = False,
               plausible: tuple[float, float] | None = None) -> float:
    """Check a finite real number with optional bounds and a plausible range.

    Parameters
    ----------
    value : Any
        Candidate value (an int or float; booleans are refused).
    path : str
        Key path for the error message.
    unit : str
        SI unit of the field, used in messages and unit-scale hints.
    minimum, maximum : float, optional
        Hard physical bounds (in ``unit``).
    strict_minimum, strict_maximum : bool, optional
        Whether the bounds exclude the bound itself.
    plausible : (float, float), optional
        Range outside which the value is almost certainly in the wrong unit
        (a module of 2.5 m); the error suggests the unit that was meant.

    Returns
    -------
    float
        The value as a Python float.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ModelError(f"must be a number ({unit}), got {_describe(value)}", path)
    x = float(value)
    if not math.isfinite(x):
        raise ModelError(f"must be a finite number ({unit}), got {x}", path)
    if minimum is not None and (x < minimum or (strict_minimum and x == minimum)):
        rel = ">" if strict_minimum else ">="
        raise ModelError(f"must be {rel} {minimum:g} {unit}, got {x:g}", path)
    if maximum is not None and (x > maximum or (strict_maximum and x == maximum)):
        rel = "<" if strict_maximum else "<="
        raise ModelError(f"must be {rel} {maximum:g} {unit}, got {x:g}", path)
    if plausible is not None and x != 0.0 and not plausible[0] <= abs(x) <= plausible[1]:
        raise ModelError(_implausible(x, unit, plausible), path)
    return x


def _implausible(x: float, unit: str, plausible: tuple[float, float]) -> str:
    msg = (f"{x:g} {unit} is outside the plausible range {plausible[0]:g} to "
           f"{plausible[1]:g} {unit}; model values are SI ({unit})")
    for name, factor in _ALTERNATIVES.get(unit, ()):
        if plausible[0] <= abs(x * factor) <= plausible[1]:
            return msg + f": did you mean {x:g} {name} = {x * factor:g} {unit}?"
    return msg


def check_int(value: Any, path: str, *, minimum: int | None = None,
              maximum: int | None = None) -> int:
    """Check an integer (booleans and floats are refused).

    Parameters
    ----------
    value : Any
        Candidate value.
    path : str
        Key path for the error message.
    minimum, maximum : int, optional
        Inclusive bounds.

    Returns
    -------
    int
        The value as a Python int.
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ModelError(f"must be a whole number, got {_describe(value)}", path)
    n = int(value)
    if minimum is not None and n < minimum:
        raise ModelError(f"must be >= {minimum}, got {n}", path)
    if maximum is not None and n > maximum:
        raise ModelError(f"must be <= {maximum}, got {n}", path)
    return n


def check_choice(value: Any, path: str, choices: Iterable[str]) -> str:
    """Check that a text value is one of ``choices``.

    Parameters
    ----------
    value : Any
        Candidate value.
    path : str
        Key path for the error message.
    choices : iterable of str
        Allowed values.

    Returns
    -------
    str
        The value.
    """
    options = tuple(choices)
    if not isinstance(value, str) or value not in options:
        allowed = ", ".join(repr(c) for c in options)
        raise ModelError(f"must be one of {allowed}, got {_describe(value)}", path)
    return value


def check_vector(value: Any, path: str, *, unit: str, length: int = 3,
                 nonzero: bool = False) -> tuple[float, ...]:
    """Check a fixed-length vector of finite numbers.

    Parameters
    ----------
    value : Any
        Candidate sequence.
    path : str
        Key path for the error message.
    unit : str
        SI unit of the components.
    length : int, optional
        Required number of components.
    nonzero : bool, optional
        Refuse the zero vector.

    Returns
    -------
    tuple of float
        The components.
    """
    seq = check_sequence(value, path)
    if len(seq) != length:
        raise ModelError(f"must have {length} components, got {len(seq)}", path)
    out = tuple(check_real(v, f"{path}[{i}]", unit=unit) for i, v in enumerate(seq))
    if nonzero and math.hypot(*out) == 0.0:
        raise ModelError("must not be the zero vector", path)
    return out


def check_sequence(value: Any, path: str) -> tuple:
    """Check a list or tuple (text and tables are refused) and return a tuple.

    Parameters
    ----------
    value : Any
        Candidate sequence.
    path : str
        Key path for the error message.

    Returns
    -------
    tuple
        The items.
    """
    if isinstance(value, (str, bytes, Mapping)) or not isinstance(value, Sequence):
        if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
            value = value.tolist()
            if isinstance(value, list):
                return tuple(value)
        raise ModelError(f"must be a list, got {_describe(value)}", path)
    return tuple(value)


def check_instance(value: Any, path: str, cls: type | tuple[type, ...], what: str) -> Any:
    """Check that ``value`` is an instance of ``cls``.

    Parameters
    ----------
    value : Any
        Candidate object.
    path : str
        Key path for the error message.
    cls : type or tuple of type
        Accepted classes.
    what : str
        Human name of the expected kind, e.g. ``"a Material"``.

    Returns
    -------
    Any
        ``value``.
    """
    if not isinstance(value, cls):
        raise ModelError(f"must be {what}, got {_describe(value)}", path)
    return value
