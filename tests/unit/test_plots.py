"""Plot helpers write files without touching the user's matplotlib backend or pyplot's figures."""

import subprocess
import sys


def test_importing_and_plotting_keeps_the_users_backend(tmp_path):
    # In a fresh interpreter: choose a backend, import shockheat.plots, write a figure; the backend must be the
    # one chosen and pyplot must hold no figure of ours. (matplotlib.use("Agg") at import changed it before.)
    script = f"""
import matplotlib
matplotlib.use("svg")
import matplotlib.pyplot as plt
import numpy as np
import shockheat.plots as plots
figure = plots.new_figure(4, 3)
figure.add_subplot().plot(np.arange(5))
path = plots.save_figure(figure, {str(tmp_path / "f.png")!r})
print(matplotlib.get_backend(), len(plt.get_fignums()), path.read_bytes()[:4] == b"\\x89PNG")
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["svg", "0", "True"]
