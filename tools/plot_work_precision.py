#!/usr/bin/env python3
"""Work-precision diagrams of the stiff FMUs from the table written by
`cargo bench --bench stiff_methods -- --work-precision docs/work-precision.csv`:
one PNG per component in docs/ (rows: input derivatives / inputs held; columns: error of the
peak force, of the energy per cycle, of the state trajectory, each against instructions per
1 ms communication step), and the markdown table of docs/stiff-integrator-choice.md on stdout.

    .venv/bin/python tools/plot_work_precision.py [docs/work-precision.csv]
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RULE = 1e-3  # the accuracy rule on the peak force and the energy per cycle
FILES = {
    "TunableDamper v5": "docs/work-precision-damper.png",
    "HydroPneumaticSuspension v4": "docs/work-precision-strut.png",
}
ERRORS = [
    ("peak_error", "peak force"),
    ("energy_error", "energy per cycle"),
    ("trajectory_error", "state trajectory (worst state / range)"),
]
STYLE = {"ROS2": "v-", "ROS3": "s-", "ROS34PW2": "o-", "RODAS4": "^-"}


def main(path):
    rows = list(csv.DictReader(open(path)))
    by = defaultdict(list)
    for r in rows:
        by[(r["component"], r["inputs"], r["method"])].append(r)
    for component, png in FILES.items():
        fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), sharex=True)
        for i, inputs in enumerate(["derivatives", "held"]):
            for j, (key, label) in enumerate(ERRORS):
                ax = axes[i][j]
                for method, style in STYLE.items():
                    pts = by.get((component, inputs, method), [])
                    if not pts:
                        continue
                    x = [float(p["instructions"]) / 1e3 for p in pts]
                    y = [max(float(p[key]), 1e-12) for p in pts]
                    ax.loglog(x, y, style, label=method, markersize=4)
                    for p, xi, yi in zip(pts, x, y):
                        ax.annotate(
                            f"{float(p['rtol']):.0e}".replace("e-0", "e-"),
                            (xi, yi),
                            fontsize=6,
                            textcoords="offset points",
                            xytext=(3, 3),
                        )
                        if p["proxy"] == "true":
                            ax.plot([xi], [yi], "x", color="gray", markersize=6)
                if key != "trajectory_error":
                    ax.axhline(RULE, color="red", lw=0.8, ls="--")
                ax.set_title(f"{label}, inputs {inputs}", fontsize=9)
                ax.grid(True, which="both", lw=0.3)
                if i == 1:
                    ax.set_xlabel("k instructions per 1 ms communication step")
                if j == 0:
                    ax.set_ylabel("relative error vs rtol 1e-10")
        axes[0][0].legend(fontsize=8)
        fig.suptitle(
            f"{component}: work-precision, 10 s in 1 ms steps (labels: rtol; x: proxy count; "
            "red: the 1e-3 rule)",
            fontsize=10,
        )
        fig.tight_layout()
        fig.savefig(png, dpi=110)
        print(f"wrote {png}", file=sys.stderr)
    print("| component | inputs | method | rtol | steps | rej | RHS | k instr. | peak err | energy err | trajectory err |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        instr = f"{float(r['instructions']) / 1e3:.1f}" + (" (proxy)" if r["proxy"] == "true" else "")
        print(
            f"| {r['component']} | {r['inputs']} | {r['method']} | {float(r['rtol']):.0e} | "
            f"{float(r['steps']):.2f} | {float(r['rejected']):.2f} | {float(r['rhs']):.1f} | {instr} | "
            f"{float(r['peak_error']):.1e} | {float(r['energy_error']):.1e} | {float(r['trajectory_error']):.1e} |"
        )


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "docs/work-precision.csv")
