"""Checking an HTML study report in headless Chromium (Debian's ``chromium`` package).

Two browser runs of the page (``file://``, no network): ``--dump-dom`` gives
the DOM after the scripts ran and the console messages (``--enable-logging``
writes them to standard error as ``CONSOLE`` lines); ``--screenshot`` at the
page's full height (read from ``<body data-layout>``, which the report's own
script fills once every figure is drawn) gives the picture. `check_page`
returns the problems found, an empty list for a good page:

- any console message (the report logs nothing; errors of plotly.js, a
  broken figure specification or an exception all end up there);
- a figure named by the caller that the DOM lacks;
- a figure whose DOM holds no plotly SVG (``svg.main-svg``) or no drawn
  trace (a ``path`` with a non-empty ``d`` inside an element of class
  ``trace``);
- no layout record (the drawing script did not finish);
- a screenshot of the wrong size, or a figure region on it that is blank
  (almost all one colour).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path

import numpy as np

WIDTH = 1280
"""Browser window width of both runs (CSS px, device scale 1)."""

BLANK_FRACTION = 0.005
"""A figure region is blank when fewer than this share of its pixels differ from its
most common colour (a drawn plotly figure: axes, grid, ticks, lines: several percent)."""


def chromium() -> str | None:
    """Path of the Chromium executable, or None."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def _run(page: Path, *extra: str, height: int) -> subprocess.CompletedProcess:
    """One headless Chromium run on a fresh profile (removed afterwards)."""
    env = dict(os.environ, DBUS_SESSION_BUS_ADDRESS="disabled:")
    with tempfile.TemporaryDirectory(prefix="dm-chromium-") as profile:
        args = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                "--force-device-scale-factor=1", f"--window-size={WIDTH},{height}",
                "--virtual-time-budget=20000", "--enable-logging=stderr", "--v=0",
                f"--user-data-dir={profile}", *extra, page.resolve().as_uri()]
        return subprocess.run(args, capture_output=True, text=True, timeout=180, env=env)


class _FigureParser(HTMLParser):
    """Per ``div.dm-figure``: has it a plotly SVG and a drawn trace path?"""

    def __init__(self) -> None:
        super().__init__()
        self.figures: dict[str, dict] = {}
        self.layout: str | None = None
        self._stack: list[tuple[str, str | None, bool]] = []  # (tag, figure, inside a trace)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        classes = (a.get("class") or "").split()
        figure, in_trace = self._stack[-1][1:] if self._stack else (None, False)
        if tag == "body" and "data-layout" in a:
            self.layout = a["data-layout"]
        if tag == "div" and "dm-figure" in classes:
            figure = a.get("data-figure", "?")
            self.figures[figure] = {"svg": False, "trace": False}
        if figure is not None:
            if tag == "svg" and "main-svg" in classes:
                self.figures[figure]["svg"] = True
            in_trace = in_trace or "trace" in classes
            if tag == "path" and in_trace and (a.get("d") or "").strip() not in ("", "M0,0Z"):
                self.figures[figure]["trace"] = True
        if tag not in ("path", "rect", "line", "circle", "br", "img", "meta", "input", "hr"):
            self._stack.append((tag, figure, in_trace))

    def handle_endtag(self, tag):
        for i in range(len(self._stack) - 1, -1, -1):
            if self._stack[i][0] == tag:
                del self._stack[i:]
                return


@dataclass
class PageCheck:
    """What the browser saw of a page.

    Attributes
    ----------
    problems : list of str
        Everything wrong (empty: the page is good).
    console : list of str
        Console messages.
    figures : dict
        Figure name -> {"svg": bool, "trace": bool} from the DOM after scripts.
    layout : dict or None
        The page's layout record (height, figure boxes).
    screenshot : numpy.ndarray or None
        The screenshot (height, width, channels), values 0-1.
    """

    problems: list = field(default_factory=list)
    console: list = field(default_factory=list)
    figures: dict = field(default_factory=dict)
    layout: dict | None = None
    screenshot: np.ndarray | None = None


def check_page(page: Path, expected_figures: list[str]) -> PageCheck:
    """Load a report in headless Chromium and list what is wrong with it.

    Parameters
    ----------
    page : Path
        The HTML file.
    expected_figures : list of str
        Figure names (``data-figure``) the page must show.

    Returns
    -------
    PageCheck
        Problems and what was seen.
    """
    out = PageCheck()
    run = _run(page, "--dump-dom", height=1000)
    out.console = [line for line in run.stderr.splitlines() if ":CONSOLE" in line]
    out.problems += [f"console: {line}" for line in out.console]
    parser = _FigureParser()
    parser.feed(run.stdout)
    out.figures = parser.figures
    out.problems += [f"figure {n}: missing from the page" for n in expected_figures
                     if n not in parser.figures]
    for name, seen in parser.figures.items():
        if not seen["svg"]:
            out.problems.append(f"figure {name}: no plotly SVG after the scripts ran")
        elif not seen["trace"]:
            out.problems.append(f"figure {name}: no trace drawn")
    if parser.layout is None:
        out.problems.append("no layout record: the page's drawing script did not finish")
        return out
    out.layout = json.loads(parser.layout)
    _check_screenshot(page, out)
    return out


def _check_screenshot(page: Path, out: PageCheck) -> None:
    """Screenshot at full height; each figure's region must not be blank."""
    import matplotlib.image as mpimg
    height = int(np.ceil(out.layout["height"]))
    with tempfile.TemporaryDirectory() as tmp:
        png = Path(tmp) / "page.png"
        _run(page, f"--screenshot={png}", height=height)
        if not png.exists():
            out.problems.append("no screenshot written")
            return
        out.screenshot = mpimg.imread(png)
    if out.screenshot.shape[:2] != (height, WIDTH):
        out.problems.append(f"screenshot {out.screenshot.shape[:2]}, expected {(height, WIDTH)}")
        return
    for box in out.layout["figures"]:
        region = _region(out.screenshot, box)
        if region is None or _drawn_fraction(region) < BLANK_FRACTION:
            out.problems.append(f"figure {box['figure']}: its screenshot region is blank")


def _region(image: np.ndarray, box: dict) -> np.ndarray | None:
    y0, x0 = int(box["y"]), int(box["x"])
    y1, x1 = int(box["y"] + box["height"]), int(box["x"] + box["width"])
    if box["width"] < 50 or box["height"] < 50:
        return None
    return image[max(y0, 0):y1, max(x0, 0):x1, :3]


def _drawn_fraction(region: np.ndarray) -> float:
    """Share of pixels that differ from the region's most common colour."""
    pixels = np.round(region.reshape(-1, 3) * 255).astype(np.int32)
    codes = pixels[:, 0] * 65536 + pixels[:, 1] * 256 + pixels[:, 2]
    values, counts = np.unique(codes, return_counts=True)
    return 1.0 - counts.max() / codes.size
