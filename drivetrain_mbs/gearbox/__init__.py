"""The gearbox: a validated assembly of shafts, gears, meshes and bearings.

`Gearbox` is defined here; its topology checks are in `checks` and `topology`,
the static operating state (speeds, mesh forces) in `operating_state`, the TOML
model files in `model_file` and the readable summary in `summary`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from drivetrain_base.validation import check_choice, check_instance, check_name, check_sequence
from ..components.bearings.bearing import Bearing
from ..components.excitation import OperatingPoint
from ..components.gearing.gear import Gear
from ..components.gearing.gear_pair import GearPair
from ..components.mounts import HousingMounts
from ..components.shaft import Disk, Shaft
from ..errors import ModelError
from drivetrain_base.namemap import NameMap
from ..plotting import plot_layout
from .checks import check_gearbox
from .model_file import gearbox_fields, read_model_file, save_gearbox
from .operating_state import OperatingState, compute_operating_state
from .summary import describe
from .topology import Topology

HOUSING_COUPLINGS = ("rigid", "series", "flexible")
"""Housing couplings available in this version (``series`` and ``flexible``
arrive with the reduced housing models)."""


def _name_map(items, section: str, cls: type) -> NameMap:
    if isinstance(items, NameMap):
        items = tuple(items.values())
    elif hasattr(items, "values") and callable(items.values):
        mapping = items
        for key, value in mapping.items():
            obj_name = getattr(value, "name", None)
            if key != obj_name:
                raise ModelError(f"key {key!r} differs from the component's name {obj_name!r}",
                                 f"{section}.{key}")
        items = tuple(mapping.values())
    seq = check_sequence(items, section)
    out: dict[str, object] = {}
    for i, obj in enumerate(seq):
        check_instance(obj, f"{section}[{i}]", cls, f"a {cls.__name__}")
        if obj.name in out:
            raise ModelError(f"the name {obj.name!r} is used twice", f"{section}.{obj.name}")
        out[obj.name] = obj
    return NameMap(out.items())


@dataclass(frozen=True, eq=True)
class Gearbox:
    """A gearbox description: shafts with gears, disks and bearings, and meshes.

    Construction checks the whole description (see `check_gearbox`): names,
    references, placement of every component on its shaft, mesh geometry
    (parallel axes at the pair's center distance, overlapping faces), bearing
    support of every shaft, and one torque path from input to output.

    Parameters
    ----------
    shafts : sequence or mapping of Shaft
        The shafts.
    gears : sequence or mapping of Gear
        The gears; each names its shaft.
    meshes : sequence or mapping of GearPair
        Gear pairs in mesh, named ``"<gear_a>-<gear_b>"``.
    bearings : sequence or mapping of Bearing
        The bearings; each names its shaft.
    disks : sequence or mapping of Disk, optional
        Further rigid bodies on the shafts.
    input_shaft : str or None, optional
        Shaft driven by the input torque; may be omitted for a single shaft.
    output_shaft : str or None, optional
        Shaft delivering the output; may be omitted for a single shaft. With several
        shafts it must differ from ``input_shaft``.
    housing : {"rigid", "series", "flexible"}, optional
        Default housing coupling of the bearings (see `BuildOptions.housing`);
        ``"series"`` and ``"flexible"`` need a ``housing_model``.
    name : str, optional
        Model name.
    description : str, optional
        Free text: source, assumptions.
    operating : OperatingPoint or None, optional
        Nominal operating point of the model.
    housing_model : str or None, optional
        Elastic housing for the bearings' bores: a `housing_models.catalog` name
        or the path of a housing file (`ReducedHousing.save`); every bearing's
        `Bearing.bore_name` must be one of its bores, centred on the bearing.
    housing_mounts : HousingMounts or None, optional
        Elastic mounts of the housing model's feet; None (default) grounds the
        feet. They act in the ``"flexible"`` coupling (the housing then also moves
        as a rigid body); ``"rigid"`` and ``"series"`` keep the housing grounded.

    Attributes
    ----------
    shafts, gears, meshes, bearings, disks : NameMap
        Components by name.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> box = dm.examples.ev_two_stage()
    >>> list(box.meshes), box.torque_path
    (['G1-G2', 'G3-G4'], ('input', 'intermediate', 'output'))
    """

    shafts: NameMap[Shaft]
    gears: NameMap[Gear]
    meshes: NameMap[GearPair]
    bearings: NameMap[Bearing]
    disks: NameMap[Disk] = ()
    input_shaft: str | None = None
    output_shaft: str | None = None
    housing: str = "rigid"
    name: str = "gearbox"
    description: str = ""
    operating: OperatingPoint | None = None
    housing_model: str | None = None
    housing_mounts: HousingMounts | None = None

    def __post_init__(self) -> None:
        for section, cls in (("shafts", Shaft), ("gears", Gear), ("meshes", GearPair),
                             ("bearings", Bearing), ("disks", Disk)):
            object.__setattr__(self, section, _name_map(getattr(self, section), section, cls))
        check_name(self.name, "name")
        for key in ("input_shaft", "output_shaft"):
            if getattr(self, key) is not None:
                check_name(getattr(self, key), key)
        if not isinstance(self.description, str):
            raise ModelError("must be text", "description")
        check_choice(self.housing, "housing", HOUSING_COUPLINGS)
        if self.operating is not None:
            check_instance(self.operating, "operating", OperatingPoint, "an OperatingPoint")
        if self.housing_model is not None and not isinstance(self.housing_model, str):
            raise ModelError("must be a catalog housing name or a file path (text)",
                             "housing_model")
        if self.housing_mounts is not None:
            check_instance(self.housing_mounts, "housing_mounts", HousingMounts,
                           "a HousingMounts")
        if not self.shafts:
            raise ModelError("a gearbox needs at least one shaft", "shafts")
        if len(self.shafts) == 1:
            only = next(iter(self.shafts))
            for key in ("input_shaft", "output_shaft"):
                if getattr(self, key) is None:
                    object.__setattr__(self, key, only)
        self.__dict__["topology"] = check_gearbox(self)

    @cached_property
    def topology(self) -> Topology:
        """Shaft graph, torque path and kinematic ratios (see `Topology`)."""
        return Topology.of(self)

    @property
    def torque_path(self) -> tuple[str, ...]:
        """Shaft names from the input to the output shaft."""
        return self.topology.path

    @property
    def ratio(self) -> float:
        """Overall ratio, input speed over output speed (-); negative if reversed."""
        return 1.0 / self.topology.speed_ratio[self.output_shaft]

    def operating_state(self, operating: OperatingPoint | None = None) -> OperatingState:
        """Speeds, torques and mesh loads at an operating point.

        Parameters
        ----------
        operating : OperatingPoint, optional
            Operating point; default the model's nominal `operating`.

        Returns
        -------
        OperatingState
            Shaft speeds and torques, mesh frequencies and static mesh forces.
        """
        op = self.operating if operating is None else operating
        if op is None:
            raise ModelError("no operating point given and the model has none", "operating")
        check_instance(op, "operating", OperatingPoint, "an OperatingPoint")
        return compute_operating_state(self, op)

    def components_on(self, shaft: str) -> tuple:
        """Gears, bearings and disks on a shaft, ordered by axial position.

        Parameters
        ----------
        shaft : str
            Shaft name.

        Returns
        -------
        tuple
            The components, sorted by ``position``.
        """
        items = [c for group in (self.gears, self.bearings, self.disks)
                 for c in group.values() if c.shaft == shaft]
        return tuple(sorted(items, key=lambda c: c.position))

    def save(self, path: str | Path) -> None:
        """Write the model to a TOML file (see `drivetrain_mbs.gearbox.model_file`).

        Parameters
        ----------
        path : str or Path
            Target file; parent folders must exist.
        """
        save_gearbox(self, path)

    @classmethod
    def load(cls, path: str | Path) -> "Gearbox":
        """Read a model from a TOML file (see `drivetrain_mbs.gearbox.model_file`).

        Parameters
        ----------
        path : str or Path
            Model file.

        Returns
        -------
        Gearbox
            The validated model.
        """
        return cls(**read_model_file(path))

    def plot(self, axes=None):
        """Draw the layout: end view of the gears, developed side view of the shafts.

        Parameters
        ----------
        axes : sequence of two matplotlib Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_layout(self, axes)

    def describe(self, operating: OperatingPoint | None = None) -> str:
        """A readable summary of the model and its operating state.

        Parameters
        ----------
        operating : OperatingPoint, optional
            Operating point; default the model's nominal one (if any).

        Returns
        -------
        str
            Multi-line text with shafts, gears, meshes and bearings.
        """
        return describe(self, operating)


def gearbox_from_dict(doc: Mapping[str, Any], folder: str | Path | None = None) -> Gearbox:
    """Build a gearbox from the parsed contents of a model file.

    Parameters
    ----------
    doc : mapping
        Parsed TOML document (layout in `drivetrain_mbs.gearbox.model_file`).
    folder : str or Path, optional
        Folder a relative ``housing_model`` path is relative to (the model
        file's); by default the working directory.

    Returns
    -------
    Gearbox
        The model.
    """
    return Gearbox(**gearbox_fields(doc, folder))


def load_gearbox(path: str | Path) -> Gearbox:
    """Read and validate a gearbox model file.

    Parameters
    ----------
    path : str or Path
        TOML model file.

    Returns
    -------
    Gearbox
        The model.
    """
    return Gearbox.load(path)
