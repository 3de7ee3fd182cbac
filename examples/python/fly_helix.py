"""The paper's helix (Sec. IV-B) with a 1 kg payload the controller does not know, flown in
one call and plotted with matplotlib: the path against the reference, the swing angles and
the mass estimate.

    PYTHONPATH=build/python python3 examples/python/fly_helix.py --out out/python-helix
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import slung  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/python-helix", help="output directory")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    result = slung.simulate(ROOT / "examples/scenarios/paper-helix-1kg.yaml")
    log, summary = result.log, result.summary
    print(f"{result.scenario.name}: IAE x {summary['iae']['x']:.4f} y {summary['iae']['y']:.4f} "
          f"z {summary['iae']['z']:.4f}, final m_hat {summary['final_mass_estimate']:.4f} kg")

    fig = plt.figure(figsize=(11, 6), constrained_layout=True)
    grid = fig.add_gridspec(2, 2, width_ratios=[1.3, 1])
    ax = fig.add_subplot(grid[:, 0], projection="3d")
    ax.plot(log["x_d"], log["y_d"], log["z_d"], "k--", lw=1, label="reference")
    ax.plot(log["x"], log["y"], log["z"], lw=1.5, label="quadrotor")
    ax.plot(log["xl"], log["yl"], log["zl"], lw=1, label="payload")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.legend(loc="upper left", fontsize=8)
    ax = fig.add_subplot(grid[0, 1])
    ax.plot(log["t"], log["alpha"], label="alpha")
    ax.plot(log["t"], log["beta"], label="beta")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("swing angle (rad)")
    ax.legend()
    ax = fig.add_subplot(grid[1, 1])
    ax.plot(log["t"], log["m_hat"], label="estimate")
    ax.axhline(1.0, color="k", ls="--", lw=1, label="true mass")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("payload mass (kg)")
    ax.legend()
    fig.suptitle("paper helix, 1 kg payload, var_param controller")
    png = out / "helix.png"
    fig.savefig(png, dpi=100)
    print(f"wrote {png}")
    assert summary["final_position_error"]["norm"] < 0.1, "the flight did not track the helix"


if __name__ == "__main__":
    main()
