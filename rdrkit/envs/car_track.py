"""The self-driving car's map and sensor layout as data, and their geometry on pymunk.

The map is a list of axis-aligned rectangles; the sensors are discs at fixed offsets in the
car's frame (``forward``, ``left``, in metres). ``Track`` builds a pymunk space of static
boxes and answers the three geometric questions the environment asks: does the car overlap
an obstacle, which sensors do, and how far is the nearest obstacle along a ray.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk

from rdrkit.envs.schemas import SENSOR_NAMES

__all__ = [
    "Rect",
    "Sensor",
    "DEFAULT_SIZE",
    "DEFAULT_OBSTACLES",
    "DEFAULT_SENSORS",
    "Track",
]


@dataclass(frozen=True)
class Rect:
    """An axis-aligned obstacle rectangle, corners ``(x0, y0)``-``(x1, y1)`` in metres."""

    x0: float
    y0: float
    x1: float
    y1: float


@dataclass(frozen=True)
class Sensor:
    """A collision sensor: a disc of ``radius`` at ``(forward, left)`` metres from the car's centre."""

    name: str
    forward: float
    left: float
    radius: float = 0.3


#: The map's inner size in metres (x to the right, y up).
DEFAULT_SIZE = (80.0, 50.0)

# The outer walls reach 10 m beyond the map, further than any sensor, so a sensor that has
# passed through a wall's inner face still reads "obstacle".
_W, _H, _OUT = DEFAULT_SIZE[0], DEFAULT_SIZE[1], 10.0

#: The paper's kind of map: 5 m corridors along the top (y 44-49), the right (x 74-79) and
#: the bottom (y 1-6) around a central block, and on the left two open areas of 27 x 21 m
#: (above and below a divider) joined by an 8 m passage beside the block.
DEFAULT_OBSTACLES: tuple[Rect, ...] = (
    Rect(-_OUT, -_OUT, _W + _OUT, 1.0),  # bottom wall
    Rect(-_OUT, _H - 1.0, _W + _OUT, _H + _OUT),  # top wall
    Rect(-_OUT, -_OUT, 1.0, _H + _OUT),  # left wall
    Rect(_W - 1.0, -_OUT, _W + _OUT, _H + _OUT),  # right wall
    Rect(28.0, 6.0, 74.0, 44.0),  # central block
    Rect(1.0, 22.0, 20.0, 28.0),  # divider between the two open areas
)

#: Eight sensors: two straight ahead, two on each front diagonal, one on each side.
DEFAULT_SENSORS: tuple[Sensor, ...] = (
    Sensor("front", 6.0, 0.0),
    Sensor("front-close", 3.0, 0.0),
    Sensor("left-front", 5.0, 2.0),
    Sensor("left-front-close", 2.5, 1.25),
    Sensor("right-front", 5.0, -2.0),
    Sensor("right-front-close", 2.5, -1.25),
    Sensor("left", 0.0, 1.25),
    Sensor("right", 0.0, -1.25),
)
assert tuple(s.name for s in DEFAULT_SENSORS) == SENSOR_NAMES


class Track:
    """A pymunk space holding the obstacles, and the car's body, box and sensor discs.

    The car is a kinematic body that is never added to the space: it is placed with
    ``place`` and tested with shape queries, so nothing is simulated but geometry.
    """

    def __init__(
        self,
        obstacles: tuple[Rect, ...] = DEFAULT_OBSTACLES,
        sensors: tuple[Sensor, ...] = DEFAULT_SENSORS,
        car_size: tuple[float, float] = (2.0, 1.0),
    ) -> None:
        self.obstacles = obstacles
        self.sensors = sensors
        self.car_size = car_size
        self.space = pymunk.Space()
        for r in obstacles:
            box = [(r.x0, r.y0), (r.x1, r.y0), (r.x1, r.y1), (r.x0, r.y1)]
            self.space.add(pymunk.Poly(self.space.static_body, box))
        self.body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self._car = pymunk.Poly.create_box(self.body, car_size)
        # a sensor can only be lit when an obstacle is nearer the car's centre than the sensor's
        # far edge; the box can only collide when one is nearer than its half diagonal
        # (1e-6 m of slack keeps rounding on the safe side: then the exact query decides)
        self._offsets = [
            (s.forward, s.left, s.radius, math.hypot(s.forward, s.left) + s.radius + 1e-6) for s in sensors
        ]
        self._half_diagonal = math.hypot(*car_size) / 2 + 1e-6
        self._reach = max([self._half_diagonal] + [o[3] for o in self._offsets])
        self._filter = pymunk.ShapeFilter()
        self._hits, self._nearest = self._public_hits, self._public_nearest
        self._bind_fast_queries()
        self._bounds = np.array([(r.x0, r.y0, r.x1, r.y1) for r in obstacles], dtype=np.float64)

    def __reduce__(self) -> tuple:
        # rebuilt from its data: the bound Chipmunk queries cannot be pickled or shared
        return (Track, (self.obstacles, self.sensors, self.car_size))

    def place(self, x: float, y: float, angle: float) -> None:
        """Put the car at ``(x, y)`` facing ``angle`` radians (0: along +x, counter-clockwise)."""
        self.body.position = (x, y)
        self.body.angle = angle

    def collides(self) -> bool:
        """Whether the placed car's box overlaps an obstacle."""
        return bool(self.space.shape_query(self._car))

    def read_sensors(self, x: float, y: float, cos: float, sin: float) -> list[bool]:
        """Which sensor discs of a car at ``(x, y)`` heading ``(cos, sin)`` overlap an obstacle.

        A disc overlaps an obstacle when its centre is within ``radius`` of it: a pymunk
        nearest-point query per sensor.
        """
        hits = self._hits
        return [
            hits((x + f * cos - side * sin, y + f * sin + side * cos), r) for f, side, r, _ in self._offsets
        ]

    def probe(self, x: float, y: float, angle: float, cos: float, sin: float) -> tuple[bool, list[bool]]:
        """``(collides, read_sensors)`` for a car at ``(x, y)`` facing ``angle`` = (cos, sin).

        The same answers as ``place`` + ``collides`` and ``read_sensors``, but one query for
        the nearest obstacle first skips the ones that cannot be true (a car in the open sees
        nothing and costs one query instead of nine).
        """
        near = self._nearest((x, y), self._reach)
        if near >= self._reach:
            return False, [False] * len(self._offsets)
        crashed = False
        if near < self._half_diagonal:
            self.place(x, y, angle)
            crashed = self.collides()
        hits = self._hits
        lit = [
            near < reach and hits((x + f * cos - side * sin, y + f * sin + side * cos), r)
            for f, side, r, reach in self._offsets
        ]
        return crashed, lit

    def _public_hits(self, point: tuple[float, float], radius: float) -> bool:
        return self.space.point_query_nearest(point, radius, self._filter) is not None

    def _public_nearest(self, point: tuple[float, float], limit: float) -> float:
        hit = self.space.point_query_nearest(point, limit, self._filter)
        return limit if hit is None else hit.distance

    def _bind_fast_queries(self) -> None:
        """Use Chipmunk's point query through pymunk's cffi binding when it is there.

        pymunk's public query builds a result object per call (2-3 us when a sensor is lit);
        the raw call answers the same question in 0.5 us, which is most of a step's cost.
        A test checks that both give the same answers.
        """
        try:
            from pymunk._chipmunk import ffi, lib  # private: fall back to the public API

            query, space = lib.cpSpacePointQueryNearest, self.space._space
            everything = ffi.new("cpShapeFilter *", (0, 0xFFFFFFFF, 0xFFFFFFFF))[0]
            info = ffi.new("cpPointQueryInfo *")
            null = ffi.NULL
        except (ImportError, AttributeError):  # pragma: no cover - another pymunk build
            return

        def hits(point: tuple[float, float], radius: float) -> bool:
            return query(space, point, radius, everything, null) != null

        def nearest(point: tuple[float, float], limit: float) -> float:
            return limit if query(space, point, limit, everything, info) == null else info.distance

        self._hits, self._nearest = hits, nearest

    def clearance(self, x: float, y: float, limit: float) -> float:
        """Distance from ``(x, y)`` to the nearest obstacle, or ``limit`` if none is nearer."""
        return max(self._nearest((x, y), limit), 0.0)

    def free_distance(self, x: float, y: float, angle: float, limit: float) -> float:
        """How far a ray from ``(x, y)`` along ``angle`` goes before an obstacle (at most ``limit``)."""
        end = (x + limit * math.cos(angle), y + limit * math.sin(angle))
        hit = self.space.segment_query_first((x, y), end, 0.0, self._filter)
        return limit if hit is None else hit.alpha * limit

    def free_distances(
        self, x: float | np.ndarray, y: float | np.ndarray, cos: np.ndarray, sin: np.ndarray, limit: float
    ) -> np.ndarray:
        """``free_distance`` for many rays at once (the slab test on the rectangles, in NumPy).

        ``cos``/``sin`` give the ray directions; ``x``/``y`` one origin (the result has one
        distance per ray) or ``n`` origins (the result is ``(rays, n)``). Resets cast 72
        rays: pymunk's segment query costs 4 us a ray, this 0.3 us. A test checks they agree.
        """
        single = np.ndim(x) == 0
        ox, oy = np.atleast_1d(x), np.atleast_1d(y)  # (n,)
        c, s = np.asarray(cos)[:, None], np.asarray(sin)[:, None]  # (rays, 1)
        x0, y0, x1, y1 = (self._bounds[:, k, None, None] for k in range(4))  # (m, 1, 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            tx0, tx1 = (x0 - ox) / c, (x1 - ox) / c  # (m, rays, n)
            ty0, ty1 = (y0 - oy) / s, (y1 - oy) / s
        near = np.maximum(np.minimum(tx0, tx1), np.minimum(ty0, ty1))
        far = np.minimum(np.maximum(tx0, tx1), np.maximum(ty0, ty1))
        hit = (near <= far) & (far >= 0)
        dist = np.minimum(np.where(hit, np.maximum(near, 0.0), np.inf).min(axis=0), limit)
        return dist[:, 0] if single else dist
