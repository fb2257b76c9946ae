"""Read-only, ordered mapping of model components by name."""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from typing import Generic, TypeVar

T = TypeVar("T")


class NameMap(Mapping[str, T], Generic[T]):
    """An immutable mapping name -> component that keeps insertion order.

    Parameters
    ----------
    items : iterable of (str, T)
        Name and component pairs; names must be unique.

    Examples
    --------
    >>> m = NameMap([("G1", 1), ("G2", 2)])
    >>> list(m), m["G2"]
    (['G1', 'G2'], 2)
    """

    __slots__ = ("_data",)

    def __init__(self, items: Iterable[tuple[str, T]] = ()) -> None:
        self._data: dict[str, T] = dict(items)

    def __getitem__(self, key: str) -> T:
        try:
            return self._data[key]
        except KeyError:
            known = ", ".join(self._data) or "none"
            raise KeyError(f"{key!r} (known: {known})") from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __repr__(self) -> str:
        return f"NameMap({list(self._data)})"
