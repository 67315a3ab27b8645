"""What the demonstration shows, where the crash breakpoint stops, what "advice" counts."""

from __future__ import annotations

from rdrkit.agents.advice import Opportunity
from rdrkit.agents.users import RuleUser
from rdrkit.kb import Case
from rdrkit.syntax import bundled_kb
from rdrkit.tui.advisor import HumanAdvisor
from rdrkit.tui.breakpoints import Breakpoint
from rdrkit.tui.screens.step_in import StepInScreen
from rdrkit.tui.widgets.stats_panel import StatsPanel

from .helpers import MC, commit_rule, make_app, new_kb_file, steps, sync, until


def _opportunity(step: int) -> Opportunity:
    case = Case.of(position=-0.5, velocity=0.001 * step)
    return Opportunity(MC, case, 0, 0, "GO LEFT", "greedy", None, 0, step)


def test_the_crash_breakpoint_opens_on_the_step_that_crashed_not_the_next_one():
    asked: list[Opportunity] = []
    advisor = HumanAdvisor(lambda o, *extra: (asked.append(o), advisor.answer(None)))
    advisor.breakpoints = (Breakpoint("crash", "crash"),)
    crashing = _opportunity(7)
    advisor.advise(crashing)  # the step whose action crashes the car
    advisor.after_step(crashed=True)
    assert asked == [crashing] and "crashed" in advisor.reason
    advisor.advise(_opportunity(0))  # the next episode's first step is not shown again
    assert asked == [crashing]


@sync
async def test_the_demo_shows_a_later_case_beside_the_cornerstone_of_a_rule_it_gave(tmp_path):
    path = new_kb_file(tmp_path)
    user = RuleUser(bundled_kb("mc_full"), MC, "MC-FULL")
    app = make_app(path, demo_user=user, demo_speed=4, speed=None)  # the look lasts 0.75 s
    async with app.run_test(size=(120, 40)) as pilot:
        await until(pilot, lambda: app.loop is not None)
        await pilot.press("space")

        def beside_a_cornerstone() -> bool:
            return isinstance(app.screen, StepInScreen) and app.screen.cornerstone is not None

        await until(pilot, beside_a_cornerstone, timeout=60)
        screen = app.screen
        assert "checks its rule" in screen.reason
        assert screen.opportunity.episode > 0  # a case of a later episode, not the rule's own
        title = str(screen.query_one("#diff-title").render())
        assert "vs the cornerstone of line" in title
        await until(pilot, lambda: not isinstance(app.screen, StepInScreen), timeout=10)  # it agrees


@sync
async def test_the_advice_counter_counts_advice_given_not_rules_added(tmp_path):
    app = make_app(new_kb_file(tmp_path))
    async with app.run_test(size=(120, 40)) as pilot:
        await steps(app, pilot, 1)
        await commit_rule(app, pilot, "GO RIGHT", "velocity > -1")  # holds on every case
        await steps(app, pilot, 20)
        s = app.snapshot
        assert s.offered == 20 and 0 < s.followed <= 20  # one rule, advice on each step since
        text = str(app.main.query_one(StatsPanel).render())
        assert f"advice  followed {s.followed} of 20\n" in text
