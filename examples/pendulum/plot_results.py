#!/usr/bin/env python3
"""Plots the CSV files written by pendulum_demo like the paper's Figures 5, 8, 9 and 10.

Usage: plot_results.py [DIR]   (DIR defaults to ./pendulum_results)

Reads DIR/<scenario>_<controller>.csv (every controller found, e.g. mpc, adaptive, dr,
adaptive-dr) and writes into DIR:
  fig5_pulse.png        sphere position r_x and cart position x_c under the force pulse
  fig8_circle.png       quadratic tracking error e_r on the circle, and the paths
  fig10_added_mass.png  r_x, x_c and the estimated parameters theta of every controller that
                        has them (the adaptive ones) with the added mass (plus e_r on a
                        logarithmic axis, like Fig. 9)
Lengths are drawn in cm and e_r in cm², the units of pendulum_demo's table. Needs matplotlib
(Debian's python3-matplotlib).
"""

import csv
import math
import os
import sys

from plot_common import controller_files, plt, report, save


def load(path):
    """{column: [values]}: numbers as floats (an empty field as NaN), other fields as text."""
    columns = {}
    with open(path, newline="") as handle:
        for row in csv.DictReader(handle):
            for key, value in row.items():
                try:
                    number = float(value) if value != "" else float("nan")
                except ValueError:
                    number = value
                columns.setdefault(key, []).append(number)
    return columns


def runs(directory, scenario):
    """[(key, label, colour, columns)] of every DIR/<scenario>_<controller>.csv."""
    return [(key, label, color, load(path))
            for key, label, color, path in controller_files(directory, f"{scenario}_")]


def cm(values):
    """Metres → centimetres, the table's unit of length."""
    return [100.0 * v for v in values]


def cm2(values):
    """m² → cm², the table's unit of e_r."""
    return [1e4 * v for v in values]


def has_parameters(columns):
    """True when the run's theta columns hold estimates (the adaptive controllers)."""
    return any(not math.isnan(v) for v in columns.get("theta_1", []))


def plot_pulse(directory):
    data = runs(directory, "pulse")
    if not data:
        return None
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    for _, label, color, d in data:
        left.plot(d["t"], cm(d["r_x"]), color=color, label=label)
        right.plot(d["t"], cm(d["x_c"]), color=color, label=label)
    left.set(xlabel="time t [s]", ylabel="sphere position r_x [cm]", title="force pulse (eq. 19)")
    right.set(xlabel="time t [s]", ylabel="cart position x_c [cm]")
    for axis in (left, right):
        axis.grid(True, alpha=0.3)
    left.legend()
    return save(fig, os.path.join(directory, "fig5_pulse.png"), dpi=120)


def plot_circle(directory):
    data = runs(directory, "circle")
    if not data:
        return None
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4), gridspec_kw={"width_ratios": [2, 1]})
    for _, label, color, d in data:
        left.plot(d["t"], cm2(d["e_r"]), color=color, label=label)
        right.plot(cm(d["r_x"]), cm(d["r_y"]), color=color, label=label, linewidth=1)
    reference = data[0][3]
    right.plot(cm(reference["r_d_x"]), cm(reference["r_d_y"]), "k--", linewidth=1,
               label="reference r_d")
    left.set(xlabel="time t [s]", ylabel="e_r = ‖r_d − r‖² [cm²]", title="circle: tracking error")
    right.set(xlabel="r_x [cm]", ylabel="r_y [cm]", title="sphere path")
    right.set_aspect("equal")
    for axis in (left, right):
        axis.grid(True, alpha=0.3)
    left.legend()
    return save(fig, os.path.join(directory, "fig8_circle.png"), dpi=120)


def plot_added_mass(directory):
    data = runs(directory, "added-mass")
    if not data:
        return None
    fig, axes = plt.subplots(2, 2, figsize=(11, 7))
    (position, cart), (parameters, error) = axes
    # The e_r curves of two controllers can coincide (mpc and dr on the added mass): each gets its
    # own dash pattern, the first drawn widest, so that a curve under another still shows.
    dashes = ["-", "--", "-.", ":"]
    for order, (key, label, color, d) in enumerate(data):
        error.plot(d["t"], [max(v, 1e-5) for v in cm2(d["e_r"])], color=color, label=label,
                   linestyle=dashes[order % len(dashes)], linewidth=2.4 - 0.5 * min(order, 3))
    adaptive = [run for run in data if has_parameters(run[3])]
    styles = ["-", "--", ":", "-."]
    for _, label, color, d in data:
        position.plot(d["t"], cm(d["r_x"]), color=color, label=label)
        cart.plot(d["t"], cm(d["x_c"]), color=color, label=label)
    for index, (key, label, color, d) in enumerate(adaptive):
        for i in range(1, 7):
            name = f"theta_{i}" if len(adaptive) == 1 else f"theta_{i} ({key})"
            # θ colours from a colour map, not the controllers' colours
            parameters.plot(d["t"], d[f"theta_{i}"], color=plt.cm.viridis((i - 1) / 5.5),
                            linestyle=styles[index % len(styles)], label=name)
    reference = data[0][3]
    position.plot(reference["t"], cm(reference["r_d_x"]), "k--", linewidth=1, label="reference")
    position.set(xlabel="time t [s]", ylabel="sphere position r_x [cm]", title="added mass")
    cart.set(xlabel="time t [s]", ylabel="cart position x_c [cm]")
    parameters.set(xlabel="time t [s]", ylabel="estimated theta_i",
                   title="adaptive MPC parameters" if len(adaptive) == 1 else
                   "estimated parameters" if adaptive else "no controller estimates theta")
    error.set(xlabel="time t [s]", ylabel="e_r [cm²]", yscale="log",
              title="tracking error (cf. Fig. 9)")
    for axis in axes.flat:
        axis.grid(True, alpha=0.3)
    position.legend(fontsize=8)
    error.legend(fontsize=7)
    if adaptive:
        parameters.legend(fontsize=7 if len(adaptive) > 1 else 8, ncol=2)
    return save(fig, os.path.join(directory, "fig10_added_mass.png"), dpi=120)


def main(argv):
    if len(argv) > 2 or (len(argv) == 2 and argv[1] in ("-h", "--help")):
        print(__doc__.strip())
        return 0 if len(argv) == 2 else 2
    directory = argv[1] if len(argv) == 2 else "pendulum_results"
    if not os.path.isdir(directory):
        print(f"plot_results.py: no such directory: {directory}", file=sys.stderr)
        return 1
    return report([plot_pulse(directory), plot_circle(directory), plot_added_mass(directory)],
                  f"no pendulum_demo CSV files in {directory}")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
