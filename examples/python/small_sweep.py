"""A small sweep in plain numpy: the paper's helix over true payload masses and initial mass
estimates, flown in parallel Python threads (the GIL is released while C++ integrates), into
a structured array written as CSV.

    PYTHONPATH=build/python python3 examples/python/small_sweep.py --out out/python-sweep
"""
import argparse
import concurrent.futures
import itertools
import os
import pathlib

import numpy as np

import slung

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/python-sweep", help="output directory")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    scenario = slung.load_scenario(ROOT / "examples/scenarios/paper-helix-1kg.yaml")
    masses = [0.5, 0.75, 1.0]
    estimates = [0.0, 0.5]
    grid = list(itertools.product(masses, estimates))

    def fly(point):
        mass, estimate = point
        return slung.simulate(scenario, **{"payload.mass": mass,
                                           "controller.initial_mass_estimate": estimate,
                                           "simulation.duration": 10}).summary

    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        summaries = list(pool.map(fly, grid))

    table = np.zeros(len(grid), dtype=[("payload_mass", "f8"), ("initial_estimate", "f8"),
                                       ("iae_x", "f8"), ("iae_z", "f8"), ("peak_swing", "f8"),
                                       ("final_estimate", "f8")])
    for i, ((mass, estimate), s) in enumerate(zip(grid, summaries)):
        table[i] = (mass, estimate, s["iae"]["x"], s["iae"]["z"], s["peak_swing"],
                    s["final_mass_estimate"])
    csv = out / "sweep.csv"
    np.savetxt(csv, table, delimiter=",", header=",".join(table.dtype.names), comments="",
               fmt="%.10g")
    print(f"{len(table)} flights, wrote {csv}")
    print(" ".join(f"{n:>16s}" for n in table.dtype.names))
    for row in table:
        print(" ".join(f"{v:16.4f}" for v in row))
    # The estimate converges towards each true mass.
    assert np.all(np.abs(table["final_estimate"] - table["payload_mass"]) < 0.1)


if __name__ == "__main__":
    main()
