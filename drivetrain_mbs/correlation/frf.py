"""FRF estimation from time data: H1, H2 and the ordinary coherence.

With the Welch averages of the auto and cross spectra over segments (G_xx of the
excitation x, G_yy of a response y, G_xy their cross spectrum; Bendat and Piersol,
"Random Data", 4th ed., 2010, sections 9.1-9.2):

    H1 = G_xy / G_xx     (unbiased by noise on the response)
    H2 = G_yy / G_yx     (unbiased by noise on the excitation)
    coherence = |G_xy|^2 / (G_xx G_yy) = H1 / H2

The spectra are computed by sdypy-frf (pyFRF). H1 and H2 are ratios of the
signals as given: response unit per excitation unit (an accelerance for an
acceleration over a force).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from drivetrain_base.validation import check_int, check_real
from ..errors import ModelError
from ..plotting.correlation_plots import plot_frf
from ..results import Arrays, Tabulated
from .channels import check_run, samples, unit_of

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

FrfWindow = Literal["hann", "hamming", "blackman", "none"]
"""Window of each Welch segment."""


@dataclass(frozen=True)
class FRFEstimate(Tabulated):
    """FRFs estimated from time data, with their coherence.

    Attributes
    ----------
    frequency : numpy.ndarray
        Frequency lines (Hz), from the line spacing to the Nyquist frequency (the
        0 Hz line, removed by each segment's detrending, is left out).
    h1 : numpy.ndarray, shape (n_responses, n_lines)
        H1 estimate (response unit per excitation unit), complex.
    h2 : numpy.ndarray, shape (n_responses, n_lines)
        H2 estimate (response unit per excitation unit), complex.
    coherence : numpy.ndarray, shape (n_responses, n_lines)
        Ordinary coherence (-), in [0, 1].
    excitation : str
        Name of the excitation signal.
    responses : tuple of str
        Names of the response signals, one per row.
    units : tuple of str
        FRF unit of each row, ``"<response unit>/<excitation unit>"``.
    segments : int
        Number of Welch segments averaged (-).
    window : str
        Segment window.
    estimator : str
        The library that averaged the spectra, with its version.
    """

    frequency: np.ndarray
    h1: np.ndarray
    h2: np.ndarray
    coherence: np.ndarray
    excitation: str
    responses: tuple
    units: tuple
    segments: int
    window: str
    estimator: str = ""

    @property
    def resolution(self) -> float:
        """Line spacing (Hz)."""
        return float(self.frequency[1] - self.frequency[0])

    def describe(self) -> str:
        """How the FRFs were estimated.

        Returns
        -------
        str
            Plain text, one item per line.
        """
        return "\n".join([
            f"Welch averages of {self.segments} segments ({self.window} window, "
            f"{self.resolution:.4g} Hz lines), {self.estimator}",
            "H1 = G_xy / G_xx, H2 = G_yy / G_yx, coherence = H1 / H2",
            f"excitation {self.excitation!r}; responses {', '.join(self.responses)}"])

    def to_arrays(self) -> Arrays:
        """The estimate as labelled arrays (the result protocol).

        Returns
        -------
        Arrays
            ``h1``, ``h2`` (complex, each response's unit per excitation unit, the
            ``unit`` coordinate) and ``coherence`` (-) over ``response`` x ``frequency``
            (Hz).
        """
        dims = ("response", "frequency")
        data = {"h1": (dims, self.h1, "response unit per excitation unit"),
                "h2": (dims, self.h2, "response unit per excitation unit"),
                "coherence": (dims, self.coherence, "-")}
        coords = {"frequency": ("frequency", self.frequency, "Hz"),
                  "response": ("response", np.array(self.responses, dtype=str), "-"),
                  "unit": ("response", np.array(self.units, dtype=str), "-")}
        return Arrays(data, coords, ("coherence",))

    def plot(self, *, max_frequency: float | None = None,
             axes: Sequence[Axes] | None = None) -> Figure:
        """Magnitude of H1 and H2 and the coherence of each response.

        Parameters
        ----------
        max_frequency : float, optional
            Upper end of the frequency axis (Hz); default the Nyquist frequency.
        axes : sequence of matplotlib Axes, optional
            Two per response (magnitude, coherence); a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_frf(self.frequency, self.h1, self.h2, self.coherence,
                        [f"{r} / {self.excitation}" for r in self.responses], self.units,
                        max_frequency=max_frequency, axes=axes)


def _pyfrf():
    try:
        import pyFRF  # an optional extra: drivetrain_mbs[correlation]
    except ImportError as exc:
        raise ImportError("FRF estimation needs sdypy-frf: pip install "
                          "'drivetrain_mbs[correlation]'") from exc
    return pyFRF


def _segment(length: int | None, samples: int) -> int:
    if length is None:
        return max(8, 2 ** int(np.log2(max(samples // 8, 8))))
    length = check_int(length, "segment_length", minimum=8)
    if length > samples:
        raise ModelError(f"{length} samples per segment, the signals have {samples}",
                         "segment_length")
    return length


def frf_from_arrays(excitation: np.ndarray, responses: np.ndarray, *, sampling_rate: float,
                    segment_length: int | None = None, overlap: float = 0.5,
                    window: FrfWindow = "hann", names: tuple[str, Sequence[str]] | None = None,
                    units: tuple[str, Sequence[str]] | None = None) -> FRFEstimate:
    """H1, H2 and coherence of responses to one excitation, from sampled arrays.

    Parameters
    ----------
    excitation : array_like, shape (n,)
        Excitation samples (its unit).
    responses : array_like, shape (n,) or (n_responses, n)
        Response samples (their unit).
    sampling_rate : float
        Samples per second (Hz).
    segment_length : int, optional
        Samples per Welch segment (the line spacing is ``sampling_rate /
        segment_length``); default the largest power of two giving at least eight
        segments.
    overlap : float, optional
        Fraction of a segment shared with the next (-), in [0, 1).
    window : {"hann", "hamming", "blackman", "none"}, optional
        Window of each segment.
    names : tuple, optional
        (excitation name, response names) for tables and figures.
    units : tuple, optional
        (excitation unit, response units).

    Returns
    -------
    FRFEstimate
        Frequencies, H1, H2 and coherence of each response.
    """
    x, y = _checked_arrays(excitation, responses)
    fs = check_real(sampling_rate, "sampling_rate", unit="Hz", minimum=0.0, strict_minimum=True)
    overlap = check_real(overlap, "overlap", unit="-", minimum=0.0, maximum=0.99)
    if window not in ("hann", "hamming", "blackman", "none"):
        raise ModelError(f"must be 'hann', 'hamming', 'blackman' or 'none', got {window!r}",
                         "window")
    nseg = _segment(segment_length, x.size)
    nover = min(int(round(overlap * nseg)), nseg - 1)
    h1, h2, coherence, version = _welch(x, y, nseg, nover, window)
    exc_name, resp_names = names or ("excitation", [f"response {i + 1}" for i in range(len(y))])
    exc_unit, resp_units = units or ("", [""] * len(y))
    return FRFEstimate(np.fft.rfftfreq(nseg, 1.0 / fs)[1:], h1, h2, coherence, exc_name,
                       tuple(resp_names), tuple(f"{u}/{exc_unit}" for u in resp_units),
                       1 + (x.size - nseg) // (nseg - nover), window, version)


def _checked_arrays(excitation: Any, responses: Any) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(excitation, dtype=float)
    y = np.atleast_2d(np.asarray(responses, dtype=float))
    if x.ndim != 1 or y.ndim != 2 or y.shape[1] != x.size or x.size < 16:
        raise ModelError(f"need one excitation of n >= 16 samples and responses of the same "
                         f"length, got {x.shape} and {y.shape}", "responses")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ModelError("the signals contain NaN or infinite values", "responses")
    if not np.std(x) > 0:
        raise ModelError("the excitation is constant: no FRF can be estimated", "excitation")
    return x, y


def _welch(x: np.ndarray, y: np.ndarray, nseg: int, nover: int, window: str):
    """H1, H2 and coherence on lines 1 to nseg / 2 (the 0 Hz line, removed by the
    segments' detrending, is dropped) and the estimator's name."""
    pyFRF = _pyfrf()
    # pyFRF takes whole-number rates only; H1, H2 and the coherence are ratios of spectra
    # with one common scaling, so they do not depend on the rate: pass 1 sample per
    # unit time and put the lines at the true frequencies (the caller).
    estimator = pyFRF.FRF(1, exc=x[None, None, :], resp=y[None, :, :], exc_type="f",
                          resp_type="d", window=window, fft_len=nseg, nperseg=nseg,
                          noverlap=nover)
    with np.errstate(divide="ignore", invalid="ignore"):
        h1, h2 = estimator.get_H1()[:, 0, 1:], estimator.get_H2()[:, 0, 1:]
        coherence = np.real(estimator.get_coherence())[:, 1:]
    return h1, h2, coherence, f"sdypy-frf (pyFRF {pyFRF.__version__})"


def estimate_frf(run: Any, excitation: str, responses: Sequence[str], *,
                 segment_length: int | None = None, overlap: float = 0.5,
                 window: FrfWindow = "hann") -> FRFEstimate:
    """H1, H2 and coherence between signals of a run (simulated or measured).

    Parameters
    ----------
    run : object
        Run with uniformly sampled ``time`` (s), ``signals`` and ``units`` (a
        `TimeResponse`, or measured data in that form).
    excitation : str
        Name of the excitation signal (e.g. a force).
    responses : sequence of str
        Names of the response signals (e.g. ``housing:<point>.acceleration``).
    segment_length : int, optional
        Samples per Welch segment; default the largest power of two giving at
        least eight segments.
    overlap : float, optional
        Fraction of a segment shared with the next (-).
    window : {"hann", "hamming", "blackman", "none"}, optional
        Window of each segment.

    Returns
    -------
    FRFEstimate
        One FRF row per response (response unit per excitation unit).
    """
    check_run(run, "run")
    time = np.asarray(run.time, dtype=float)
    step = np.diff(time)
    if np.ptp(step) > 1e-6 * step.mean():
        raise ModelError("the FRF needs uniform sampling; resample the run first", "run.time")
    if isinstance(responses, str) or not responses:
        raise ModelError("must be a non-empty sequence of signal names", "responses")
    x = samples(run, excitation, "excitation")
    y = np.array([samples(run, name, "responses") for name in responses])
    return frf_from_arrays(x, y, sampling_rate=1.0 / step.mean(), segment_length=segment_length,
                           overlap=overlap, window=window, names=(excitation, list(responses)),
                           units=(unit_of(run, excitation), [unit_of(run, n) for n in responses]))
