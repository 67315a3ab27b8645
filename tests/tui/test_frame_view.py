"""Generic environments in the teaching session: it starts, steps and draws (FrameView)."""

from __future__ import annotations

import numpy as np
import pytest

from rdrkit.envs.schemas import schema_for
from rdrkit.tui.app import TeachApp
from rdrkit.tui.session import TeachSession
from rdrkit.tui.widgets.frame_view import FrameView, draw_features, draw_frame

from .helpers import steps, sync, until

# A Box env and a Discrete one by default; the other three with -m slow (about 1.5 s each).
GYM = [
    "CartPole-v1",
    "Taxi-v3",
    pytest.param("Acrobot-v1", marks=pytest.mark.slow),
    pytest.param("MountainCar-v0", marks=pytest.mark.slow),
    pytest.param("FrozenLake-v1", marks=pytest.mark.slow),
]


def test_a_frame_becomes_half_blocks_in_its_colours():
    img = np.zeros((4, 2, 3), dtype=np.uint8)
    img[0:2] = (255, 0, 0)  # top half red, bottom half blue
    img[2:4] = (0, 0, 255)
    squeezed = draw_frame(img, 2, 1)  # one row of cells: scaled to 1 x 2 pixels, aspect kept
    assert squeezed.plain == "▀"
    assert [str(span.style) for span in squeezed.spans] == ["#ff0000 on #0000ff"]
    full = draw_frame(img, 2, 2)
    assert full.plain == "▀▀\n▀▀"
    assert [str(s.style) for s in full.spans] == ["#ff0000 on #ff0000", "#0000ff on #0000ff"]


def test_without_a_frame_the_features_are_listed():
    case = schema_for("Taxi-v3").case_from_observation(328)
    assert draw_features(case).plain.split("\n")[0].split() == ["taxi-row", "3"]
    assert "waiting" in draw_features(None).plain


@pytest.mark.parametrize("env_id", GYM)
@sync
async def test_the_session_starts_steps_and_draws(tmp_path, env_id):
    path = tmp_path / "kb.rdr"
    session = TeachSession.create(path, env_id, user="tester")
    app = TeachApp(session, env_id, running=False)
    async with app.run_test(size=(100, 32)) as pilot:
        await steps(app, pilot, 2)
        view = app.main.query_one("#env", FrameView)
        await until(pilot, lambda: view.case is not None)
        await pilot.pause()
        drawn = view.render().plain
        names = schema_for(env_id).feature_names
        # a picture of the env where gymnasium can draw one, else the current features
        assert ("▀" in drawn) if view.frame is not None else all(n in drawn for n in names)
        assert app.loop.trainer.env_id == env_id
