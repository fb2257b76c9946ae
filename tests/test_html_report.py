"""The study HTML report: self-contained page, its numbers, and a real browser's view of it.

The browser checks run headless Chromium (Debian's ``chromium`` package, which
``.ci/run`` installs when missing): they skip where Chromium is absent, except
under CI (``CI`` set), where a missing browser is a failure — the report's
rendering must be verified there. See tests/browser_tools.py for what counts
as a problem (console messages, figures without SVG or traces, blank regions
of the screenshot).
"""

import json
import os
import re
import shutil
import sys
import textwrap

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.cli import main
from drivetrain_mbs.errors import ModelError
from drivetrain_mbs.plotting.interactive import line_panels, plotly_module
from drivetrain_mbs.studies.html_report import (REPORT_SCHEMA, report_figures,
                                                write_html_report)

from browser_tools import WIDTH, check_page, chromium

SPEEDS = np.linspace(100.0, 1000.0, 25)  # rad/s: a short forced-response grid
TORQUES = [100.0, 320.0]


@pytest.fixture(scope="module")
def study_report(tmp_path_factory):
    """A two-case forced-response study (curves over speed and trends over torque), its report."""
    folder = tmp_path_factory.mktemp("report")
    study = dm.Study("forced_response", dm.examples.ev_two_stage(),
                     grid={"operating.input_torque": TORQUES}, store=folder / "store",
                     speeds=list(SPEEDS))
    study.run()
    page = write_html_report(study, folder / "report.html")
    return study, page


def _need_chromium():
    if chromium() is None:
        if os.environ.get("CI"):
            pytest.fail("CI is set but Chromium is missing: the report's rendering is unverified "
                        "(.ci/run installs it: apt-get install -y chromium)")
        pytest.skip("no Chromium here (apt-get install chromium); CI runs this test")


def _specs(text: str) -> dict:
    """Figure name -> its plotly specification, read back from the page."""
    names = re.findall(r'class="dm-figure" data-figure="([^"]+)"', text)
    specs = re.findall(r'<script type="application/json" id="dm-figure-\d+-spec">(.*?)</script>',
                       text, flags=re.S)
    return {n: json.loads(s.replace("<\\/", "</")) for n, s in zip(names, specs, strict=True)}


def test_page_is_self_contained_and_carries_the_metadata(study_report):
    study, page = study_report
    text = page.read_text(encoding="utf-8")
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=|<img[^>]+src=\"http", text)
    assert "Plotly" in text and len(text) > 3_000_000  # plotly.js inlined (about 4.6 MB)
    assert f'name="drivetrain-mbs-report-schema" content="{REPORT_SCHEMA}"' in text
    for needed in ("forced_response", "operating.input_torque: 2 values (100.0, 320.0)",
                   "2 done, 0 failed, 0 missing", "exudyn", dm.__version__,
                   "How the numbers were computed", "dynamic_factor (-) against input speed"):
        assert needed in text, needed
    assert ">None<" not in text  # empty cells, not Python's None


def test_figures_hold_the_studys_numbers(study_report):
    """The dynamic-factor curve of each panel and line equals the collected dataset (1e-12)."""
    study, page = study_report
    specs = _specs(page.read_text(encoding="utf-8"))
    ds = study.results()
    assert list(specs) == [name for name, _, _ in report_figures(study, ds)]
    assert {"dynamic_factor", "bearing_force_p2p", "max_dynamic_factor"} <= set(specs)
    traces = specs["dynamic_factor"]["data"]
    assert len(traces) == 2 * len(TORQUES)  # panels G1-G2, G3-G4 x one line per torque
    for trace, (mesh, torque) in zip(traces, [(m, t) for m in ("G1-G2", "G3-G4") for t in TORQUES]):
        want = ds["dynamic_factor"].sel({"mesh": mesh, "operating.input_torque": torque}).values
        np.testing.assert_allclose(trace["y"], want, rtol=1e-12)
        np.testing.assert_allclose(trace["x"], SPEEDS * 30 / np.pi, rtol=1e-12)
    trend = specs["max_dynamic_factor"]["data"][0]
    np.testing.assert_allclose(trend["x"], TORQUES)
    np.testing.assert_allclose(trend["y"], ds["max_dynamic_factor"].sel(mesh="G1-G2").values,
                               rtol=1e-12)


def test_report_renders_in_headless_chromium(study_report):
    _need_chromium()
    study, page = study_report
    names = [name for name, _, _ in report_figures(study, study.results())]
    seen = check_page(page, names)
    assert seen.problems == []
    assert sorted(seen.figures) == sorted(names)
    assert [box["figure"] for box in seen.layout["figures"]] == names
    assert seen.screenshot.shape[1] == WIDTH
    assert seen.screenshot.shape[0] >= sum(box["height"] for box in seen.layout["figures"])


def test_a_broken_or_missing_figure_fails_the_browser_check(study_report, tmp_path):
    """Broken pages: an empty figure, one drawn but not visible (only the screenshot shows
    it), a removed figure, an unreadable specification."""
    _need_chromium()
    study, page = study_report
    text = page.read_text(encoding="utf-8")
    names = list(_specs(text))
    spec = re.compile(r'(<script type="application/json" id="dm-figure-{}-spec">)(.*?)(</script>)',
                      flags=re.S)
    empty = spec.pattern.format(0)
    empty_page = re.sub(empty, r'\1{"data": [], "layout": {}}\3', text, count=1, flags=re.S)
    removed = re.sub(r'<div id="dm-figure-1" class="dm-figure" data-figure="[^"]+"></div>',
                     "", text, count=1)
    removed = re.sub(spec.pattern.format(1), "", removed, count=1, flags=re.S)
    garbled = re.sub(spec.pattern.format(2), r'\1{"data": [\3', text, count=1, flags=re.S)
    hidden = text.replace("</style>", "#dm-figure-3{visibility:hidden}</style>", 1)
    cases = {"empty.html": (empty_page, f"figure {names[0]}: no trace drawn"),
             "hidden.html": (hidden, f"figure {names[3]}: its screenshot region is blank"),
             "removed.html": (removed, f"figure {names[1]}: missing from the page"),
             "garbled.html": (garbled, "console:")}
    for file, (content, expected) in cases.items():
        assert content != text, file
        (tmp_path / file).write_text(content, encoding="utf-8")
        problems = check_page(tmp_path / file, names).problems
        assert any(p.startswith(expected) for p in problems), (file, problems)
    garbled_problems = check_page(tmp_path / "garbled.html", names).problems
    assert any("did not finish" in p for p in garbled_problems)


def test_an_unfinished_case_is_a_gap_and_counted(study_report, tmp_path):
    """A case whose result file is gone: 'missing' in the metadata, no line, a gap in trends."""
    study, _ = study_report
    shutil.copytree(study.store.root, tmp_path / "store")
    partial = dm.Study.open(tmp_path / "store")
    partial.store.done_path(partial.cases[0].key).unlink()
    page = write_html_report(partial, tmp_path / "partial.html")
    text = page.read_text(encoding="utf-8")
    assert "1 done, 0 failed, 1 missing" in text
    specs = _specs(text)
    curves = specs["dynamic_factor"]["data"]  # the unfinished case's lines are left out
    assert [c["name"] for c in curves] == [str(TORQUES[1])] * 2
    assert all(None not in c["y"] for c in curves)
    trend = specs["max_dynamic_factor"]["data"][0]  # over torque: a gap at the first
    assert trend["y"][0] is None and trend["y"][1] is not None
    if chromium() is not None:  # gaps draw without errors; the other lines still show
        assert check_page(page, list(specs)).problems == []


def test_cli_study_report(tmp_path, capsys):
    study_file = tmp_path / "short.toml"
    study_file.write_text(textwrap.dedent("""\
        schema_version = 1
        name = "short"
        model = "ev_two_stage"
        [analysis]
        name = "forced_response"
        speeds = { linspace = [1000.0, 9000.0, 9], unit = "rpm" }
        [grid]
        "operating.input_torque" = [160.0, 320.0]
        """), encoding="utf-8")
    out = tmp_path / "out"
    assert main(["study", str(study_file), "--out", str(out), "--workers", "1",
                 "--report"]) == 0
    assert f"wrote {out / 'report.html'}" in capsys.readouterr().out
    text = (out / "report.html").read_text(encoding="utf-8")
    assert 'data-figure="dynamic_factor"' in text and "short" in text
    elsewhere = tmp_path / "pages" / "short.html"
    assert main(["study", str(study_file), "--out", str(out), "--report", str(elsewhere)]) == 0
    assert 'data-figure="bearing_force_p2p"' in elsewhere.read_text(encoding="utf-8")


def test_missing_plotly_stops_the_cli_before_any_case(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "plotly.graph_objects", None)  # import fails
    with pytest.raises(ModelError, match=r"pip install 'drivetrain_mbs\[report\]'") as info:
        plotly_module()
    assert info.value.path == "report"
    out = tmp_path / "out"
    assert main(["study", "ev_damping", "--out", str(out), "--report"]) == 2
    assert "drivetrain_mbs[report]" in capsys.readouterr().err
    assert not (out / "store").exists()


def test_line_panels_rejects_bad_input():
    with pytest.raises(ModelError) as info:
        line_panels(np.arange(3.0), [("a", [("x", np.arange(4.0))])], title="t", x_label="x",
                    y_label="y")
    assert info.value.path == "panels.x"
    with pytest.raises(ModelError) as info:
        line_panels(np.arange(3.0), [], title="t", x_label="x", y_label="y")
    assert info.value.path == "panels"
    fig = line_panels(np.arange(3.0), [("a", [("x", np.array([1.0, np.nan, 2.0]))])],
                      title="t", x_label="x", y_label="y")
    assert fig.data[0].y == (1.0, None, 2.0)  # NaN drawn as a gap, not as a number
