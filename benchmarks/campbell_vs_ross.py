"""Campbell diagram of Friswell's Example 5.9.1 rotor: drivetrain_mbs against ROSS, same process.

Run: python benchmarks/campbell_vs_ross.py [--repeat N]
(ROSS is the optional ``benchmark`` extra: pip install 'drivetrain_mbs[benchmark]'; without
it the script says so and measures drivetrain_mbs and its accuracy only.)

Issue 20's acceptance: 200 speeds from 0 to 10,000 rev/min, drivetrain_mbs >= 10x faster
than ROSS's ``Rotor.run_campbell`` in the same run, frequencies equal to the full
(unreduced) problem within 1e-4 (relative).

The rotor: Friswell, Penny, Garvey & Lees, "Dynamics of Rotating Machines" (2010),
Example 5.9.1 (tests/test_rotor_modal.py): in ROSS as six Timoshenko shaft elements (the
book's model), in drivetrain_mbs with the default element length (60 elements, 366
coordinates) and, for the frequency cross-check, also with ROSS's six elements. Both run
with one BLAS thread. drivetrain_mbs's time is the whole ``dm.campbell`` call: model
build, static solve, linearization, reduced sweep, full check solves, tracking, labels.

Accuracy: every one of the 200 x n_modes frequencies is compared with the full problem
at its speed, solved by shift-invert Arnoldi (`modal_basis.full_frequencies`), which is
itself compared with the dense eigen-solve of the first-order system
(`modal._complex_modes`, what `dm.modal` uses) at three speeds.
"""

import argparse
import math
import statistics
import time
import warnings

import numpy as np
from threadpoolctl import threadpool_limits

import drivetrain_mbs as dm
from drivetrain_mbs.analyses.linearization import linearize
from drivetrain_mbs.analyses.modal import _complex_modes
from drivetrain_mbs.analyses.modal_basis import frequency_error, full_frequencies, rest_modes
from drivetrain_mbs.units import rpm

warnings.simplefilter("ignore", DeprecationWarning)

SPEEDS_RPM = np.linspace(0.0, 10_000.0, 200)
N_MODES = 12  # covers ROSS's six frequencies (two bending pairs ... and the torsion mode) and more
ROSS_FREQUENCIES = 6  # ROSS's run_campbell default


def friswell_rotor() -> dm.Gearbox:
    """Example 5.9.1 as in tests/test_rotor_modal.py (which needs pytest, not in this extra)."""
    steel = dm.Material("friswell_steel", 211e9, 211 / (2 * 81.2) - 1, 7810.0)

    def disk(name, position, diameter, width=0.07, bore=0.05):
        r_o, r_i = diameter / 2, bore / 2
        m = steel.density * math.pi * (r_o ** 2 - r_i ** 2) * width
        return dm.Disk(name, "rotor", position, m, m * (r_o ** 2 + r_i ** 2) / 2,
                       m * (3 * (r_o ** 2 + r_i ** 2) + width ** 2) / 12)

    k = dm.ConstantStiffness(radial=1e6, axial=1e6)
    return dm.Gearbox(
        shafts=[dm.Shaft("rotor", [dm.ShaftSegment(1.5, 0.05)], material=steel)], gears=[],
        meshes=[], bearings=[dm.Bearing("L", "rotor", 0.0, k), dm.Bearing("R", "rotor", 1.5, k)],
        disks=[disk("D1", 0.5, 0.28), disk("D2", 1.0, 0.35)])


def ross_rotor(rs):
    """Example 5.9.1 in ROSS: six 0.25 m elements, disks at nodes 2 and 4, 1 MN/m bearings."""
    steel = rs.Material(name="friswell_steel", rho=7810.0, E=211e9, G_s=81.2e9)
    shaft = [rs.ShaftElement(L=0.25, idl=0.0, odl=0.05, material=steel, shear_effects=True,
                             rotary_inertia=True, gyroscopic=True) for _ in range(6)]
    disks = [rs.DiskElement.from_geometry(n=2, material=steel, width=0.07, i_d=0.05, o_d=0.28),
             rs.DiskElement.from_geometry(n=4, material=steel, width=0.07, i_d=0.05, o_d=0.35)]
    bearings = [rs.BearingElement(n=n, kxx=1e6, kyy=1e6, cxx=0.0) for n in (0, 6)]
    return rs.Rotor(shaft, disks, bearings)


def import_ross():
    try:
        import ross as rs  # local: optional benchmark dependency
    except ImportError:
        return None
    return rs


def ours(options, repeat):
    """dm.campbell over the sweep, timed ``repeat`` times; the last result and all times."""
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = dm.campbell(friswell_rotor(), speeds=SPEEDS_RPM * rpm, options=options,
                             n_modes=N_MODES)
        times.append(time.perf_counter() - start)
    return result, times


def full_problem_error(result, options):
    """Largest relative error of every tracked frequency against the full problem at its speed."""
    lin = linearize(friswell_rotor(), dm.OperatingPoint(0.0, 0.0), options=options)
    scale = float(np.sqrt(max(rest_modes(lin)[0][-1], 0.0)))
    start = time.perf_counter()
    full = np.array([full_frequencies(lin, s, N_MODES, scale) for s in result.speeds])
    t_full = time.perf_counter() - start
    errors = [frequency_error(np.sort(f), g) for f, g in zip(result.frequencies, full)]
    worst = int(np.argmax(errors))
    dense = []
    for i in (0, len(result.speeds) // 2, len(result.speeds) - 1):
        g = lin.model.gyroscopic(1.0)[np.ix_(lin.free, lin.free)]
        f, _ = _complex_modes(lin.mass, lin.damping + result.speeds[i] * g, lin.stiffness, scale=scale)
        dense.append(frequency_error(full[i], f[:N_MODES]))
    return lin.size, max(errors), result.speeds[worst], t_full, max(dense)


def ross_campbell(rs):
    """ROSS's run_campbell over the sweep: frequencies (Hz) and the time."""
    rotor = ross_rotor(rs)
    start = time.perf_counter()
    camp = rotor.run_campbell(SPEEDS_RPM * np.pi / 30, frequencies=ROSS_FREQUENCIES)
    return np.asarray(camp.wd) / (2 * np.pi), time.perf_counter() - start


def side_by_side(rs, options, repeat):
    """Ours and ROSS's alternately (the machine's load then weighs on both alike)."""
    t_ours, t_ross, result, ross_hz = [], [], None, None
    for _ in range(repeat):
        result, t = ours(options, 1)
        t_ours += t
        if rs is not None:
            ross_hz, t = ross_campbell(rs)
            t_ross.append(t)
    return result, t_ours, ross_hz, t_ross


def against_ross(ross_hz, result):
    """Largest relative distance of each ROSS frequency to the nearest of ours, same speed."""
    ours_hz = result.frequencies
    dist = np.abs(ross_hz[:, :, None] - ours_hz[:, None, :]).min(axis=2)
    return float(np.max(dist / ross_hz))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="timed runs of each (median kept)")
    args = parser.parse_args()
    default = dm.BuildOptions(input_boundary="torque")
    coarse = dm.BuildOptions(input_boundary="torque", max_element_length=0.25)
    rs = import_ross()
    print(f"Friswell Example 5.9.1, {len(SPEEDS_RPM)} speeds 0-10,000 rpm, one BLAS thread")
    with threadpool_limits(1):
        ours(default, 1)  # warm-up: imports, Exudyn start-up, numba
        result, t_ours, ross_hz, t_ross = side_by_side(rs, default, args.repeat)
        size, error, at, t_full, dense = full_problem_error(result, default)
        coarse_result, _ = ours(coarse, 1)
    ours_s = statistics.median(t_ours)
    print(f"drivetrain_mbs dm.campbell, {N_MODES} branches, {size} coordinates: {ours_s:.3f} s "
          f"(runs {', '.join(f'{t:.3f}' for t in t_ours)}); basis {result.basis_size} vectors, "
          f"reported reduction error {result.reduction_error:.1e}")
    print(f"  largest frequency error against the full problem, all {len(SPEEDS_RPM)} speeds x "
          f"{N_MODES} branches: {error:.2e} (at {at / rpm:.0f} rpm)  [acceptance <= 1e-4]")
    print(f"  the full problem by shift-invert Arnoldi at every speed: {t_full:.2f} s "
          f"({t_full / ours_s:.0f}x the reduced sweep); it agrees with the dense eigen-solve "
          f"to {dense:.1e} at 0, 5,000 and 10,000 rpm")
    if rs is None:
        print("ROSS (ross-rotordynamics) is not installed: no side-by-side timing; "
              "pip install 'drivetrain_mbs[benchmark]'")
        return
    ross_s = statistics.median(t_ross)
    print(f"ROSS {rs.__version__} Rotor.run_campbell, {ROSS_FREQUENCIES} frequencies: {ross_s:.2f} s "
          f"(runs {', '.join(f'{t:.2f}' for t in t_ross)}, alternating with ours)")
    pairs = [r / o for r, o in zip(t_ross, t_ours)]
    print(f"  speed-up of drivetrain_mbs: {ross_s / ours_s:.1f}x (medians; run by run "
          f"{', '.join(f'{p:.0f}x' for p in pairs)})  [acceptance >= 10x]")
    print(f"  ROSS's frequencies against ours, nearest branch at each speed: "
          f"{against_ross(ross_hz, coarse_result):.1e} with ROSS's six elements, "
          f"{against_ross(ross_hz, result):.1e} with our default 60")


if __name__ == "__main__":
    main()
