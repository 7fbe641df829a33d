"""Pictures of a flight: what ``render_mode="rgb_array"`` returns.

A frame (``uint8``, height x width x 3) shows, to scale, the world from above (x to the right,
y up) and from the side (x to the right, z up) with the same metres per pixel: the obstacles
(grey; seen from the side, their height), the ground (brown line), the reference path (dark
green) inside its funnel tube (light green: the band ``+-B(t)`` the funnel controller keeps the
error in), the trail flown so far (blue), the reference now (red) and the vehicle (dark blue).
When the world has a depth camera, its latest image is beside them (near bright, far dark,
beyond range black). A bar of 1 m (and of 5 m on wide views) sits in a corner of the top view.

Everything that does not move is drawn once per episode; a frame adds the trail's new points,
the two markers and the image.
"""

from __future__ import annotations

from typing import List, Optional, Sequence, Tuple

import numpy as np

Color = Tuple[int, int, int]

BACKGROUND: Color = (255, 255, 255)
OBSTACLE: Color = (150, 150, 160)
GROUND: Color = (140, 110, 80)
PATH: Color = (20, 120, 40)
TUBE: Color = (200, 235, 200)
TRAIL: Color = (40, 90, 220)
REFERENCE: Color = (220, 40, 40)
VEHICLE: Color = (20, 40, 140)
SCALE: Color = (0, 0, 0)


class _View:
    """A window of the world (two of its axes) on a part of the canvas."""

    def __init__(self, lo: Tuple[float, float], hi: Tuple[float, float], scale: float) -> None:
        self.lo, self.hi, self.scale = lo, hi, scale
        self.width = int(np.ceil((hi[0] - lo[0]) * scale))
        self.height = int(np.ceil((hi[1] - lo[1]) * scale))

    def pixel(self, a: float, b: float) -> Tuple[float, float]:
        """Column and row of the world point (a, b)."""
        return (a - self.lo[0]) * self.scale, (self.hi[1] - b) * self.scale


def _disc(canvas: np.ndarray, col: float, row: float, radius: float, color: Color) -> None:
    h, w = canvas.shape[:2]
    r = max(radius, 0.5)
    c0, c1 = max(int(col - r), 0), min(int(col + r) + 2, w)
    r0, r1 = max(int(row - r), 0), min(int(row + r) + 2, h)
    if c0 >= c1 or r0 >= r1:
        return
    rows, cols = np.mgrid[r0:r1, c0:c1]
    mask = (cols + 0.5 - col) ** 2 + (rows + 0.5 - row) ** 2 <= r * r
    canvas[r0:r1, c0:c1][mask] = color


def _rect(
    canvas: np.ndarray,
    col: float,
    row: float,
    half_cols: float,
    half_rows: float,
    angle: float,
    color: Color,
) -> None:
    """A rectangle centred at (col, row), turned by ``angle`` (counter-clockwise as seen)."""
    h, w = canvas.shape[:2]
    reach = float(np.hypot(half_cols, half_rows)) + 1.0
    c0, c1 = max(int(col - reach), 0), min(int(col + reach) + 2, w)
    r0, r1 = max(int(row - reach), 0), min(int(row + reach) + 2, h)
    if c0 >= c1 or r0 >= r1:
        return
    rows, cols = np.mgrid[r0:r1, c0:c1]
    dx, dy = cols + 0.5 - col, -(rows + 0.5 - row)
    ca, sa = np.cos(angle), np.sin(angle)
    u, v = ca * dx + sa * dy, -sa * dx + ca * dy
    mask = (np.abs(u) <= max(half_cols, 0.5)) & (np.abs(v) <= max(half_rows, 0.5))
    canvas[r0:r1, c0:c1][mask] = color


def _depth_colors(depth: np.ndarray, max_depth_m: float) -> np.ndarray:
    """Near bright yellow to far dark purple; beyond range and dropped pixels black."""
    valid = np.isfinite(depth) & (depth > 0)
    x = np.clip(np.where(valid, depth, max_depth_m) / max_depth_m, 0.0, 1.0)
    # A perceptual ramp (close to matplotlib's "inferno", reversed) from a few stops.
    stops = np.array(
        [[252, 255, 164], [249, 142, 9], [188, 55, 84], [87, 16, 110], [10, 7, 34]],
        dtype=np.float64,
    )
    position = x * (len(stops) - 1)
    k = np.minimum(position.astype(int), len(stops) - 2)
    f = (position - k)[..., None]
    rgb = stops[k] * (1.0 - f) + stops[k + 1] * f
    rgb[~valid] = 0.0
    return rgb.astype(np.uint8)


class SceneRenderer:
    """Draws frames of one world (see the module's documentation).

    ``obstacles`` and ``path`` are what ``_quadsim.Env.scene_static()`` returns; ``depth_shape``
    and ``max_depth_m`` describe the depth camera, if any.
    """

    def __init__(
        self,
        obstacles: Sequence[Tuple[str, Sequence[float]]],
        path: Sequence[Sequence[float]],
        depth_shape: Optional[Tuple[int, int]] = None,
        max_depth_m: Optional[float] = None,
        width: int = 640,
    ) -> None:
        self.obstacles = list(obstacles)
        self.path = np.asarray(path, dtype=np.float64).reshape(-1, 7)
        xs = list(self.path[:, 1])
        ys = list(self.path[:, 2])
        zs = list(self.path[:, 3]) + [0.0]
        for kind, p in self.obstacles:
            reach = p[2] if kind == "circle" else float(np.hypot(p[2], p[3]))
            xs += [p[0] - reach, p[0] + reach]
            ys += [p[1] - reach, p[1] + reach]
            zs += [p[-2], p[-1]]
        margin = 1.0
        x_lo, x_hi = min(xs) - margin, max(xs) + margin
        y_lo, y_hi = min(ys) - margin, max(ys) + margin
        z_lo, z_hi = min(min(zs), 0.0) - 0.5, max(zs) + margin
        scale = width / (x_hi - x_lo)
        self.top = _View((x_lo, y_lo), (x_hi, y_hi), scale)
        self.side = _View((x_lo, z_lo), (x_hi, z_hi), scale)
        self.map_height = self.top.height + self.side.height
        self.depth_shape = depth_shape
        self.max_depth_m = max_depth_m
        self.depth_width = 0
        if depth_shape is not None:
            rows, cols = depth_shape
            self.depth_zoom = max(1, self.map_height // (2 * rows))
            self.depth_width = cols * self.depth_zoom + 8
        self.height = self.map_height
        self.width = self.top.width + self.depth_width
        self._background = self._draw_background()
        self._canvas = self._background.copy()
        self._trail_drawn = 0

    def _draw_background(self) -> np.ndarray:
        canvas = np.full((self.height, self.width, 3), BACKGROUND, dtype=np.uint8)
        top = canvas[: self.top.height, : self.top.width]
        side = canvas[self.top.height : self.map_height, : self.top.width]
        for kind, p in self.obstacles:
            z0, z1 = p[-2], p[-1]
            if kind == "circle":
                x, y, radius = p[0], p[1], p[2]
                c, r = self.top.pixel(x, y)
                _disc(top, c, r, radius * self.top.scale, OBSTACLE)
                half_x = radius
            else:
                x, y, hx, hy, yaw = p[0], p[1], p[2], p[3], p[4]
                c, r = self.top.pixel(x, y)
                _rect(top, c, r, hx * self.top.scale, hy * self.top.scale, yaw, OBSTACLE)
                half_x = abs(hx * np.cos(yaw)) + abs(hy * np.sin(yaw))
            c, r = self.side.pixel(x, 0.5 * (z0 + z1))
            _rect(
                side,
                c,
                r,
                half_x * self.side.scale,
                0.5 * (z1 - z0) * self.side.scale,
                0.0,
                OBSTACLE,
            )
        # The funnel tube, then the path on it (over the obstacles: from the side they hide it).
        finite = np.isfinite(self.path[:, 4:7]).all(axis=1)
        for t, x, y, z, bx, by, bz in self.path[finite]:
            c, r = self.top.pixel(x, y)
            _disc(top, c, r, max(bx, by) * self.top.scale, TUBE)
            c, r = self.side.pixel(x, z)
            _rect(side, c, r, bx * self.side.scale, bz * self.side.scale, 0.0, TUBE)
        for t, x, y, z, *_ in self.path:
            c, r = self.top.pixel(x, y)
            _disc(top, c, r, 1.0, PATH)
            c, r = self.side.pixel(x, z)
            _disc(side, c, r, 1.0, PATH)
        _, ground_row = self.side.pixel(0.0, 0.0)
        g = int(round(ground_row))
        if 0 <= g < side.shape[0]:
            side[max(g - 1, 0) : g + 1, :] = GROUND
        # The scale bars: 1 m, and 5 m on a view wider than 20 m.
        row = self.top.height - 8
        for metres, offset in [(1.0, 0)] + ([(5.0, 12)] if self.top.hi[0] - self.top.lo[0] > 20 else []):
            length = int(round(metres * self.top.scale))
            top[row - offset : row - offset + 3, 8 : 8 + length] = SCALE
        if self.depth_width:
            canvas[:, self.top.width : self.top.width + 4] = (230, 230, 230)
        return canvas

    def reset(self) -> None:
        """Clears the trail (a new episode)."""
        self._canvas = self._background.copy()
        self._trail_drawn = 0

    def frame(
        self,
        position: Sequence[float],
        reference: Sequence[float],
        trail: Sequence[Sequence[float]],
        depth: Optional[np.ndarray] = None,
    ) -> np.ndarray:
        """The frame with the vehicle at ``position``, the reference at ``reference``, the
        ``trail`` flown (world points; those not drawn yet are added) and the latest ``depth``
        image."""
        top = self._canvas[: self.top.height, : self.top.width]
        side = self._canvas[self.top.height : self.map_height, : self.top.width]
        for p in trail[self._trail_drawn :]:
            c, r = self.top.pixel(p[0], p[1])
            _disc(top, c, r, 1.2, TRAIL)
            c, r = self.side.pixel(p[0], p[2])
            _disc(side, c, r, 1.2, TRAIL)
        self._trail_drawn = len(trail)
        out = self._canvas.copy()
        o_top = out[: self.top.height, : self.top.width]
        o_side = out[self.top.height : self.map_height, : self.top.width]
        for view, canvas, (a, b) in [
            (self.top, o_top, (0, 1)),
            (self.side, o_side, (0, 2)),
        ]:
            c, r = view.pixel(reference[a], reference[b])
            _disc(canvas, c, r, 4.0, REFERENCE)
            c, r = view.pixel(position[a], position[b])
            _disc(canvas, c, r, 5.0, VEHICLE)
        if self.depth_width and depth is not None and self.max_depth_m is not None:
            image = _depth_colors(np.asarray(depth), self.max_depth_m)
            zoomed = np.repeat(np.repeat(image, self.depth_zoom, axis=0), self.depth_zoom, axis=1)
            h, w = zoomed.shape[:2]
            c0 = self.top.width + 6
            out[4 : 4 + h, c0 : c0 + w] = zoomed[: self.height - 4, : self.width - c0]
        return out


def trail_point(position: Sequence[float]) -> List[float]:
    """A trail point of ``position`` (x, y, z)."""
    return [float(position[0]), float(position[1]), float(position[2])]
