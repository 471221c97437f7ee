#!/usr/bin/python3
"""Plots bench_accuracy's cost curves from a bench/run.sh results JSON: plot_accuracy.py IN.json OUT.png

One panel per mesh: CPU time per direction (2 threads; wall time in results written before CPU time was
recorded) against mean true force error (relative to |F|, against the jittered
reference), for the classic first-hit pixel array (pixel centres, R/64 .. R/4096) and for facetray's settings
(the line joins its Pareto front: no faster setting is more accurate)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display on build machines
import matplotlib.pyplot as plt  # noqa: E402


def cost(r):
    """ms per direction: CPU time, the goal's measure, where the run recorded it."""
    return 1e3 * r.get("cpu_seconds_per_direction", r["seconds_per_direction"])


def front(points):
    out = []
    for t, e in sorted(points):
        if not out or e < out[-1][1]:
            out.append((t, e))
    return out


def main():
    src, dst = sys.argv[1], sys.argv[2]
    with open(src) as f:
        acc = json.load(f)["accuracy"]
    models = acc["models"]
    fig, axes = plt.subplots(1, len(models), figsize=(5.5 * len(models), 4.5), squeeze=False)
    for ax, (name, m) in zip(axes[0], models.items()):
        for method, style, colour in (("classic", "s--", "tab:orange"), ("facetray", "o", "tab:blue")):
            pts = [(cost(r), r["srp_force_rel_mean"]) for r in m["rows"] if r["method"] == method]
            ax.loglog([p[1] for p in pts], [p[0] for p in pts], style if method == "classic" else "o",
                      color=colour, alpha=0.9 if method == "classic" else 0.5,
                      label="classic first-hit array (pixel centres)" if method == "classic" else "facetray settings")
            if method == "facetray":
                fr = front(pts)
                ax.loglog([p[1] for p in fr], [p[0] for p in fr], "-", color=colour, label="facetray, best per cost")
        for r in m["rows"]:
            if r["method"] == "classic":
                ax.annotate(r["label"], (r["srp_force_rel_mean"], cost(r)), fontsize=7,
                            xytext=(3, 3), textcoords="offset points", color="tab:orange")
        for target in (1e-2, 1e-3, 1e-4):
            ax.axvline(target, color="grey", lw=0.5, ls=":")
        ax.invert_xaxis()
        ax.set_title(f"{name} ({m['triangles']} triangles)")
        ax.set_xlabel("mean true SRP force error / |F| (vs jittered reference)")
        ax.set_ylabel("CPU ms per direction (2 threads)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"CPU time vs accuracy: {acc['truth']}", fontsize=9)
    fig.tight_layout()
    tmp = dst + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, dst)
    print(f"accuracy plot: {dst}")


if __name__ == "__main__":
    main()
