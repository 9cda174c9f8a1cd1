#!/usr/bin/env python3
"""The paper's slip figure (El Hadri et al., Fig. 4) from Python: the braking scenario
with the adaptive sliding-mode ABS on (as written) and off (controller.type none),
the wheel slip against time with the 15 % reference.

    PYTHONPATH=build/src/python /usr/bin/python3 docs/examples/paper_slip.py --out slip.png
"""
import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import tractionlab as tl  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default=ROOT / "scenarios" / "paper" / "elhadri-braking.yaml")
    ap.add_argument("--out", default="paper_slip.png")
    a = ap.parse_args()

    on = tl.run(tl.load(a.scenario))
    off = tl.run(tl.load(a.scenario, overrides={"controller.type": "none"}))

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(off["t"], off["w0_slip"], color="tab:red", label="ABS off (driver torque)")
    ax.plot(on["t"], on["w0_slip"], color="tab:blue", label="ABS on (adaptive SMC)")
    ax.axhline(0.15, color="k", ls="--", lw=0.8, label="reference s_d = 0.15")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("slip s = (v - r w) / v [1]")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title("El Hadri et al., braking: wheel slip (Fig. 4)")
    ax.legend(loc="center left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    for label, r in [("on", on), ("off", off)]:
        print(f"ABS {label}: mean deceleration {r.summary['mean_decel_mps2']:.2f} m/s^2, "
              f"wheel locked {r.summary['wheel_lock_time_s']:.3f} s, distance {r.summary['final_distance_m']:.1f} m")
    print(f"figure: {a.out}")


if __name__ == "__main__":
    main()
