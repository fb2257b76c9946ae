"""Reliability of model files and housing files: truncation, atomic writes, physics on load.

Issue 16 items 3 and 4. References: the EV two-stage model and its catalog
housing (housing_models/catalog/ev_two_stage.npz) are the valid inputs; each
damaged or unphysical variant below is a reproducer of the issue. Physics
checks are stated on the matrices scaled to a unit diagonal (Craig-Bampton
mass and stiffness mix kg, kg m, kg m^2 and N/m, N m/rad), relative to their
largest eigenvalue, so no test depends on the LAPACK build.
"""

import dataclasses
import os

import numpy as np
import pytest

import drivetrain_mbs as dm
import housing_models as hm
from drivetrain_mbs.gearbox.model_file import gearbox_to_dict

# ------------------------------------------------------------------ model files


@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


def test_every_cut_of_a_saved_model_at_a_line_boundary_is_refused(ev, tmp_path):
    """Reproducer of item 4: cut after 6,885 bytes, B8 lost its catalog entry silently."""
    path = tmp_path / "ev.toml"
    ev.save(path)
    data = path.read_bytes()
    assert dm.Gearbox.load(path) == ev
    ends = [i + 1 for i, b in enumerate(data) if b == ord("\n")][:-1]
    assert len(ends) > 300
    cut = tmp_path / "cut.toml"
    for end in ends[3:]:  # past the header and the seal line: TOML that may well parse
        cut.write_bytes(data[:end])
        with pytest.raises(dm.ModelError, match="the file is cut short"):
            dm.Gearbox.load(cut)
    cut.write_bytes(data[:6885])
    with pytest.raises(dm.ModelError, match=r"cut\.toml: the file is cut short"):
        dm.Gearbox.load(cut)


def test_unsealed_and_hand_edited_model_files_still_load(ev, tmp_path):
    path = tmp_path / "ev.toml"
    ev.save(path)
    lines = path.read_text().splitlines(keepends=True)
    seal = [i for i, line in enumerate(lines) if "sealed" in line or "end of model" in line]
    assert seal == [2, len(lines) - 1]
    unsealed = tmp_path / "hand.toml"
    unsealed.write_text("".join(line for i, line in enumerate(lines) if i not in seal))
    assert dm.Gearbox.load(unsealed) == ev
    edited = path.read_text().replace("input_torque = 320.0", "input_torque = 100.0")
    assert edited != path.read_text()
    path.write_text(edited + "# a note appended by hand\n")
    assert dm.Gearbox.load(path).operating.input_torque == 100.0


def test_save_replaces_the_file_atomically(ev, tmp_path, monkeypatch):
    """A crash before the rename leaves the old file whole and no temporary file."""
    path = tmp_path / "ev.toml"
    ev.save(path)
    os.chmod(path, 0o640)
    before = path.read_bytes()
    other = dataclasses.replace(ev, name="changed")

    def crash(src, dst):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(dm.ModelError, match="cannot write the model file: No space left"):
        other.save(path)
    monkeypatch.undo()
    assert path.read_bytes() == before and os.listdir(tmp_path) == ["ev.toml"]
    other.save(path)
    assert dm.Gearbox.load(path).name == "changed"
    assert oct(path.stat().st_mode & 0o777) == oct(0o640), "permissions kept"
    assert os.listdir(tmp_path) == ["ev.toml"]


def test_saving_twice_gives_identical_bytes(ev, tmp_path):
    """The seal is a hash of the model text: the same model gives the same file."""
    ev.save(tmp_path / "a.toml")
    ev.save(tmp_path / "b.toml")
    assert (tmp_path / "a.toml").read_bytes() == (tmp_path / "b.toml").read_bytes()
    assert gearbox_to_dict(dm.Gearbox.load(tmp_path / "a.toml")) == gearbox_to_dict(ev)


# ----------------------------------------------------------------- housing files


@pytest.fixture(scope="module")
def housing():
    return hm.catalog.load("ev_two_stage")


def _saved(housing, tmp_path, name, **changes):
    return dataclasses.replace(housing, **changes).save(tmp_path / f"{name}.npz")


def _scaled(A):
    s = 1.0 / np.sqrt(np.diag(A))
    return A * np.outer(s, s), s


def _indefinite(A):
    """A with positive diagonal but one negative eigenvalue (lowest scaled mode flipped)."""
    S, s = _scaled(A)
    w, V = np.linalg.eigh(S)
    S = S - 2 * w[0] * np.outer(V[:, 0], V[:, 0]) * 1.5
    assert np.all(np.diag(S) > 0) and np.linalg.eigvalsh(S)[0] < 0
    return S / np.outer(s, s)


def test_valid_housings_load_unchanged(housing, tmp_path):
    for variant in (housing, housing.floating_housing(), housing.truncated(12)):
        assert hm.ReducedHousing.load(variant.save(tmp_path / "h.npz")) == variant


@pytest.mark.parametrize("case, check", [
    ("negated stiffness", "stiffness matrix positive diagonal"),
    ("indefinite stiffness", "stiffness matrix positive semi-definite"),
    ("rigid-body mode in a grounded housing", "stiffness rigid-body modes"),
    ("negative mass", "mass matrix positive diagonal"),
    ("zero mass", "mass matrix positive diagonal"),
    ("indefinite mass", "mass matrix positive definite"),
])
def test_unphysical_housing_files_are_refused_naming_file_and_check(housing, tmp_path, case,
                                                                     check):
    """Reproducer of item 3: a negated stiffness gave B2 28,254 N instead of 2,672 N."""
    M, K = housing.mass, housing.stiffness
    S, s = _scaled(K)
    w, V = np.linalg.eigh(S)
    one_free = (S - w[0] * np.outer(V[:, 0], V[:, 0])) / np.outer(s, s)  # a zero mode
    changes = {"negated stiffness": {"stiffness": -K},
               "indefinite stiffness": {"stiffness": _indefinite(K)},
               "rigid-body mode in a grounded housing": {"stiffness": (one_free + one_free.T) / 2},
               "negative mass": {"mass": -M}, "zero mass": {"mass": 0 * M},
               "indefinite mass": {"mass": _indefinite(M)}}[case]
    path = _saved(housing, tmp_path, "bad", **changes)
    with pytest.raises(dm.ModelError, match=f"check '{check}' failed") as info:
        hm.ReducedHousing.load(path)
    assert str(path) in info.value.path


def test_a_free_housing_needs_its_six_rigid_body_modes(housing, tmp_path):
    free = housing.floating_housing()
    assert hm.ReducedHousing.load(free.save(tmp_path / "free.npz")) == free
    stiff = free.stiffness + 1e-3 * np.diag(np.diag(free.stiffness))  # no zero mode left
    path = _saved(free, tmp_path, "stiff", stiffness=stiff)
    with pytest.raises(dm.ModelError, match="has 0 zero eigenvalues, but the housing is free"):
        hm.ReducedHousing.load(path)


def test_a_gearbox_with_a_negated_housing_stiffness_fails_before_solving(ev, housing, tmp_path):
    path = _saved(housing, tmp_path, "negated", stiffness=-housing.stiffness)
    box = dataclasses.replace(ev, housing_model=str(path), housing="series")
    with pytest.raises(dm.ModelError, match="stiffness matrix positive diagonal"):
        dm.static(box)
    with pytest.raises(dm.ModelError, match="must be symmetric"):  # in memory: refused already
        dataclasses.replace(housing, stiffness=housing.stiffness + np.triu(housing.stiffness, 1))


def test_eigenfrequencies_refuse_a_negative_stiffness_instead_of_reporting_zeros(housing):
    """eigenfrequencies() of the negated stiffness reported 0 Hz (w^2 clipped)."""
    bad = dataclasses.replace(housing, stiffness=-housing.stiffness)
    with pytest.raises(dm.ModelError, match="not positive semi-definite"):
        bad.eigenfrequencies(5)
    # the valid housing: the same frequencies as an independent (non-symmetric) solve
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(housing.mass, housing.stiffness)).real)
    np.testing.assert_allclose(housing.eigenfrequencies(5), np.sqrt(w2[:5]) / (2 * np.pi),
                               rtol=1e-8)


def test_header_with_fewer_interfaces_than_rows_is_refused(housing, tmp_path):
    """Header and arrays written consistently by hand, checksum recomputed: still refused."""
    from housing_models import storage
    arrays, header = storage.housing_arrays(housing)
    header["interfaces"] = header["interfaces"][:-1]
    header["checksum"] = storage._checksum(arrays, header)
    text = np.frombuffer(__import__("json").dumps(header, sort_keys=True).encode(), np.uint8)
    path = tmp_path / "short.npz"
    np.savez_compressed(path, **arrays, header_json=text)
    with pytest.raises(dm.ModelError, match="the header lists 11 interfaces, the array "
                                            "interface_rows holds rows for 12"):
        hm.ReducedHousing.load(path)


@pytest.mark.parametrize("content, what", [(b"mass = [[1.0]]\n", "a text file"),
                                           (b"\xff\xfe\x00\x01binary", "binary data"),
                                           (b"", "empty")])
def test_a_file_of_another_kind_is_named_for_what_it_is(tmp_path, content, what):
    path = tmp_path / "h.npz"
    path.write_bytes(content)
    with pytest.raises(dm.ModelError, match=f"cannot read the housing file: it is {what}") as e:
        hm.ReducedHousing.load(path)
    assert "pickled" not in str(e.value)


def test_save_housing_is_atomic(housing, tmp_path, monkeypatch):
    path = housing.save(tmp_path / "h.npz")
    before = path.read_bytes()

    def crash(src, dst):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError):
        housing.truncated(3).save(path)
    monkeypatch.undo()
    assert path.read_bytes() == before and os.listdir(tmp_path) == ["h.npz"]
