#!/usr/bin/python3
"""Plots of bench_register's CSV (Debian's python3-matplotlib).

usage: plot_bench_register.py bench_register.csv OUTDIR

Writes
  bench_register_pareto.png   total time vs error (COG error of tumour/ventricles, field p95)
                              with the Pareto front of brainshift's runs marked (the peer,
                              elastix, is plotted but not part of the front);
  bench_register_scaling.png  solve and warp time vs tets, log-log, fitted exponents;
  bench_register_threads.png  stage times with 1 and 2 threads.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        out = []
        for r in csv.DictReader(f):
            try:
                r["total_s"] = float(r["total_s"])
            except ValueError:
                continue
            if math.isnan(r["total_s"]) or r["total_s"] <= 0:
                continue
            for k in ("tets", "solve_s", "warp_s", "mesh_s", "tumour_cog_err_mm", "ventricles_cog_err_mm",
                      "field_err_p95_mm", "threads", "read_s", "setup_s", "write_s", "report_s"):
                r[k] = float(r[k])
            out.append(r)
        return out


def pareto(points):
    """Indices of the points no other point beats in both time and error."""
    front = []
    for i, (t, e) in enumerate(points):
        if not any((t2 <= t and e2 <= e) and (t2 < t or e2 < e) for j, (t2, e2) in enumerate(points) if j != i):
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])


def main():
    src, outdir = sys.argv[1], sys.argv[2]
    os.makedirs(outdir, exist_ok=True)
    rs = [r for r in rows(src) if r["group"] != "reference" and r["threads"] == 2]
    groups = sorted({r["group"] for r in rs})
    markers = dict(zip(groups, "osD^v<>ph*"))

    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2))
    for ax, key, label in ((axes[0], "cog", "worst COG error of tumour and ventricles (mm)"),
                           (axes[1], "field_err_p95_mm", "95th-percentile displacement error in the brain (mm)")):
        def err(r):
            return max(r["tumour_cog_err_mm"], r["ventricles_cog_err_mm"]) if key == "cog" else r[key]
        pts = [(r["total_s"], err(r)) for r in rs if r["group"] != "peer"]
        for g in groups:
            sel = [(r["total_s"], err(r)) for r in rs if r["group"] == g]
            ax.scatter([p[0] for p in sel], [p[1] for p in sel], marker=markers[g], s=40, label=g)
        for r in rs:
            ax.annotate(r["name"], (r["total_s"], err(r)), fontsize=6, xytext=(3, 3), textcoords="offset points")
        front = pareto(pts)
        ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], "k--", lw=1, label="Pareto front")
        ax.set_xscale("log")
        ax.set_xlabel("end to end (s, 2 threads; peer: elastix + transformix)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("brainshift register: time against error (bench_register)")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "bench_register_pareto.png"), dpi=110)

    # Scaling: the mesh-size sweep (same physics), solve and warp vs tets.
    ms = sorted([r for r in rs if r["group"] == "mesh"], key=lambda r: r["tets"])
    fig, ax = plt.subplots(figsize=(6.5, 5))
    for key, name in (("solve_s", "solve"), ("warp_s", "warp"), ("mesh_s", "mesh")):
        x = [r["tets"] for r in ms]
        y = [r[key] for r in ms]
        if len(x) >= 2 and all(v > 0 for v in y):
            lx, ly = [math.log(v) for v in x], [math.log(v) for v in y]
            n = len(lx)
            mx, my = sum(lx) / n, sum(ly) / n
            slope = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)
            ax.loglog(x, y, "o-", label=f"{name}: time ∝ tets^{slope:.2f}")
    ax.set_xlabel("tets")
    ax.set_ylabel("wall time (s)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax.set_title("time against mesh size (mesh sweep, 2 threads)")
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "bench_register_scaling.png"), dpi=110)

    # Threads: the 4 mm default with 1 and 2 threads.
    allr = rows(src)
    pair = [r for r in allr if r["name"] == "threads1_4"] + [r for r in allr if r["name"] == "mesh_4"]
    if len(pair) == 2:
        stages = ["read_s", "mesh_s", "setup_s", "solve_s", "warp_s", "write_s", "report_s"]
        fig, ax = plt.subplots(figsize=(7, 4))
        w = 0.38
        for k, r in enumerate(pair):
            ax.bar([i + (k - 0.5) * w for i in range(len(stages))], [r[s] for s in stages], w,
                   label=f"{int(r['threads'])} thread(s): total {r['total_s']:.1f} s")
        ax.set_xticks(range(len(stages)))
        ax.set_xticklabels([s[:-2] for s in stages])
        ax.set_ylabel("wall time (s)")
        ax.set_title("4 mm default registration, 1 vs 2 threads")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(outdir, "bench_register_threads.png"), dpi=110)


if __name__ == "__main__":
    main()
