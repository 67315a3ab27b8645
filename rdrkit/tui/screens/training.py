"""The main screen: the environment drawn live, the counters, the learning curve, the events."""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal
from textual.screen import Screen
from textual.widgets import Footer, RichLog, Static

from rdrkit.tui.messages import MainScreenReady
from rdrkit.tui.training import sensors_of
from rdrkit.tui.widgets.car_view import CarView
from rdrkit.tui.widgets.frame_view import FrameView
from rdrkit.tui.widgets.hill_view import HillView
from rdrkit.tui.widgets.learning_curve import LearningCurve
from rdrkit.tui.widgets.stats_panel import StatsPanel
from rdrkit.tui.worker import Snapshot

__all__ = ["TrainingScreen"]

MOUNTAIN_CAR = "rdrkit/MountainCar-v0"
SELF_DRIVING_CAR = "rdrkit/SelfDrivingCar-v0"


class TrainingScreen(Screen[None]):
    """What the person watches while the agent learns (the app's default screen)."""

    def __init__(self, env_id: str, title: Text) -> None:
        super().__init__()
        self.env_id = env_id
        self.title_text = title

    def compose(self) -> ComposeResult:
        yield Static(self.title_text, id="title-bar")
        with Horizontal(id="top"):
            if self.env_id == MOUNTAIN_CAR:
                yield HillView(id="env")
            elif self.env_id == SELF_DRIVING_CAR:
                yield CarView(id="env")
            else:  # any other gymnasium env: its frames, else its features
                yield FrameView(id="env")
            yield StatsPanel(id="stats")
        yield LearningCurve(id="learning")
        yield RichLog(id="events", max_lines=200, markup=False, wrap=False)
        yield Footer()

    def on_mount(self) -> None:
        self.query_one("#env").border_title = (
            "Mountain Car"
            if self.env_id == MOUNTAIN_CAR
            else "Self-driving car"
            if self.env_id == SELF_DRIVING_CAR
            else self.env_id
        )
        self.query_one("#learning").border_title = "learning curve"
        self.post_message(MainScreenReady())

    @property
    def map_size(self) -> tuple[int, int]:
        """The car map's size in cells; read from the training thread (a size is immutable)."""
        size = self.query_one("#env").size
        return max(size.width, 20), max(size.height - 3, 6)

    def show(self, s: Snapshot) -> None:
        """Draw one snapshot of training."""
        env = self.query_one("#env")
        if isinstance(env, HillView) and s.case is not None:
            env.position = float(s.case.get("position", 0.0))
            env.velocity = float(s.case.get("velocity", 0.0))
        elif isinstance(env, FrameView):
            env.case = s.case
            env.frame = s.frame
        elif isinstance(env, CarView):
            env.frame = s.frame
            env.sensors = sensors_of(s.case)
        self.query_one(LearningCurve).steps = s.episode_steps
        self.query_one(StatsPanel).snapshot = s

    def show_state(self, *, rules: int, file_state: str, review: str) -> None:
        stats = self.query_one(StatsPanel)
        stats.rules, stats.file_state, stats.review = rules, file_state, review

    def note(self, line: str, style: str = "") -> None:
        """Add a line to the event log."""
        self.query_one("#events", RichLog).write(Text(line, style))
