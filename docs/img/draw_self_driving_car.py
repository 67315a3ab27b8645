"""Draw docs/img/self_driving_car.png: the map, and the sensor layout in the car's frame.

Run ``python docs/img/draw_self_driving_car.py``; it reads the layout from the environment's
data (``rdrkit.envs.car_track``), so the picture follows any change to it.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import Circle, Rectangle

from rdrkit.envs import SelfDrivingCarEnv
from rdrkit.envs.car_track import DEFAULT_SENSORS

OUT = Path(__file__).with_name("self_driving_car.png")


def main() -> None:
    env = SelfDrivingCarEnv(render_mode="rgb_array")
    env.reset(seed=0)
    env.x, env.y, env.heading, env.velocity = 14.0, 47.2, 0, 2.0  # left-front lit (red)
    env.step(4)
    fig, (ax_map, ax_car) = plt.subplots(1, 2, figsize=(13, 5), gridspec_kw={"width_ratios": [1.7, 1]})
    width, height = env.size
    ax_map.imshow(env.render(), extent=(0, width, 0, height))
    ax_map.set_title("rdrkit/SelfDrivingCar-v0: the map (metres)")
    labels = [
        (14, 38, "open area", 0),
        (14, 12, "open area", 0),
        (51, 46.5, "top corridor (5 m)", 0),
        (76.5, 25, "right corridor (5 m)", 90),
        (51, 3.5, "bottom corridor (5 m)", 0),
    ]
    for x, y, text, rotation in labels:
        ax_map.text(x, y, text, color="orange", ha="center", va="center", fontsize=9, rotation=rotation)
    ax_car.set_title("sensors in the car's frame (forward, left) m")
    length, breadth = env.track.car_size
    ax_car.add_patch(Rectangle((-length / 2, -breadth / 2), length, breadth, color="#285ae6"))
    ax_car.plot([0, length / 2], [0, 0], color="#fadc28", lw=3)
    for s in DEFAULT_SENSORS:
        ax_car.add_patch(Circle((s.forward, s.left), s.radius, color="#3cc85a"))
        dy = 0.45 if s.left >= 0 else -0.45
        ax_car.text(
            s.forward,
            s.left + dy,
            f"{s.name}\n({s.forward:g}, {s.left:g})",
            ha="center",
            va="bottom" if dy > 0 else "top",
            fontsize=8,
        )
    ax_car.set_xlim(-2, 7.5)
    ax_car.set_ylim(-3.6, 3.6)
    ax_car.set_aspect("equal")
    ax_car.grid(alpha=0.3)
    ax_car.set_xlabel("forward (m)")
    ax_car.set_ylabel("left (m)")
    fig.tight_layout()
    fig.savefig(OUT, dpi=110)


if __name__ == "__main__":
    main()
