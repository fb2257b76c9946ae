"""The drivetrain-mbs command line."""

import subprocess
import sys

import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.cli import main


def test_describe_defaults_to_the_ev_example(capsys):
    assert main(["describe"]) == 0
    out = capsys.readouterr().out
    assert "Gearbox 'ev_two_stage'" in out
    for token in ("G1-G2", "2.048", "1.464", "1051.1", "B8", "32916", "input -> intermediate -> output"):
        assert token in out


def test_describe_a_file_and_an_example_name(tmp_path, capsys):
    path = tmp_path / "v.toml"
    dm.examples.vehicle_3axis().save(path)
    assert main(["describe", str(path)]) == 0
    from_file = capsys.readouterr().out
    assert main(["describe", "vehicle_3axis"]) == 0
    assert capsys.readouterr().out == from_file
    assert "order 6: 222.0 N m at 200.0 Hz" in from_file and "1100.0" in from_file


def test_describe_at_another_operating_point(capsys):
    assert main(["describe", "--speed", "1000", "--torque", "100"]) == 0
    out = capsys.readouterr().out
    assert "1000.0 rpm, 100.0 N m" in out and "383.3" in out  # 23 x 1000 / 60 Hz


def test_invalid_model_exits_with_a_message(tmp_path, capsys):
    doc = (dm.examples.model_file("ev_two_stage").read_text()
           .replace("normal_module = 0.0025", "normal_module = 2.5", 1))
    path = tmp_path / "bad.toml"
    path.write_text(doc)
    assert main(["describe", str(path)]) == 2
    err = capsys.readouterr().err
    assert "gears.G1.normal_module" in err and "2.5 mm" in err


def test_console_script_runs_as_module():
    result = subprocess.run([sys.executable, "-m", "drivetrain_mbs.cli", "--version"],
                            capture_output=True, text=True, check=True)
    assert dm.__version__ in result.stdout


def test_missing_subcommand_is_a_usage_error():
    with pytest.raises(SystemExit) as info:
        main([])
    assert info.value.code == 2


def test_describe_can_save_a_layout_plot(tmp_path, capsys):
    target = tmp_path / "layout.png"
    assert main(["describe", "vehicle_3axis", "--plot", str(target)]) == 0
    assert target.stat().st_size > 10_000 and target.read_bytes()[:4] == b"\x89PNG"


def test_run_static_modal_campbell_write_their_outputs(tmp_path, capsys):
    assert main(["run", "static", "--out", str(tmp_path / "s")]) == 0
    assert (tmp_path / "s" / "bearing_loads.csv").read_text().count("\n") == 9
    assert main(["run", "modal", "vehicle_3axis", "--max-frequency", "3000",
                 "--out", str(tmp_path / "m")]) == 0
    out = capsys.readouterr().out
    assert "frequency Hz" in out and (tmp_path / "m" / "mode_01.png").is_file()
    rows = (tmp_path / "m" / "modes.csv").read_text().splitlines()
    assert rows[0] == "mode,frequency_Hz,critical_speed_rpm,label" and len(rows) > 5
    assert main(["run", "campbell", "--range", "500", "6000", "12",
                 "--out", str(tmp_path / "c")]) == 0
    assert (tmp_path / "c" / "campbell.png").stat().st_size > 10_000


def test_run_forced_response_and_a_short_damping_study(tmp_path, capsys):
    assert main(["run", "forced-response", "--range", "500", "8000", "30",
                 "--out", str(tmp_path / "f")]) == 0
    out = capsys.readouterr().out
    assert "Dynamic factor peaks of G1-G2" in out
    rows = (tmp_path / "f" / "forced_response.csv").read_text().splitlines()
    assert len(rows) == 31 and rows[0].startswith("speed_rpm,DF_G1-G2,DF_G3-G4,p2p_B1_N")
    assert main(["run", "damping-study", "--torques", "160", "320", "--range", "500", "8000", "25",
                 "--out", str(tmp_path / "d")]) == 0
    table = (tmp_path / "d" / "damping_table.md").read_text()
    assert table.count("\n") == 2 + 2 * 11 + 1 + 3 and "combined" in table  # table, notes
    assert "25 speeds, 500 to 8,000 rpm" in table and "undamped (article grid)" in table
    assert (tmp_path / "d" / "damping_measure_bearing.png").is_file()


def test_run_transient_compares_two_couplings(tmp_path, capsys):
    out = tmp_path / "t"
    assert main(["run", "transient", "vehicle_3axis", "--housing", "series", "--compare", "rigid",
                 "--duration", "0.02", "--discard", "0.005", "--quiet", "--save-runs",
                 "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "max rigid" in text and "RMS series" in text and "us per step" in text
    table = (out / "comparison.md").read_text()
    assert "| A-B.force | N |" in table and "B5.force.radial" in table
    for name in ("spectra_bending", "spectra_torsion", "spectra_bearings", "spectra_meshes"):
        assert (out / f"{name}.png").stat().st_size > 10_000
    run = dm.TimeResponse.load(out / "transient_series")
    assert run.info["housing"] == "series" and run.time[0] >= 0.005


def test_run_transient_single_run_summary(tmp_path, capsys):
    assert main(["run", "transient", "--duration", "0.005", "--discard", "0", "--quiet",
                 "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "G1-G2.force" in text and "step auto" in text
    assert (tmp_path / "mesh_force_spectra.png").exists()
    # how the run was computed: printed and written (the chosen step and what it resolves)
    written = (tmp_path / "computation.md").read_text()
    assert "(auto) for" in written and "samples per period" in written and "(auto) for" in text


def test_run_transient_can_start_in_the_steady_state(tmp_path, capsys):
    assert main(["run", "transient", "--duration", "0.03", "--discard", "0.025", "--quiet",
                 "--start", "steady", "--save-runs", "--out", str(tmp_path)]) == 0
    text = (tmp_path / "computation.md").read_text()
    assert "started in the linear steady state at 0.005 s" in text and "before 0.025 s" in text
    run = dm.TimeResponse.load(next(tmp_path.glob("transient_*.json")).with_suffix(""))
    assert run.info["start"] == "steady" and run.time[0] >= 0.025


def test_run_transient_check_step_reports_the_half_step_change(tmp_path, capsys):
    with pytest.warns(dm.ResolutionWarning, match="under-resolves"):
        assert main(["run", "transient", "--duration", "0.004", "--discard", "0", "--quiet",
                     "--step", "2e-5", "--check-step", "--out", str(tmp_path)]) == 0
    assert "largest estimated acceleration-RMS error" in capsys.readouterr().out
    written = (tmp_path / "computation.md").read_text()
    assert "error % (Richardson)" in written and "G1.bending_acceleration" in written


def test_run_erp_writes_curves_and_contours(tmp_path, capsys):
    out = tmp_path / "erp"
    assert main(["run", "erp", "--range", "2000", "6000", "5", "--near", "B7", "B8",
                 "--modes", "10", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "ERP damped dB" in text and "undamped" in text
    rows = (out / "erp_vs_speed.csv").read_text().splitlines()
    assert len(rows) == 6 and rows[0].startswith("speed_rpm")
    for name in ("erp_vs_speed.png", "erp_contour.png", "erp_contour_damped.vtu",
                 "erp_contour_undamped.vtu"):
        assert (out / name).stat().st_size > 10_000
    # the maxima on the grid and resolved; the contours at the damped resolved peak
    import csv
    maxima = {r["case"]: r for r in csv.DictReader((out / "erp_maxima.csv").open())}
    damped, undamped = maxima["damped"], maxima["undamped"]
    assert float(damped["resolved_max_W"]) >= float(damped["grid_max_W"])
    assert damped["status"].startswith("converged")
    assert undamped["resolved_max_W"] == "inf" and undamped["status"].startswith("unbounded")
    assert f"at {float(damped['resolved_speed_rpm']):.1f} rpm: damped" in text
    assert "resolved maximum" in (out / "erp_maxima.md").read_text()


def test_run_erp_time_domain_writes_the_history_and_the_contours_at_t_max(tmp_path, capsys):
    """``run erp --time``: a damped and an undamped 0.01 s run at the contour speed (first
    half discarded); each reports a mean ERP at most its maximum, reached at a T_max in
    the kept half, and writes a contour of the housing surface (VTU, one ERP density per
    drawing-surface triangle, non-negative, some radiating)."""
    import re

    import meshio
    import numpy as np

    import housing_models as hm
    out = tmp_path / "erp"
    assert main(["run", "erp", "--range", "2000", "4000", "3", "--at", "3000", "--time",
                 "--duration", "0.01", "--step", "1e-4", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert text.count("0.01 s time-domain run at 3000 rpm") == 2
    found = re.findall(r"mean ERP (\S+) W, max (\S+) W at T_max = (\S+) s", text)
    assert len(found) == 2
    for mean, peak, t_max in found:
        assert 0.0 < float(mean) <= float(peak)
        assert 0.005 <= float(t_max) <= 0.01
    for name in ("erp_time.png", "erp_contour_tmax.png"):
        data = (out / name).read_bytes()
        assert data[:4] == b"\x89PNG" and len(data) > 10_000
    triangles = len(hm.catalog.load("ev_two_stage").surface.triangles)
    for case in ("damped", "undamped"):
        mesh = meshio.read(out / f"erp_contour_tmax_{case}.vtu")
        density = mesh.cell_data["erp_density_W_m2"][0]
        assert len(density) == len(mesh.cells[0].data) == triangles
        assert np.nanmin(density) >= 0.0 and np.nanmax(density) > 0.0


def test_run_transient_compares_the_two_series_couplings_and_refuses_a_self_comparison(
        tmp_path, capsys):
    out = tmp_path / "s"
    assert main(["run", "transient", "vehicle_3axis", "--housing", "series", "--series",
                 "per_bore", "--compare", "series", "--compare-series", "coupled",
                 "--duration", "0.01", "--discard", "0.005", "--quiet", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "series (coupled) housing" in text and "series (per_bore) housing" in text
    assert "series (per_bore)" in (out / "comparison.md").read_text()
    assert main(["run", "transient", "vehicle_3axis", "--housing", "flexible", "--compare",
                 "flexible", "--duration", "0.01", "--quiet"]) == 2
    assert "same run" in capsys.readouterr().err


def test_run_transient_run_up_writes_order_waterfalls(tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["run", "transient", "--housing", "rigid", "--speed", "2000", "--ramp-to", "3000",
                 "--duration", "0.03", "--discard", "0", "--quiet", "--out", str(out)]) == 0
    for mesh in ("G1-G2", "G3-G4"):
        assert (out / f"waterfall_rigid_{mesh}.png").stat().st_size > 10_000


def test_run_transient_with_the_flexible_housing(tmp_path, capsys):
    """The flexible housing from the command line: compared with the rigid one on the
    signals both have; its run keeps the housing's measuring points (the rigid one has none)."""
    out = tmp_path / "f"
    assert main(["run", "transient", "vehicle_3axis", "--housing", "flexible", "--compare",
                 "rigid", "--modes", "10", "--duration", "0.01", "--discard", "0.005", "--quiet",
                 "--save-runs", "--out", str(out)]) == 0
    table = (out / "comparison.md").read_text()
    assert "max flexible" in table and "A-B.force" in table and "housing:" not in table
    run = dm.TimeResponse.load(out / "transient_flexible")
    assert run.info["housing"] == "flexible" and run.info["housing_modes"] == 10
    assert any(name.startswith("housing:") for name in run.signals)
