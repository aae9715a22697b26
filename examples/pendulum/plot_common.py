"""What plot_results.py and plot_fuzzy.py share: matplotlib (headless), the controllers' labels
and colours, finding the CSV files of one scenario or study, saving a figure and the scripts'
ending (the written paths on stdout, exit 1 when there was nothing to plot).
"""

import glob
import os
import sys

try:
    import matplotlib
except ImportError:
    # The demo workflow runs the scripts with the interpreter CMake found to have matplotlib
    # (AMPC_PLOT_PYTHON); by hand, the python3 first on PATH (a pyenv or venv one) may lack it.
    sys.exit(f"{os.path.basename(sys.argv[0])}: {sys.executable} has no matplotlib; install it "
             "(Debian: apt-get install python3-matplotlib) or run the script with a Python that "
             "has it, e.g. /usr/bin/python3")

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402  (after use(); the scripts import it from here)

# Legend and colour of the known controllers, in the paper's order; any other controller found
# in the directory gets the next colour of SPARE_COLORS and its CSV name as label.
CONTROLLERS = [("mpc", "MPC", "tab:blue"), ("adaptive", "adaptive MPC", "tab:red"),
               ("dr", "MPC with disturbance rejection", "tab:green"),
               ("adaptive-dr", "adaptive MPC with disturbance rejection", "tab:purple")]
SPARE_COLORS = ["tab:orange", "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "tab:gray"]


def controller_styles(keys):
    """[(key, label, colour)] of the controllers named in keys: the known ones in the paper's
    order with their own colours, then the others sorted by name."""
    keys = set(keys)
    known = [(key, label, color) for key, label, color in CONTROLLERS if key in keys]
    others = sorted(keys - {key for key, _, _ in CONTROLLERS})
    return known + [(key, key, SPARE_COLORS[i % len(SPARE_COLORS)])
                    for i, key in enumerate(others)]


def controller_files(directory, prefix):
    """[(key, label, colour, path)] of every DIR/<prefix><controller>.csv, in the order of
    controller_styles."""
    start = os.path.join(directory, prefix)
    paths = {path[len(start):-len(".csv")]: path
             for path in glob.glob(glob.escape(start) + "*.csv")}
    return [(key, label, color, paths[key]) for key, label, color in controller_styles(paths)]


def save(fig, path, dpi):
    """Writes and closes fig; returns path."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def report(written, nothing_found):
    """Prints the paths of the written figures (None: not drawn, no data); returns the exit code,
    1 with nothing_found on stderr when no figure was drawn."""
    written = [path for path in written if path is not None]
    if not written:
        print(f"{os.path.basename(sys.argv[0])}: {nothing_found}", file=sys.stderr)
        return 1
    for path in written:
        print(path)
    return 0
