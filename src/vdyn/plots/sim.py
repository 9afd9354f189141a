"""Time histories of a simulation Result."""

from pathlib import Path

import numpy as np

from vdyn.plots import pyplot
from vdyn.units import DEG

PANELS = (
    ("steer", "steer [deg]", 1 / DEG),
    ("yaw_rate", "yaw rate [deg/s]", 1 / DEG),
    ("lateral_acceleration", "lateral acc. [m/s^2]", 1.0),
    ("sideslip", "side slip [deg]", 1 / DEG),
)


def plot_time_histories(result, title=None):
    """Steer, yaw rate, lateral acceleration and side slip over time, and the path; returns the Figure."""
    plt = pyplot()
    figure, axes = plt.subplots(len(PANELS) + 1, 1, figsize=(8, 11))
    for axis, (name, label, scale) in zip(axes, PANELS, strict=False):
        axis.plot(result.time, np.asarray(result[name]) * scale)
        axis.set_ylabel(label)
        axis.set_xlabel("time [s]")
        axis.grid(True)
    axes[-1].plot(result["x"], result["y"])
    axes[-1].set_xlabel("x [m]")
    axes[-1].set_ylabel("y [m]")
    axes[-1].set_aspect("equal", adjustable="datalim")
    axes[-1].grid(True)
    for event in result.events:
        for axis in axes[:-1]:
            axis.axvline(event.time, color="tab:red", ls="--", lw=0.8)
    figure.suptitle(title or result.metadata.get("vehicle", ""))
    figure.tight_layout()
    return figure


def write_time_histories(result, path, title=None) -> Path:
    """Save :func:`plot_time_histories` as a PNG."""
    plt = pyplot()
    figure = plot_time_histories(result, title)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return Path(path)
