"""BLAS threads of the analyses: one by default, set by DRIVETRAIN_MBS_BLAS_THREADS, restored after."""

import pytest
from threadpoolctl import threadpool_info

import drivetrain_mbs as dm
from drivetrain_mbs._threads import ENVIRONMENT, analysis_threads, single_blas


def _blas_threads():
    return sorted({p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"})


@single_blas
def _inside():
    return _blas_threads()


def test_analyses_run_on_one_blas_thread_and_restore_the_default(monkeypatch):
    monkeypatch.delenv(ENVIRONMENT, raising=False)
    before = _blas_threads()
    assert _inside() == [1]
    assert _blas_threads() == before


def test_the_environment_sets_the_count(monkeypatch):
    before = _blas_threads()
    monkeypatch.setenv(ENVIRONMENT, "0")
    assert analysis_threads() == 0 and _inside() == before
    monkeypatch.setenv(ENVIRONMENT, "2")
    assert analysis_threads() == 2
    monkeypatch.setenv(ENVIRONMENT, "many")
    assert analysis_threads() == 1


@pytest.mark.parametrize("name", ["modal", "campbell", "forced_response", "damping_study"])
def test_public_analyses_are_limited_and_keep_their_signature(name):
    import inspect
    function = getattr(dm, name)
    assert function.__wrapped__.__name__ == name == function.__name__
    assert list(inspect.signature(function).parameters)[0] == "box"
