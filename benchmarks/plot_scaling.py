#!/usr/bin/env python3
"""Plots the MPC scaling benchmark: median CPU time per step against P and against M.

Usage: /usr/bin/python3 plot_scaling.py JSON [PNG]   (PNG defaults to mpc_scaling.png)

JSON is the Google Benchmark output of mpc_scaling (benchmarks/mpc_scaling.cpp, built with
AMPC_BENCH_SCALING=ON, e.g. by the release preset):

  build/release/benchmarks/mpc_scaling --benchmark_repetitions=5 \
      --benchmark_report_aggregates_only=true \
      --benchmark_out=mpc_scaling.json --benchmark_out_format=json

The PNG has two log-log panels, time per step against P at M = 10 and against M at P = 70, for
LinearMpc and AdaptiveMpc; the legend gives each curve's growth exponent, the least-squares
slope of log(time) on log(P) or log(M) over the sweep, and the slope between its two largest
sizes. The medians with the QP iterations per step (a Markdown table, as in
docs/benchmarks.md), the exponents and the slopes between neighbouring sizes are also printed.
Needs Debian's python3-matplotlib.
"""

import json
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NAME = re.compile(r"BM_(Linear|Adaptive)MpcScaling<(\d+), *(\d+)>")
CONTROLLERS = [("Linear", "LinearMpc", "tab:blue", "o"),
               ("Adaptive", "AdaptiveMpc", "tab:red", "s")]
SWEEPS = [("P", 0, "M", 10, "prediction horizon P (M = 10)"),
          ("M", 1, "P", 70, "control horizon M (P = 70)")]
TO_MICROSECONDS = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}


def load(path):
    """{(controller, P, M): (median CPU time per step in µs, QP iterations per step)}."""
    with open(path) as handle:
        report = json.load(handle)
    medians = {}
    for run in report["benchmarks"]:
        if run.get("run_type") != "aggregate" or run.get("aggregate_name") != "median":
            continue
        match = NAME.match(run["run_name"])
        if match is None:
            continue
        if run.get("error_occurred"):
            sys.exit(f"{run['run_name']}: {run.get('error_message', 'error')}")
        key = (match.group(1), int(match.group(2)), int(match.group(3)))
        medians[key] = (run["cpu_time"] * TO_MICROSECONDS[run["time_unit"]],
                        run.get("qp_iterations", float("nan")))
    if not medians:
        sys.exit(f"{path}: no BM_*MpcScaling medians (run with --benchmark_repetitions)")
    return medians


def sweep(medians, controller, index, fixed):
    """Sizes and times along one sweep, sorted by size."""
    points = sorted((key[1 + index], value[0]) for key, value in medians.items()
                    if key[0] == controller and key[2 - index] == fixed)
    return np.array([p[0] for p in points], float), np.array([p[1] for p in points])


def exponent(sizes, times):
    """Least-squares slope of log(time) against log(size)."""
    return float(np.polyfit(np.log(sizes), np.log(times), 1)[0])


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    output = sys.argv[2] if len(sys.argv) == 3 else "mpc_scaling.png"
    medians = load(sys.argv[1])

    print("| P × M | " + " | ".join(f"`{label}` (QP iterations/step)"
                                   for _, label, _, _ in CONTROLLERS) + " |")
    print("|---|" + "---|" * len(CONTROLLERS))
    sizes = sorted({key[1:] for key in medians}, key=lambda pm: (pm[1] != 10, pm[1], pm[0]))
    for p, m in sizes:
        cells = [f"{medians[(c, p, m)][0]:.3g} µs ({medians[(c, p, m)][1]:.2f})"
                 if (c, p, m) in medians else "–" for c, _, _, _ in CONTROLLERS]
        print(f"| {p} × {m} | " + " | ".join(cells) + " |")

    figure, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    for axis, (name, index, fixed_name, fixed, xlabel) in zip(axes, SWEEPS):
        for controller, label, colour, marker in CONTROLLERS:
            x, t = sweep(medians, controller, index, fixed)
            if len(x) < 2:
                continue
            slope = exponent(x, t)
            local = np.diff(np.log(t)) / np.diff(np.log(x))
            print(f"{label}, {name} sweep ({fixed_name} = {fixed}): exponent {slope:.2f}; "
                  "between neighbours " + ", ".join(f"{s:.2f}" for s in local))
            axis.loglog(x, t, marker=marker, color=colour,
                        label=f"{label}: fit ${name}^{{{slope:.2f}}}$, "
                        f"{x[-2]:g}→{x[-1]:g}: ${name}^{{{local[-1]:.2f}}}$")
            axis.set_xticks(x)
            axis.set_xticklabels([f"{v:g}" for v in x])
        axis.minorticks_off()
        axis.set_xlabel(xlabel)
        axis.set_ylabel("median CPU time per step [µs]")
        axis.grid(True, which="both", alpha=0.3)
        axis.legend()
    figure.suptitle("MPC step, pendulum model (Nx = 4, Nu = 2, Ny = 2), square-wave reference")
    figure.savefig(output, dpi=110)
    print(f"wrote {output}")


if __name__ == "__main__":
    main()
