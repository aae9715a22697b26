#!/usr/bin/env python3
"""Plots the CSV files written by pendulum_fuzzy as membership-shaded bands (Figures 5 and 9).

Usage: plot_fuzzy.py [DIR [IMAGE_DIR]]
  DIR        the --out directory of pendulum_fuzzy (default ./fuzzy_results)
  IMAGE_DIR  where the PNGs go (default DIR)

Reads DIR/fuzzy_<study>_<controller>.csv (every controller found, e.g. mpc, adaptive, dr,
adaptive-dr) and writes
  fuzzy_pulse.png       fuzzy-valued sphere position r_x and cart position x_c (Figure 5)
  fuzzy_added_mass.png  fuzzy-valued quadratic tracking error e_r (Figure 9)
  fuzzy_mismatch.png    fuzzy-valued e_r with the plant's rod length (1 + F) x the model's
  fuzzy_robustness.png  the robustness study (fuzzy_robustness.csv and
                        fuzzy_robustness_influence.csv): per measure the membership functions
                        of every controller and each parameter's influence share as bars
Every α-cut [lo, hi] at level μ is drawn as a translucent band, so the colour deepens towards
μ = 1; the line is the nominal run (μ = 1). Lengths in cm, e_r in cm², as in pendulum_demo's
table. Needs matplotlib (Debian's python3-matplotlib).
"""

import csv
import os
import re
import sys

# plot_common first: it checks for matplotlib.
from plot_common import controller_files, controller_styles, plt, report, save
from matplotlib.patches import Patch  # noqa: E402

COLUMN = re.compile(r"^(?P<signal>.+)_(?P<side>lo|hi)_mu(?P<mu>[0-9.e+-]+)$")


def load(path):
    """Returns (t, {signal: [(mu, lower, upper), ...] sorted by mu})."""
    with open(path, newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader)
        rows = [[float(v) for v in row] for row in reader]
    columns = list(zip(*rows))
    t = list(columns[0])
    cuts = {}
    for index, name in enumerate(header[1:], start=1):
        match = COLUMN.match(name)
        if match is None:
            raise ValueError(f"{path}: unexpected column {name!r}")
        entry = cuts.setdefault(match["signal"], {}).setdefault(float(match["mu"]), {})
        entry[match["side"]] = list(columns[index])
    signals = {}
    for signal, levels in cuts.items():
        signals[signal] = [(mu, levels[mu]["lo"], levels[mu]["hi"]) for mu in sorted(levels)]
    return t, signals


def fuzzy_band(axis, t, levels, color, scale, floor):
    """Shades every α-cut of one fuzzy-valued signal; returns the nominal line. Values below
    floor are drawn at floor (for a logarithmic axis)."""
    top = len(levels) - 1

    def scaled(values):
        return [max(v * scale, floor) for v in values]

    for mu, lower, upper in levels[:-1]:
        axis.fill_between(t, scaled(lower), scaled(upper), color=color, alpha=0.6 / top,
                          linewidth=0)
    nominal = levels[-1][1]
    return axis.plot(t, scaled(nominal), color=color, linewidth=1.2)[0]


def plot_study(directory, image_dir, study, panels, filename, title, per_controller=False,
               floor=None):
    """One panel per signal with all controllers; or, with per_controller, one panel per
    controller and signal on a shared logarithmic axis with its lower end at floor."""
    found = [(label, color) + load(path)
             for _, label, color, path in controller_files(directory, f"fuzzy_{study}_")]
    if not found:
        return None
    groups = ([(panel, [run]) for run in found for panel in panels] if per_controller
              else [(panel, found) for panel in panels])
    width = 4.5 if per_controller else 5.5  # inches per panel
    fig, axes = plt.subplots(1, len(groups), figsize=(width * len(groups), 4), squeeze=False,
                             sharey=per_controller)
    for axis, ((signal, scale, ylabel), runs) in zip(axes[0], groups):
        for label, color, t, signals in runs:
            fuzzy_band(axis, t, signals[signal], color, scale,
                       floor if floor is not None else -float("inf"))
        if per_controller:
            axis.set_yscale("log")
            axis.set_title(runs[0][0], fontsize=9)
        axis.set(xlabel="time t [s]", ylabel=ylabel)
        axis.grid(True, alpha=0.3)
    levels = len(found[0][3][panels[0][0]]) - 1
    handles = [Patch(color=color, alpha=0.6, label=label) for label, color, _, _ in found]
    axes[0][0].legend(handles=handles, loc="best", fontsize=8,
                      title=f"band: μ = 0 (light) … 1 (line), m = {levels}", title_fontsize=8)
    fig.suptitle(title, fontsize=10)
    return save(fig, os.path.join(image_dir, filename), dpi=110)


# The robustness study's measures: CSV name, axis label, scale from SI units.
ROBUSTNESS_MEASURES = [("rms e_r", "rms e_r [cm²]", 1e4),
                       ("max deflection", "max deflection [cm]", 100.0)]


def read_rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def plot_robustness(directory, image_dir):
    """Per measure: the fuzzy measure of every controller (membership μ over its value, from the
    α-cuts) and a bar per controller and parameter with the parameter's influence share."""
    cuts_path = os.path.join(directory, "fuzzy_robustness.csv")
    influence_path = os.path.join(directory, "fuzzy_robustness_influence.csv")
    if not (os.path.exists(cuts_path) and os.path.exists(influence_path)):
        return None
    cuts = read_rows(cuts_path)
    influence = read_rows(influence_path)
    styles = controller_styles({row["controller"] for row in cuts})
    parameters = list(dict.fromkeys(row["parameter"] for row in influence))
    rows = len(ROBUSTNESS_MEASURES)
    fig, axes = plt.subplots(rows, 2, figsize=(12, 3.6 * rows), squeeze=False)
    bar = 0.8 / max(len(styles), 1)
    for (measure, label, scale), (membership, bars) in zip(ROBUSTNESS_MEASURES, axes):
        for index, (key, name, color) in enumerate(styles):
            levels = sorted((float(r["mu"]), float(r["lo"]), float(r["hi"])) for r in cuts
                            if r["controller"] == key and r["measure"] == measure)
            x = [lo * scale for _, lo, _ in levels] + [hi * scale for _, _, hi in reversed(levels)]
            mu = [m for m, _, _ in levels] + [m for m, _, _ in reversed(levels)]
            membership.plot(x, mu, color=color, label=name)
            shares = {r["parameter"]: float(r["share"]) for r in influence
                      if r["controller"] == key and r["measure"] == measure}
            positions = [i + (index - (len(styles) - 1) / 2) * bar for i in range(len(parameters))]
            bars.bar(positions, [100 * shares.get(p, 0.0) for p in parameters], width=bar,
                     color=color, label=name)
        membership.set(xlabel=label, ylabel="membership μ", ylim=(0, 1.05))
        membership.grid(True, alpha=0.3)
        bars.set_xticks(range(len(parameters)), parameters, fontsize=8)
        bars.set(ylabel=f"influence share on {measure} [%]")
        bars.grid(True, axis="y", alpha=0.3)
    axes[0][0].legend(fontsize=8, loc="best")
    fig.suptitle("robustness: circle with the added mass and a pulse, fuzzy rig parameters",
                 fontsize=10)
    return save(fig, os.path.join(image_dir, "fuzzy_robustness.png"), dpi=110)


def main(argv):
    if len(argv) > 3 or any(a in ("-h", "--help") for a in argv[1:]):
        print(__doc__, file=sys.stderr)
        return 2
    directory = argv[1] if len(argv) > 1 else "fuzzy_results"
    image_dir = argv[2] if len(argv) > 2 else directory
    os.makedirs(image_dir, exist_ok=True)
    written = [
        plot_study(directory, image_dir, "pulse",
                   [("r_x", 100.0, "sphere position r_x [cm]"),
                    ("x_c", 100.0, "cart position x_c [cm]")],
                   "fuzzy_pulse.png", "force pulse of eq. 19 with peak p₁ = ⟨0, 5, 10⟩ N"),
        plot_study(directory, image_dir, "added-mass",
                   [("e_r", 1e4, "tracking error e_r = ‖r_d − r‖² [cm²]")],
                   "fuzzy_added_mass.png", "circle with added mass p₂ = ⟨0, 1, 2⟩ kg",
                   per_controller=True, floor=1e-3),
        plot_study(directory, image_dir, "mismatch",
                   [("e_r", 1e4, "tracking error e_r = ‖r_d − r‖² [cm²]")],
                   "fuzzy_mismatch.png",
                   "circle, plant rod length (1 + F) × the model's, F = ⟨−0.15, 0, 0.15⟩",
                   per_controller=True, floor=1e-3),
        plot_robustness(directory, image_dir),
    ]
    return report(written, f"no fuzzy_*.csv files in {directory}")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
