"""Benchmark: housing FE assembly and Craig-Bampton reduction, bundled-housing load times.

Run: ``.venv/bin/python benchmarks/housing_reduction.py [--quick] [--large] [--no-baseline]
[--no-exudyn]``

Cases (each in a fresh process, so that its peak resident memory is its own):

1. the bundled EV housing mesh (Tet10, 119,193 DOFs) and, with gmsh installed, the same
   housing regenerated at a 32 mm element size (about 100,000 DOFs): assembly and
   reduction (8 bores, 48 fixed-interface modes) with the native path (one sparse
   Cholesky factorisation for constraint modes and Lanczos; PARDISO with the
   ``pardiso`` extra installed, else CHOLMOD);
2. baselines in the same run, on the same mesh as case 1: the native path with
   cholespy's CHOLMOD factorisation (the factorisation before PARDISO), and
   ``exudyn.FEM.FEMinterface.ComputeHurtyCraigBamptonModes`` (SuperLU, factorising
   twice), with the ratios;
3. ``--large`` (needs gmsh): the vehicle housing (9 bores, 48 modes) from its bundled mesh
   (124,296 DOFs) and generated at 10 mm (568,185 DOFs) and 7 mm (1,103,202 DOFs), for the
   scaling to a million DOFs and beyond; the mesh generation time is printed apart;
4. loading each bundled reduced housing (``housing_models.catalog.load``) against a bare
   ``numpy.load`` of the same file.

``--quick`` reduces a small generated housing instead (needs gmsh) for a fast check.
Peak memory is the process's maximum resident set size (ru_maxrss), which includes the
sparse factor held by the C libraries. A case whose resident memory passes
``--memory-limit`` (default 16 GB) is stopped and reported.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import resource
import time

LARGE_SIZES = ("0.01", "0.007")
"""Element sizes (m) of the generated vehicle housings of ``--large``."""


def _reduce_case(args):
    box_name, source, method, solver, n_modes = args
    import drivetrain_mbs as dm
    import housing_models as hm
    from housing_models.spec import HousingSpec
    spec = HousingSpec.for_gearbox(getattr(dm.examples, box_name)())
    t0 = time.perf_counter()
    if source == "catalog":
        mesh = hm.catalog.load_mesh(box_name)
    else:
        from housing_models.generate import generate
        mesh = generate(spec, float(source))
    t1 = time.perf_counter()
    fe = hm.assemble(mesh, dm.Material.aluminium())
    t2 = time.perf_counter()
    peak_assembled = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
    housing = hm.reduce_housing(fe, spec.bores, spec.foot_interfaces(), n_modes, method=method,
                                n_shapes=0, solver=solver)
    t3 = time.perf_counter()
    return {"box": box_name, "mesh": source, "method": method, "solver": solver,
            "dofs": fe.n_dofs, "bores": len(spec.bores), "mesh_s": t1 - t0,
            "assemble_s": t2 - t1, "reduce_s": t3 - t2, "assembled_gb": peak_assembled,
            "peak_gb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6,
            "f1_hz": float(housing.eigenfrequencies(1)[0])}


def _load_case(name):
    import numpy as np
    import housing_models as hm
    path = hm.catalog.path(name)
    t0 = time.perf_counter()
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    t1 = time.perf_counter()
    housing = hm.catalog.load(name)
    t2 = time.perf_counter()
    return {"name": name, "numpy_s": t1 - t0, "load_s": t2 - t1, "coords": housing.n_coordinates,
            "members": len(arrays)}


def _child(func, arg, conn):
    conn.send(func(arg))
    conn.close()


def _rss_gb(pid: int) -> float:
    try:
        with open(f"/proc/{pid}/status") as status:
            for line in status:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) * 1024 / 1e9
    except OSError:
        pass
    return 0.0


def _run(func, arg, memory_limit_gb: float = float("inf")):
    """Run ``func(arg)`` in a fresh process; None if its resident memory passed the limit."""
    ctx = mp.get_context("spawn")
    receive, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(func, arg, send))
    proc.start()
    send.close()
    while not receive.poll(0.5):
        if _rss_gb(proc.pid) > memory_limit_gb:
            proc.terminate()
            proc.join()
            return None
        if not proc.is_alive() and not receive.poll(0.5):
            raise RuntimeError(f"the benchmark case {arg} died (exit code {proc.exitcode})")
    result = receive.recv()
    proc.join()
    return result


def _cases(args, solver_name: str, gmsh: bool) -> list[tuple]:
    if args.quick:
        cases = [("ev_two_stage", "0.06", "native", "auto", 24)]
        if not args.no_baseline:
            cases += [("ev_two_stage", "0.06", "native", "cholmod", 24),
                      ("ev_two_stage", "0.06", "exudyn", "auto", 24)]
        return cases
    cases = [("ev_two_stage", "catalog", "native", "auto", 48)]
    if gmsh:
        cases.append(("ev_two_stage", "0.032", "native", "auto", 48))
    if not args.no_baseline:
        if solver_name != "cholmod":
            cases.append(("ev_two_stage", "catalog", "native", "cholmod", 48))
        if not args.no_exudyn:
            cases.append(("ev_two_stage", "catalog", "exudyn", "auto", 48))
    if args.large and gmsh:
        cases.append(("vehicle_3axis", "catalog", "native", "auto", 48))
        cases += [("vehicle_3axis", size, "native", "auto", 48) for size in LARGE_SIZES]
    return cases


def _print_case(r: dict, solver_name: str) -> None:
    solver = solver_name if r["solver"] == "auto" else r["solver"]
    solver = "superlu" if r["method"] == "exudyn" else solver
    mesh = r["mesh"] if r["mesh"] == "catalog" else f"{float(r['mesh']) * 1e3:g} mm"
    print(f"reduce  {r['box']:13s} {mesh:8s} {r['method']:6s} {solver:8s} {r['dofs']:9,d} DOFs "
          f"{r['bores']} bores  mesh {r['mesh_s']:6.1f} s  assemble {r['assemble_s']:6.1f} s  "
          f"reduce {r['reduce_s']:6.1f} s  assemble+reduce "
          f"{r['assemble_s'] + r['reduce_s']:6.1f} s  peak {r['peak_gb']:5.2f} GB "
          f"(assembled {r['assembled_gb']:5.2f} GB)  f1 {r['f1_hz']:7.1f} Hz", flush=True)


def _print_ratios(results: list[dict]) -> None:
    by = {(r["box"], r["mesh"], r["method"], r["solver"]): r for r in results}
    native = by.get(("ev_two_stage", "catalog", "native", "auto"))
    for key, label in [(("ev_two_stage", "catalog", "native", "cholmod"), "native CHOLMOD"),
                       (("ev_two_stage", "catalog", "exudyn", "auto"), "exudyn.FEM")]:
        if native and key in by:
            ratio = by[key]["reduce_s"] / native["reduce_s"]
            print(f"ratio   EV catalog mesh: {label} / native reduction time = {ratio:.2f}")
    large = [r for r in results if r["box"] == "vehicle_3axis"]
    if native and large:
        big = max(large, key=lambda r: r["dofs"])
        total = big["assemble_s"] + big["reduce_s"]
        t_ratio = total / (native["assemble_s"] + native["reduce_s"])
        print(f"ratio   {big['dofs']:,d} / {native['dofs']:,d} DOFs: assemble+reduce time "
              f"{t_ratio:.1f}, peak memory {big['peak_gb'] / native['peak_gb']:.1f}")


def main() -> None:
    """Run the benchmark and print its figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small generated housing only")
    parser.add_argument("--large", action="store_true",
                        help="also the vehicle housing up to 1.1 million DOFs (needs gmsh)")
    parser.add_argument("--no-baseline", action="store_true",
                        help="skip the CHOLMOD and exudyn.FEM baselines")
    parser.add_argument("--no-exudyn", action="store_true",
                        help="skip the exudyn.FEM baseline (minutes on the catalog mesh)")
    parser.add_argument("--memory-limit", type=float, default=16.0,
                        help="stop a case whose resident memory passes this (GB)")
    args = parser.parse_args()
    from housing_models.generate import gmsh_available
    from housing_models.solvers import sparse_solver
    solver_name = sparse_solver()
    print(f"sparse factorisation: {solver_name}", flush=True)
    results = []
    for case in _cases(args, solver_name, gmsh_available()):
        r = _run(_reduce_case, case, args.memory_limit)
        if r is None:
            print(f"reduce  {case}: stopped, resident memory passed {args.memory_limit:g} GB",
                  flush=True)
            continue
        results.append(r)
        _print_case(r, solver_name)
    _print_ratios(results)
    import housing_models as hm
    for name in hm.catalog.names():
        r = _run(_load_case, name)
        print(f"load    {name:14s} {r['coords']:4d} coordinates  ReducedHousing.load "
              f"{r['load_s'] * 1e3:6.1f} ms  bare numpy.load {r['numpy_s'] * 1e3:6.1f} ms  "
              f"ratio {r['load_s'] / r['numpy_s']:.2f}")


if __name__ == "__main__":
    main()
