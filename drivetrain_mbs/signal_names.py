"""Names of the signals of a time-domain run: one grammar, parsed and formatted here.

A signal name is ``[<prefix>:]<component>.<quantity>[.<axis>]``:

========  ===================  ===============================  ======================
kind      prefix / component   quantity                         axis
========  ===================  ===============================  ======================
gear      gear name            ``acceleration``                 ``x``, ``y``, ``z``
gear      gear name            ``bending_acceleration``         none
gear      gear name            ``speed_fluctuation``            none
mesh      mesh name            ``force`` (normal force)         none
bearing   bearing name         ``force``                        ``x``, ``y``, ``z``,
                                                                ``axial``, ``radial``
bearing   bearing name         ``stiffness`` (bearing law),     ``radial``, ``axial``,
                               ``comprehensive_stiffness``      ``tilt``, ``x``, ``y``,
                               (law in series with the bore)    ``z``
bearing   bearing name         ``bore_deformation``             ``x``, ``y``, ``z``,
                                                                ``radial``
probe     ``probe:<shaft>@<mm>``  ``u`` (displacement)          ``x``, ``y``, ``z``
housing   ``housing:<point>``  ``acceleration``                 none (normal) or x/y/z
mount     ``mount:<foot>``     ``force``                        ``x``, ``y``, ``z``
========  ===================  ===============================  ======================

Component names carry no dots (`check_name`), so a mesh force (``G1-G2.force``) and a
bearing force (``B-1.force.radial``) are told apart by the grammar, never by the
characters of the name.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import EllipsisType
from typing import Literal, get_args

from .errors import ModelError

SignalKind = Literal["gear", "mesh", "bearing", "probe", "housing", "mount"]
"""What a signal belongs to."""

_XYZ = ("x", "y", "z")
_STIFFNESS = ("radial", "axial", "tilt") + _XYZ
_GRAMMAR: dict[str, dict[str, tuple[str | None, ...]]] = {
    "gear": {"acceleration": _XYZ, "bending_acceleration": (None,),
             "speed_fluctuation": (None,)},
    "mesh": {"force": (None,)},
    "bearing": {"force": _XYZ + ("axial", "radial"),
                "stiffness": _STIFFNESS, "comprehensive_stiffness": _STIFFNESS,
                "bore_deformation": _XYZ + ("radial",)},
    "probe": {"u": _XYZ},
    "housing": {"acceleration": (None,) + _XYZ},
    "mount": {"force": _XYZ},
}
"""Kind -> quantity -> allowed axes (None: no axis part)."""
_PREFIXED = ("probe", "housing", "mount")


@dataclass(frozen=True)
class SignalName:
    """A parsed signal name.

    Parameters
    ----------
    kind : {"gear", "mesh", "bearing", "probe", "housing", "mount"}
        What the signal belongs to.
    component : str
        The gear, mesh, bearing, housing point or mount foot name; for a probe
        ``"<shaft>@<mm>"`` (its axial position in mm).
    quantity : str
        The quantity (see the module table), e.g. ``"force"``.
    axis : str or None, optional
        The component of a vector quantity (``"x"``, ``"y"``, ``"z"``, a bearing's
        ``"axial"`` or ``"radial"``), None for a scalar.

    Examples
    --------
    >>> SignalName.parse("B-1.force.radial").kind
    'bearing'
    >>> str(SignalName("mesh", "G1-G2", "force"))
    'G1-G2.force'
    """

    kind: SignalKind
    component: str
    quantity: str
    axis: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in get_args(SignalKind):
            raise ModelError(f"unknown signal kind {self.kind!r}", "signal.kind")
        if not isinstance(self.component, str) or not self.component:
            raise ModelError(f"must be a non-empty text, got {self.component!r}",
                             "signal.component")
        axes = _GRAMMAR[self.kind].get(self.quantity)
        if axes is None:
            raise ModelError(f"a {self.kind} signal has no quantity {self.quantity!r} "
                             f"(one of {', '.join(_GRAMMAR[self.kind])})", "signal.quantity")
        if self.axis not in axes:
            raise ModelError(f"{self.kind} {self.quantity} takes axis "
                             f"{' or '.join(repr(a) for a in axes)}, got {self.axis!r}",
                             "signal.axis")

    def __str__(self) -> str:
        return f"{self.owner}.{self.field}"

    @classmethod
    def parse(cls, text: str) -> SignalName:
        """Read a signal name.

        Parameters
        ----------
        text : str
            A signal name as in `drivetrain_mbs.TimeResponse.signals`.

        Returns
        -------
        SignalName
            Its parts.

        Raises
        ------
        ModelError
            If ``text`` does not follow the grammar.
        """
        if not isinstance(text, str):
            raise ModelError(f"a signal name must be text, got {text!r}", "signal")
        head, sep, rest = text.partition(":")
        kinds = (head,) if sep and head in _PREFIXED else ("gear", "mesh", "bearing")
        body = rest if sep and head in _PREFIXED else text
        for kind in kinds:
            found = _match(kind, body)
            if found is not None:
                return cls(kind, *found)
        raise ModelError(f"{text!r} is not a signal name (see drivetrain_mbs.signal_names)",
                         "signal")

    @property
    def owner(self) -> str:
        """What the signal belongs to as written in the name (``"B3"``, ``"housing:P1"``).

        Returns
        -------
        str
            The name's part before the quantity.
        """
        return f"{self.kind}:{self.component}" if self.kind in _PREFIXED else self.component

    @property
    def field(self) -> str:
        """The name's part after the owner (``"force.radial"``, ``"bending_acceleration"``).

        Returns
        -------
        str
            Quantity and axis.
        """
        return self.quantity if self.axis is None else f"{self.quantity}.{self.axis}"


def _match(kind: str, body: str) -> tuple[str, str, str | None] | None:
    """(component, quantity, axis) of ``body`` under one kind's grammar, longest tail first."""
    for quantity, axes in _GRAMMAR[kind].items():
        for axis in sorted(axes, key=lambda a: a is None):
            tail = f".{quantity}" + ("" if axis is None else f".{axis}")
            component = body[:-len(tail)]
            if body.endswith(tail) and component and (kind in _PREFIXED or "." not in component):
                return component, quantity, axis
    return None


def parse_signal(text: str) -> SignalName | None:
    """Parse a signal name, or None if it does not follow the grammar.

    Parameters
    ----------
    text : str
        Candidate signal name.

    Returns
    -------
    SignalName or None
        Its parts.
    """
    try:
        return SignalName.parse(text)
    except ModelError:
        return None


def of_kind(names: object, kind: SignalKind, quantity: str | None = None,
            axis: str | None | EllipsisType = ...) -> list[str]:
    """The names of one kind (and optionally quantity and axis), in their order.

    Parameters
    ----------
    names : iterable of str
        Signal names (e.g. ``run.signals``); names outside the grammar are skipped.
    kind : {"gear", "mesh", "bearing", "probe", "housing", "mount"}
        Kind kept.
    quantity : str or None, optional
        Quantity kept; None keeps all.
    axis : str, None or Ellipsis, optional
        Axis kept (None: scalar signals only); ``...`` (default) keeps all axes.

    Returns
    -------
    list of str
        The matching names.
    """
    out = []
    for name in names:
        parsed = parse_signal(name)
        if parsed is None or parsed.kind != kind:
            continue
        if (quantity is None or parsed.quantity == quantity) and (
                axis is ... or parsed.axis == axis):
            out.append(name)
    return out
