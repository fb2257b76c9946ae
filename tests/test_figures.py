"""Every figure the command line writes has readable axes: a name with its unit.

The CLI's figure-writing commands run on the bundled examples (short
settings); every matplotlib figure they save is captured at ``savefig``
(nothing compares images) and each of its axes must carry a label that names
the quantity and ends with its unit in parentheses, or is one of the unitless
quantities of tests/figure_labels.py (see `figure_problems`).
"""

import matplotlib
import pytest

matplotlib.use("Agg")

from figure_labels import figure_problems, label_problem  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from drivetrain_mbs.cli import main  # noqa: E402

STUDY = """
schema_version = 1
name = "figures_modal"
model = "ev_two_stage"

[analysis]
name = "modal"
max_frequency = 3000.0

[grid]
"operating.input_torque" = [100.0, 320.0]
"bearings.B1.stiffness.radial" = { values = [150.0, 300.0], unit = "MPa" }
"""

COMMANDS = {
    "describe": ["describe", "vehicle_3axis", "--plot", "{out}/layout.png"],
    "static": ["run", "static", "--out", "{out}"],
    "modal": ["run", "modal", "vehicle_3axis", "--max-frequency", "1000", "--out", "{out}"],
    "campbell": ["run", "campbell", "--range", "500", "6000", "8", "--out", "{out}"],
    "forced-response": ["run", "forced-response", "--range", "500", "8000", "20",
                        "--out", "{out}"],
    "damping-study": ["run", "damping-study", "--torques", "160", "320", "--range", "500",
                      "8000", "15", "--out", "{out}"],
    "transient": ["run", "transient", "--duration", "0.005", "--discard", "0", "--quiet",
                  "--out", "{out}"],
    "transient-compare": ["run", "transient", "vehicle_3axis", "--housing", "series",
                          "--compare", "rigid", "--duration", "0.01", "--discard", "0.005",
                          "--quiet", "--out", "{out}"],
    "transient-run-up": ["run", "transient", "--housing", "rigid", "--speed", "2000",
                         "--ramp-to", "3000", "--duration", "0.02", "--discard", "0",
                         "--quiet", "--out", "{out}"],
    "erp": ["run", "erp", "--range", "2000", "6000", "4", "--near", "B7", "B8", "--modes",
            "10", "--out", "{out}"],
    "study": ["study", "{out}/modal.toml", "--workers", "1", "--out", "{out}/figures"],
}
"""Each figure-writing command of the CLI, on short settings (name -> arguments)."""


@pytest.fixture
def saved(monkeypatch):
    """Figures passed to ``Figure.savefig`` (still written), as (file name, figure)."""
    figures = []
    original = Figure.savefig

    def record(self, fname, *args, **kwargs):
        figures.append((str(fname), self))
        return original(self, fname, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", record)
    return figures


@pytest.mark.parametrize("name", list(COMMANDS))
def test_every_figure_the_cli_writes_has_named_axes_with_units(name, tmp_path, saved, capsys):
    (tmp_path / "modal.toml").write_text(STUDY)
    assert main([a.format(out=tmp_path) for a in COMMANDS[name]]) == 0
    capsys.readouterr()
    assert saved, f"{name} wrote no figure"
    problems = [p for path, fig in saved for p in figure_problems(fig, path.rsplit("/", 1)[-1])]
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("label, readable", [
    ("input torque (N m)", True), ("dynamic factor", True), ("stiffness (N/(mm um))", True),
    ("analysis.torques", False), ("dynamic_factor (-)", False), ("force", False),
    ("mm", False), ("", False), ("ERP (dB re 1 pW)", True), ("frequency ()", False),
])
def test_the_label_rule(label, readable):
    """The checker itself: internal names, '(-)' and missing units are caught."""
    assert (label_problem(label) is None) is readable
