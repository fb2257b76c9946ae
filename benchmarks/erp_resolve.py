"""Cost of the resolved ERP maximum (`erp_spectrum(..., resolve=True)`, issue 15).

Run: python benchmarks/erp_resolve.py
The setting of ``drivetrain-mbs run erp``: the EV axle with its flexible housing,
1,000-9,000 rpm in 161 speeds, 2 mesh harmonics, `DampingSpec()`. Printed, all in
the same run: the forced response (the baseline), the ERP on the grid alone, the
ERP with its maximum resolved (and the extra speeds it took), and the nearest-mode
labels of the resolved peaks (one complex eigen-solve of the model).
"""

import time

import numpy as np

import drivetrain_mbs as dm
from drivetrain_mbs.units import rpm


def timed(call):
    start = time.perf_counter()
    out = call()
    return out, time.perf_counter() - start


def main() -> None:
    box = dm.examples.ev_two_stage()
    speeds = np.linspace(1000, 9000, 161) * rpm
    options = dm.BuildOptions(housing="flexible")
    fr, t_fr = timed(lambda: dm.forced_response(box, speeds=speeds, options=options,
                                                resolve=False))
    _, t_grid = timed(lambda: dm.erp_spectrum(fr, resolve=False))
    spectrum, t_resolved = timed(lambda: dm.erp_spectrum(fr))
    _, t_modes = timed(lambda: spectrum.resolved_peaks(count=1))
    print(f"forced response (161 speeds, baseline): {t_fr:.2f} s")
    print(f"ERP on the grid:                        {t_grid:.3f} s")
    print(f"ERP with the resolved maximum:          {t_resolved:.2f} s "
          f"({spectrum.refinement.evaluations} extra speeds; "
          f"{t_resolved / t_fr:.2f}x the forced response)")
    print(f"nearest-mode labels (once per spectrum): {t_modes:.2f} s")
    print(spectrum.describe())


if __name__ == "__main__":
    main()
