"""Plain-text tables with aligned columns (gearbox summaries, result tables).

Examples
--------
>>> print(table(["mesh", "ratio"], [["G1-G2", "3.100"], ["G3-G4", "2.900"]]))
mesh   ratio
-----  -----
G1-G2  3.100
G3-G4  2.900
"""

from __future__ import annotations

from collections.abc import Sequence


def table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """Format rows as a plain-text table with aligned columns.

    Parameters
    ----------
    headers : sequence of str
        Column titles.
    rows : sequence of sequences
        Cell values; floats should be pre-formatted as text.

    Returns
    -------
    str
        The table, one line per row, the first columns left-aligned and the
        numbers right-aligned.
    """
    cells = [list(map(str, headers))] + [[str(c) for c in r] for r in rows]
    widths = [max(len(row[i]) for row in cells) for i in range(len(headers))]

    def line(row: list[str]) -> str:
        return "  ".join(c.ljust(w) if i == 0 else c.rjust(w)
                         for i, (c, w) in enumerate(zip(row, widths))).rstrip()

    rule = "  ".join("-" * w for w in widths)
    return "\n".join([line(cells[0]), rule] + [line(r) for r in cells[1:]])
