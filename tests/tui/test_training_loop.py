"""The training loop and the human advisor, without any UI."""

from __future__ import annotations

import threading
import time

from rdrkit.agents.advice import Advice
from rdrkit.agents.trainer import Trainer
from rdrkit.conditions import Compare, Feature, Number, Truth
from rdrkit.envs.schemas import MOUNTAIN_CAR_ID as MC
from rdrkit.kb import KnowledgeBase, Node
from rdrkit.tui.advisor import HumanAdvisor, SessionEnded
from rdrkit.tui.trainer_factory import describe
from rdrkit.tui.training_loop import TrainingLoop


def _kb() -> KnowledgeBase:
    return KnowledgeBase(root=Node(Truth(True), "EXPLORE"))


def _loop(advisor=None, **kw):
    posts = []
    trainer = Trainer(MC, advisor=advisor, seed=1, kb=_kb(), max_steps=50)
    loop = TrainingLoop(
        trainer, posts.append, describe=(lambda: describe(advisor)) if advisor else None, **kw
    )
    return loop, trainer, posts


def _run_in_thread(loop):
    t = threading.Thread(target=loop.run, daemon=True)
    t.start()
    return t


def _wait(pred, timeout=5.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(0.005)
    return False


def test_paused_loop_takes_exactly_the_single_steps_asked_for():
    loop, _trainer, posts = _loop(running=False)
    t = _run_in_thread(loop)
    for _ in range(3):
        loop.single_step()
    assert _wait(lambda: loop.total_steps == 3)
    time.sleep(0.15)
    assert loop.total_steps == 3  # paused: nothing more
    loop.stop()
    t.join(2)
    assert not t.is_alive()
    assert posts[-1].total_steps == 3 and not posts[-1].running


def test_full_speed_batches_many_steps_per_post():
    loop, _trainer, posts = _loop(running=True, speed=None, max_fps=10)
    t = _run_in_thread(loop)
    assert _wait(lambda: loop.total_steps > 2000)
    loop.stop()
    t.join(2)
    # Posts are bounded by the refresh rate, not by the number of steps.
    assert len(posts) < loop.total_steps / 50
    assert posts[-1].episode_steps  # episodes of 50 steps finished and made the curve


def test_speed_limit_is_kept():
    loop, _trainer, _posts = _loop(running=True, speed=20)
    t = _run_in_thread(loop)
    time.sleep(0.5)
    loop.stop()
    t.join(2)
    assert 3 <= loop.total_steps <= 16


def test_new_kb_reaches_the_trainer_between_steps():
    loop, trainer, _posts = _loop(running=False)
    t = _run_in_thread(loop)
    kb = KnowledgeBase(root=Node(Truth(True), "GO RIGHT"))
    loop.set_kb(kb)
    loop.single_step()
    assert _wait(lambda: loop.total_steps == 1)
    loop.stop()
    t.join(2)
    assert trainer.kb is kb


def test_advisor_blocks_the_loop_until_answered_and_the_answer_is_used():
    requests = []
    advisor = HumanAdvisor(requests.append)
    loop, trainer, _posts = _loop(advisor, running=True, speed=None)
    advisor.step_in()
    t = _run_in_thread(loop)
    assert _wait(lambda: requests)
    steps = loop.total_steps
    time.sleep(0.1)
    assert loop.total_steps == steps and advisor.waiting  # training waits for the person
    o = requests[0]
    assert o.case["position"] == describe(advisor)[0]["position"]
    rule = Compare(Feature("velocity"), ">=", Number(-1))
    advisor.answer(Advice(action=2, condition=rule, conclusion="GO RIGHT"))
    assert _wait(lambda: loop.total_steps > steps)
    loop.stop()
    t.join(2)
    assert trainer.interactions == 1
    assert trainer.kb.root.true is not None and trainer.kb.root.true.conclusion == "GO RIGHT"


def test_review_marks_step_in_automatically():
    requests = []
    advisor = HumanAdvisor(requests.append, review={"GO RIGHT"})
    loop, trainer, _posts = _loop(advisor, running=False)
    trainer.kb = KnowledgeBase(root=Node(Truth(True), "GO RIGHT"))
    ended = []

    def run():
        try:
            loop.run()
        except SessionEnded:
            ended.append(True)

    t = threading.Thread(target=run, daemon=True)
    t.start()
    loop.single_step()
    assert _wait(lambda: requests)
    assert requests[0].classification.conclusion == "GO RIGHT"
    advisor.end()  # the session closes while the thread waits: it is released
    t.join(2)
    assert not t.is_alive() and ended


def test_end_raises_session_ended_in_the_waiting_thread():
    advisor = HumanAdvisor(lambda o: None)
    advisor.step_in()
    errors = []

    def ask():
        try:
            advisor.advise(object())
        except SessionEnded as e:
            errors.append(e)

    t = threading.Thread(target=ask)
    t.start()
    assert _wait(lambda: advisor.waiting)
    advisor.end()
    t.join(2)
    assert errors
