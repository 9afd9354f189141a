"""Target paths in the ground plane (ISO 8855 earth axes: x forward at the start, y left) for path followers."""

import math

import numpy as np

from vdyn.errors import SimulationError


class Polyline:
    """A path through points ``(x, y)`` [m] in driving order, straight between them.

    ``nearest(x, y)`` gives the station [m], the signed lateral offset of the point from the path (positive to
    the left of the driving direction) [m] and the path heading there [rad].
    """

    def __init__(self, x, y):
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if x.ndim != 1 or x.shape != y.shape or len(x) < 2:
            raise SimulationError("path: give two or more points as equal-length x and y arrays")
        self.x, self.y = x, y
        self.dx, self.dy = np.diff(x), np.diff(y)
        self.length_sq = self.dx**2 + self.dy**2
        if np.any(self.length_sq == 0):
            raise SimulationError("path: repeated points")
        self.station = np.concatenate([[0.0], np.cumsum(np.sqrt(self.length_sq))])
        heading = np.unwrap(np.arctan2(self.dy, self.dx))
        lengths = np.sqrt(self.length_sq)
        turn = np.diff(heading) / (0.5 * (lengths[:-1] + lengths[1:]))
        self.vertex_curvature = np.concatenate([[0.0], turn, [0.0]])

    def curvature(self, station):
        """Path curvature [1/m] at ``station`` [m] (positive to the left), linear between the vertices."""
        return float(np.interp(station, self.station, self.vertex_curvature))

    def nearest(self, x, y):
        u = np.clip(((x - self.x[:-1]) * self.dx + (y - self.y[:-1]) * self.dy) / self.length_sq, 0.0, 1.0)
        px, py = self.x[:-1] + u * self.dx, self.y[:-1] + u * self.dy
        i = int(np.argmin((px - x) ** 2 + (py - y) ** 2))
        heading = math.atan2(self.dy[i], self.dx[i])
        offset = -(x - px[i]) * math.sin(heading) + (y - py[i]) * math.cos(heading)
        station = self.station[i] + u[i] * math.sqrt(self.length_sq[i])
        return station, offset, heading

    def offsets(self, x, y):
        """Signed distances [m] of the points ``(x, y)`` (arrays) from the path, positive to its left; NaN for
        points before its start or beyond its end."""
        x, y = np.asarray(x, dtype=float)[:, None], np.asarray(y, dtype=float)[:, None]
        along = ((x - self.x[:-1]) * self.dx + (y - self.y[:-1]) * self.dy) / self.length_sq
        u = np.clip(along, 0.0, 1.0)
        ex, ey = x - (self.x[:-1] + u * self.dx), y - (self.y[:-1] + u * self.dy)
        i = np.argmin(ex**2 + ey**2, axis=1)
        rows = np.arange(len(i))
        side = np.sign(self.dx[i] * ey[rows, i] - self.dy[i] * ex[rows, i])
        beyond = ((i == 0) & (along[rows, i] < 0.0)) | ((i == len(self.dx) - 1) & (along[rows, i] > 1.0))
        return np.where(beyond, np.nan, side * np.hypot(ex[rows, i], ey[rows, i]))

    def lateral_at(self, x):
        """The path's ``y`` at ground ``x`` [m] (for paths that run along x)."""
        return np.interp(x, self.x, self.y)


class Circle:
    """A circle of ``radius`` [m] driven to the left (counter-clockwise) from the origin along +x (centre at
    ``(0, radius)``); a negative radius turns right."""

    def __init__(self, radius):
        if radius == 0 or not math.isfinite(radius):
            raise SimulationError(f"circle: radius {radius} m must be finite and non-zero")
        self.radius = float(radius)

    def curvature(self, station):
        """Curvature [1/m] (constant)."""
        return 1.0 / self.radius

    def nearest(self, x, y):
        r = self.radius
        dx, dy = x, y - r
        angle = math.atan2(dx, -dy) if r > 0 else math.atan2(dx, dy)
        distance = math.hypot(dx, dy)
        offset = (abs(r) - distance) if r > 0 else (distance - abs(r))
        heading = angle if r > 0 else -angle
        return abs(r) * angle, offset, heading


def lane_change_path(lanes, vehicle_width=0.0, margin=0.2, run_up=50.0, run_out=30.0, spacing=0.5):
    """A driver's path through consecutive lanes (:class:`vdyn.metrics.lane_change.Lane`): a monotone cubic
    (PCHIP) through a gate at each lane end, placed ``margin`` [m] from the lane edge on the side of the lane
    it comes from or goes to (the centre where there is none), so the driver uses the lanes' width as a human
    driver does and the path stays inside each lane; straight for ``run_up`` [m] before and ``run_out`` [m]
    after. ``vehicle_width`` [m] keeps the body inside."""
    from scipy.interpolate import PchipInterpolator

    def limit(lane, towards):
        free = max(lane.width / 2 - vehicle_width / 2 - margin, 0.0)
        return lane.centre + (math.copysign(free, towards) if towards else 0.0)

    gates_x, gates_y = [lanes[0].x_start - run_up], [lanes[0].centre]
    for i, lane in enumerate(lanes):
        before = lanes[i - 1].centre - lane.centre if i > 0 else 0.0
        after = lanes[i + 1].centre - lane.centre if i + 1 < len(lanes) else 0.0
        gates_x += [lane.x_start, lane.x_end]
        gates_y += [limit(lane, before), limit(lane, after)]
    gates_x.append(lanes[-1].x_end + run_out)
    gates_y.append(gates_y[-1])
    curve = PchipInterpolator(gates_x, gates_y)
    x = np.arange(gates_x[0], gates_x[-1] + 1e-9, spacing)
    return Polyline(x, curve(x))
