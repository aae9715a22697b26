#!/usr/bin/env python3
"""Plots what dc_motor wrote: plot_own_plant.py DIR reads DIR/dc_motor.csv and writes
DIR/dc_motor.png (arm angle, voltage, load torque and its estimate over time).

Exit codes: 0 written, 1 no readable CSV, 2 bad arguments, 77 matplotlib missing (ctest: skipped).
"""

import csv
import os
import sys

MISSING_MATPLOTLIB = 77

try:
    import matplotlib
except ImportError:
    # ctest runs the script with the Python CMake found to have matplotlib (AMPC_PLOT_PYTHON); by
    # hand, the python3 first on PATH (a virtualenv, pyenv) may lack it.
    print(f"plot_own_plant.py: {sys.executable} has no matplotlib (Debian: apt-get install "
          "python3-matplotlib, or run the script with a Python that has it)", file=sys.stderr)
    sys.exit(MISSING_MATPLOTLIB)

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402  (after use())

COLUMNS = ["time_s", "reference_deg", "load_torque_Nm", "linear_angle_deg", "linear_voltage_V",
           "offset_free_angle_deg", "offset_free_voltage_V", "load_estimate_Nm"]


def read_columns(path):
    """{column: [float]} of the COLUMNS of dc_motor's CSV; KeyError if one is missing."""
    with open(path, newline="") as file:
        rows = list(csv.DictReader(file))
    return {name: [float(row[name]) for row in rows] for name in COLUMNS} if rows else {}


def plot(data, path):
    t = data["time_s"]
    fig, (angle, voltage, load) = plt.subplots(3, 1, sharex=True, figsize=(8, 8))
    angle.plot(t, data["reference_deg"], "k--", label="set-point")
    angle.plot(t, data["linear_angle_deg"], label="LinearMpc")
    angle.plot(t, data["offset_free_angle_deg"], label="OffsetFreeMpc")
    angle.set_ylabel("arm angle [°]")
    angle.legend(loc="lower right")
    voltage.plot(t, data["linear_voltage_V"], label="LinearMpc")
    voltage.plot(t, data["offset_free_voltage_V"], label="OffsetFreeMpc")
    voltage.set_ylabel("voltage u [V]")
    voltage.legend(loc="upper right")
    load.plot(t, data["load_torque_Nm"], "k--", label="load torque (unknown to the models)")
    load.plot(t, data["load_estimate_Nm"], color="tab:orange", label="OffsetFreeMpc's estimate")
    load.set_ylabel("torque [N·m]")
    load.set_xlabel("time [s]")
    load.legend(loc="lower right")
    for axis in (angle, voltage, load):
        axis.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv):
    if len(argv) != 2 or argv[1].startswith("-"):
        print("usage: plot_own_plant.py DIR   (the directory dc_motor --out wrote to)",
              file=sys.stderr)
        return 2
    source = os.path.join(argv[1], "dc_motor.csv")
    try:
        data = read_columns(source)
    except (OSError, ValueError, KeyError) as error:
        print(f"plot_own_plant.py: cannot read {source}: {error}", file=sys.stderr)
        return 1
    if not data:
        print(f"plot_own_plant.py: {source} holds no samples", file=sys.stderr)
        return 1
    target = os.path.join(argv[1], "dc_motor.png")
    plot(data, target)
    print(target)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
