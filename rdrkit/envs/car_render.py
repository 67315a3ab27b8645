"""Drawing the self-driving car's map: a NumPy RGB image and a text map (no pygame)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from rdrkit.envs.self_driving_car import SelfDrivingCarEnv

__all__ = ["render_rgb", "render_ansi", "ARROWS"]

BACKGROUND = (25, 25, 35)
OBSTACLE = (235, 235, 235)
CAR = (40, 90, 230)
HEADING = (250, 220, 40)
SENSOR_OFF = (60, 200, 90)
SENSOR_ON = (235, 50, 50)

#: The car's glyph in the text map, by heading octant (counter-clockwise from +x).
ARROWS = "→↗↑↖←↙↓↘"


def _car_frame(env: SelfDrivingCarEnv, px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World points in the car's frame: (forward, left) metres from its centre."""
    c, s = math.cos(env.angle), math.sin(env.angle)
    dx, dy = px - env.x, py - env.y
    return dx * c + dy * s, -dx * s + dy * c


def render_rgb(env: SelfDrivingCarEnv, scale: int = 8) -> np.ndarray:
    """The map as an ``(H * scale, W * scale, 3)`` uint8 image, y up as in the world.

    White boxes are obstacles, the blue box is the car with its heading in yellow, the
    discs are its sensors (green: clear, red: an obstacle), the bar at the top left its
    velocity (one segment per 0.5 m/s above 1).
    """
    width, height = env.size
    w_px, h_px = round(width * scale), round(height * scale)
    img = np.empty((h_px, w_px, 3), dtype=np.uint8)
    img[:] = BACKGROUND
    for r in env.track.obstacles:
        c0, c1 = max(round(r.x0 * scale), 0), min(round(r.x1 * scale), w_px)
        r0, r1 = max(round((height - r.y1) * scale), 0), min(round((height - r.y0) * scale), h_px)
        img[r0:r1, c0:c1] = OBSTACLE
    px = (np.arange(w_px) + 0.5) / scale
    py = height - (np.arange(h_px) + 0.5) / scale
    gx, gy = np.meshgrid(px, py)
    fwd, left = _car_frame(env, gx, gy)
    length, breadth = env.track.car_size
    img[(np.abs(fwd) <= length / 2) & (np.abs(left) <= breadth / 2)] = CAR
    img[(fwd >= 0) & (fwd <= length / 2) & (np.abs(left) <= 0.12)] = HEADING
    for sensor, lit in zip(env.track.sensors, env.lit, strict=False):
        disc = (fwd - sensor.forward) ** 2 + (left - sensor.left) ** 2 <= sensor.radius**2
        img[disc] = SENSOR_ON if lit else SENSOR_OFF
    segments = round((env.velocity - 1.0) / 0.5) + 1
    for k in range(segments):
        img[2 : 2 + scale // 2, 2 + k * scale : 2 + k * scale + scale - 2] = HEADING
    return img


def _obstacle_cells(env: SelfDrivingCarEnv, cols: int, rows: int) -> list[list[bool]]:
    """Which text cells are mostly obstacle (at least a quarter covered), cached per size."""
    cache = env.__dict__.setdefault("_ansi_cells", {})
    if (cols, rows) not in cache:
        width, height = env.size
        cw, ch = width / cols, height / rows
        cover = np.zeros((rows, cols))
        x0s, y1s = np.arange(cols) * cw, height - np.arange(rows) * ch
        for r in env.track.obstacles:
            ox = np.clip(np.minimum(x0s + cw, r.x1) - np.maximum(x0s, r.x0), 0, None)
            oy = np.clip(np.minimum(y1s, r.y1) - np.maximum(y1s - ch, r.y0), 0, None)
            cover += np.outer(oy, ox) / (cw * ch)
        cache[(cols, rows)] = (cover >= 0.25).tolist()
    return cache[(cols, rows)]


def _abbreviation(name: str) -> str:
    return "".join("c" if word == "close" else word[0].upper() for word in name.split("-"))


def render_ansi(env: SelfDrivingCarEnv, width: int = 60, height: int = 20) -> str:
    """A ``width`` x ``height`` text map: walls ``█``, the car as an arrow, sensors ``·``/``●``.

    A cell is a wall when a quarter of it is covered; a clear sensor is drawn only on a free
    cell, a lit one always.

    The last line is a status line: velocity, heading and the names of lit sensors.
    """
    cols, rows = max(width, 10), max(height, 4) - 1
    cells = _obstacle_cells(env, cols, rows)
    grid = [["█" if wall else " " for wall in row] for row in cells]
    world_w, world_h = env.size

    def cell(x: float, y: float) -> tuple[int, int] | None:
        c, r = int(x / world_w * cols), int((world_h - y) / world_h * rows)
        return (r, c) if 0 <= c < cols and 0 <= r < rows else None

    c, s = math.cos(env.angle), math.sin(env.angle)
    marks = sorted(zip(env.track.sensors, env.lit, strict=False), key=lambda pair: pair[1])  # lit drawn last
    for sensor, lit in marks:
        at = cell(env.x + sensor.forward * c - sensor.left * s, env.y + sensor.forward * s + sensor.left * c)
        if at is not None and (lit or grid[at[0]][at[1]] == " "):
            grid[at[0]][at[1]] = "●" if lit else "·"  # a clear sensor never hides a wall
    at = cell(env.x, env.y)
    if at is not None:
        octant = int(((math.degrees(env.angle) + 22.5) % 360) // 45)
        grid[at[0]][at[1]] = "✖" if env.crashed else ARROWS[octant]
    lit_names = [sn.name for sn, lit in zip(env.track.sensors, env.lit, strict=False) if lit]
    status = f"v {env.velocity:.1f} m/s  heading {math.degrees(env.angle):3.0f}°"
    status += "  CRASH" if env.crashed else ""
    lit_text = ", ".join(lit_names) if lit_names else "none"
    if len(status) + 7 + len(lit_text) > cols:  # abbreviate: left-front-close -> LFc
        lit_text = " ".join(_abbreviation(name) for name in lit_names)
    status += "  lit: " + lit_text
    lines = ["".join(row) for row in grid] + [status[:cols].ljust(cols)]
    return "\n".join(lines)
