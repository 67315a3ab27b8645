"""``run_batches``: a batch of runs through the compiled kernel (numba), run by run.

Each run is stepped in compiled code (``rdrkit.agents.kernel``), drawing from its own
generators; Python only sets up (``rdrkit.agents.kernel_setup``) and inserts the rules
users hand over into the runs' RDR models. Everything a run draws is
drawn as the reference ``Trainer`` draws it, so results equal the reference's bit for bit
(``tests/agents/test_kernel_equals_trainer.py``). The paper's two environments run here;
any other gymnasium environment runs through the ``Trainer`` itself, run by run.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rdrkit._jit import entry_point
from rdrkit.agents.batch_layout import Job, results_of, run_params
from rdrkit.agents.kernel import FINISHED, RULE_GIVEN, STARTS_USED, run
from rdrkit.agents.kernel_records import Draws, Learnt, Progress
from rdrkit.agents.kernel_setup import conditions_record, params_record, users_record, world_record
from rdrkit.agents.kernel_trials import KernelTrials
from rdrkit.agents.kinds import agent_kind
from rdrkit.agents.knobs import TRIAL_MARGINS, WORLD_KNOBS
from rdrkit.agents.rdr_model import initial_kb, insert_rule
from rdrkit.agents.spec import MOUNTAIN_CAR, SELF_DRIVING_CAR, ExperimentSpec, RunResults
from rdrkit.agents.streams import AGENT_DRAWS, USER_DRAWS, run_streams
from rdrkit.agents.user_table import UserMemory, user_table
from rdrkit.agents.vectorised import action_table
from rdrkit.envs import discretiser, schema_for
from rdrkit.errors import RdrValueError
from rdrkit.kb import Provenance

__all__ = ["run_batch", "run_batches"]

#: The environments the kernel steps; any other runs through the Trainer.
KERNEL_ENVS = (MOUNTAIN_CAR, SELF_DRIVING_CAR)


def run_batch(spec: ExperimentSpec, runs: Sequence[int]) -> RunResults:
    """Runs ``runs`` of ``spec``, together; row ``i`` equals ``run_reference(spec, runs[i])``."""
    return run_batches([(spec, runs)])[0]


def run_batches(jobs: Sequence[Job]) -> list[RunResults]:
    """Several experiments' runs; each job's results, in job order, as ``run_batch`` gives them.

    Runs whose env or users are built differently (another env, a ``WORLD_KNOBS`` knob) are
    batched apart.
    """
    out: list[RunResults | None] = [None] * len(jobs)

    def world(spec: ExperimentSpec) -> tuple:
        return (spec.env, *(getattr(spec, k) for k in WORLD_KNOBS))

    groups = dict.fromkeys(world(spec) for spec, _ in jobs)
    for key in groups:
        picked = [i for i, (spec, _) in enumerate(jobs) if world(spec) == key]
        group = [jobs[i] for i in picked]
        results = _KernelBatch(group).run() if key[0] in KERNEL_ENVS else [_through_trainer(j) for j in group]
        for i, result in zip(picked, results, strict=True):
            out[i] = result
    return out  # type: ignore[return-value]  # the loop above fills every slot


def _through_trainer(job: Job) -> RunResults:
    from rdrkit.agents.reference import run_reference

    spec, runs = job
    spec.check_pairing()
    return RunResults.concat([run_reference(spec, int(r)) for r in runs])


class _KernelBatch:
    """The runs of one env: their records, built once, then stepped by the kernel."""

    def __init__(self, jobs: Sequence[Job]) -> None:
        self.jobs = [(spec, tuple(int(r) for r in runs)) for spec, runs in jobs]
        for spec, runs in self.jobs:
            spec.check_pairing()
            if len(set(runs)) != len(runs):
                raise RdrValueError(f"{spec.name}: run indices must be distinct within an experiment")
        env_id, knobs = self.jobs[0][0].env, self.jobs[0][0].knobs()  # WORLD_KNOBS: the batch's
        self.env_id, self.schema = env_id, schema_for(env_id)
        disc = discretiser(env_id, offset=knobs.bins == "offset")
        streams = [run_streams(spec.seed, r) for spec, runs in self.jobs for r in runs]
        self.agent_gen = [s.agent for s in streams]
        self.user_gen = [s.user for s in streams]
        n, n_states, n_actions = len(streams), disc.n_states, disc.n_actions
        par, schedules, mc_starts = run_params(self.jobs)
        rdr = np.array([agent_kind(spec.agent).rdr_model for spec, runs in self.jobs for _ in runs])
        self.par = params_record(par, schedules, rdr)
        users = [spec.user for spec, runs in self.jobs for _ in runs]
        loses = np.array([spec.unavailable == "lost" for spec, runs in self.jobs for _ in runs])
        self.table = user_table(users, env_id, persistent=par.persistent, knobs=knobs, loses=loses)
        self.users = users_record(self.table, UserMemory.fresh(self.table, n_states, n_actions))
        self.conds = conditions_record(self.table, self.schema.feature_names)
        self.kbs = {int(i): initial_kb(env_id) for i in np.flatnonzero(rdr)}
        self._tables: dict[tuple, np.ndarray] = {}
        q = np.zeros((n, n_states, n_actions))  # untouched pages stay unallocated
        q_init = np.array([spec.q_init for spec, runs in self.jobs for _ in runs])
        if q_init.any():
            q += q_init[:, None, None]
        self.learnt = Learnt(
            q,
            np.full((n, n_states), -1, dtype=np.int8),
            np.zeros((n, n_states, n_actions), dtype=np.int8),
            np.zeros((n, n_states), dtype=np.int64),
            np.zeros((n, n_states), dtype=np.bool_),
            np.full((n, self.users.node.shape[1]), -1, dtype=np.int8),
        )
        # "trial" runs: a unit per rule their user can hand over, or one for a state-based advisor
        margin = np.array([TRIAL_MARGINS.get(spec.retention, 0.0) for spec, runs in self.jobs for _ in runs])
        self.trials = KernelTrials(
            par.trial, margin, rdr, par.retains_action, self.users.node.shape[1], self.users.chain.shape[1]
        )
        for i in self.kbs:
            self._set_table(i)
        longest = int(self.par.episodes.max())
        self.progress = Progress(
            np.zeros(n, dtype=np.int64),
            np.zeros(n, dtype=np.int64),
            np.zeros(n),
            np.zeros(n, dtype=np.int64),
            np.zeros((n, longest), dtype=np.int64),
            np.zeros((n, longest)),
            np.zeros((n, longest), dtype=np.int64),
            np.zeros((n, len(self.schema.features))),
            np.zeros((n, 2), dtype=np.int64),
        )
        env_seeds = [s.env_seed for s in streams]
        resets = np.array([spec.car_collision == "resets" for spec, runs in self.jobs for _ in runs])
        self.world, self.car_starts = world_record(
            env_id, knobs, env_seeds, mc_starts, self.par.episodes, resets
        )

    def run(self) -> list[RunResults]:
        scratch = np.zeros((2, len(self.schema.features)))
        rows = np.zeros(AGENT_DRAWS), np.zeros(USER_DRAWS)
        kernel = None  # run's compiled code for this batch's records (rdrkit._jit.entry_point)
        for i, (agent, user) in enumerate(zip(self.agent_gen, self.user_gen, strict=True)):
            draws = Draws(agent, user, *rows)
            args = (self.par, self.learnt, self.progress, self.trials.record, draws, self.users)
            if kernel is None:
                kernel = entry_point(run, (*args, self.conds, self.world, i, scratch))
            while True:
                status = kernel(*args, self.conds, self.world, i, scratch)
                if status == RULE_GIVEN:
                    self._insert_rule(i)  # into the run's RDR model; then the run goes on
                elif status == STARTS_USED and self.car_starts is not None:
                    self.car_starts.refill(i, self.world.taken)  # the car's pool; it goes on
                self.trials.end_episodes(np.array([i]), self.progress.episode, self.progress.reward_out)
                if status == FINISHED:
                    break
        p = self.progress
        return results_of(self.jobs, p.steps_out, p.reward_out, p.inter_out)

    def _insert_rule(self, i: int) -> None:
        """Run ``i``'s user handed over a rule on its last step: into its RDR model it goes."""
        name, condition, conclusion = self.table.rule_for(
            int(self.users.rule_user[i]), int(self.users.last[i])
        )
        episode, step = (int(v) for v in self.progress.rule_when[i])
        prov = Provenance(by=f"sim:{name}", episode=episode, step=step)
        case = self.schema.case_from_observation(self.progress.rule_obs[i])
        self.kbs[i], path = insert_rule(self.kbs[i], case, condition, conclusion, prov)
        self._set_table(i)
        self.trials.rule_added(i, self.kbs[i], path, self.table.conditions[int(self.users.rule_user[i])])

    def _set_table(self, i: int) -> None:
        """Run ``i``'s RDR model as its action per pattern of its user's conditions."""
        # the table depends on the tree's rules only (not on cornerstones or provenance), and
        # runs of one user mostly grow the same trees: build each distinct one once
        k = int(self.users.rule_user[i])
        shape = (k, *((path, node.condition, node.conclusion) for path, node in self.kbs[i].nodes()))
        if shape not in self._tables:
            self._tables[shape] = action_table(self.kbs[i], self.table.conditions[k], self.schema)
        table = self._tables[shape]
        self.learnt.table[i, : len(table)] = table
