"""Shaft graph of a gearbox: connectivity, torque path, speed ratios."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from ..errors import ModelError
from drivetrain_base.namemap import NameMap


@dataclass(frozen=True)
class Topology:
    """How the shafts of a gearbox connect through its meshes.

    Attributes
    ----------
    path : tuple of str
        Shaft names along the torque path, input first.
    path_meshes : tuple of str
        Mesh names along the torque path, in order.
    speed_ratio : NameMap of float
        omega_shaft / omega_input for every shaft (-), signed about each
        shaft's own axis.
    upstream_gear : NameMap of str
        For every mesh, the gear on the side nearer the input.
    """

    path: tuple[str, ...]
    path_meshes: tuple[str, ...]
    speed_ratio: NameMap[float]
    upstream_gear: NameMap[str]

    @classmethod
    def of(cls, box) -> "Topology":
        """Analyse the shaft graph of a gearbox.

        Parameters
        ----------
        box : Gearbox
            A gearbox whose components already passed the reference checks.

        Returns
        -------
        Topology
            The analysis; raises ModelError for loops, disconnected shafts or
            a missing path.
        """
        adjacency = _adjacency(box)
        parent, ratio, upstream = _spanning_tree(box, adjacency)
        unreached = [s for s in box.shafts if s not in ratio]
        if unreached:
            raise ModelError(f"shaft {unreached[0]!r} is not connected to the input shaft "
                             f"{box.input_shaft!r} by any chain of meshes", f"shafts.{unreached[0]}")
        path, meshes = [box.output_shaft], []
        while path[-1] != box.input_shaft:
            mesh, previous = parent[path[-1]]
            meshes.append(mesh)
            path.append(previous)
        return cls(tuple(reversed(path)), tuple(reversed(meshes)),
                   NameMap(ratio.items()), NameMap(upstream.items()))


def _adjacency(box) -> dict[str, list[tuple[str, str, str, str]]]:
    """shaft -> [(mesh, other shaft, gear here, gear there)]."""
    adjacency: dict[str, list] = {name: [] for name in box.shafts}
    for mesh in box.meshes.values():
        ga, gb = mesh.gear_a, mesh.gear_b
        if ga.shaft == gb.shaft:
            raise ModelError(f"gears {ga.name} and {gb.name} are on the same shaft "
                             f"{ga.shaft!r}", f"meshes.{mesh.name}")
        adjacency[ga.shaft].append((mesh.name, gb.shaft, ga.name, gb.name))
        adjacency[gb.shaft].append((mesh.name, ga.shaft, gb.name, ga.name))
    return adjacency


def _spanning_tree(box, adjacency):
    """Breadth-first search from the input shaft; any second route is a loop."""
    start = box.input_shaft
    parent: dict[str, tuple[str, str]] = {}
    ratio = {start: 1.0}
    upstream: dict[str, str] = {}
    queue = deque([start])
    while queue:
        shaft = queue.popleft()
        for mesh, other, gear_here, gear_there in adjacency[shaft]:
            if mesh in upstream:
                continue
            upstream[mesh] = gear_here
            if other in ratio:
                raise ModelError(
                    f"mesh closes a loop between shafts {shaft!r} and {other!r}: parallel "
                    "torque paths (split power) are not supported", f"meshes.{mesh}")
            z_here, z_there = box.gears[gear_here].teeth, box.gears[gear_there].teeth
            dot = sum(p * q for p, q in zip(box.shafts[shaft].axis, box.shafts[other].axis))
            ratio[other] = -ratio[shaft] * z_here / z_there * (1.0 if dot > 0 else -1.0)
            parent[other] = (mesh, shaft)
            queue.append(other)
    return parent, ratio, upstream
