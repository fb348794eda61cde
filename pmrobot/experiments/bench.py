"""`pmrobot bench`: what one step costs, from bare pymunk up to a training step, measured in one run.

Each figure is the median of several repeats, and the ratios between them are reported too: on a
noisy machine a ratio measured in one run holds better than any absolute rate. One seed and many
seeds side by side are measured in alternation and their ratio is the median of the pairs' ratios.

The ceiling of seeds side by side: a training step is a learner step (batched over seeds) plus each
robot's environment step and bookkeeping. Of a robot's step, its pymunk step with the wheel model,
its terrain, contact and region queries (the "floor") remain however sensors, controller and rewards
are written; so N seeds can reach at most N (l1 + floor) / (lN + N floor) times one seed's rate,
l1 and lN the learner step of one and of N seeds.
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import statistics
import time

import gymnasium as gym
import numpy as np
import torch

from pmrobot.env.world_env import WorldEnv
from pmrobot.env.wrappers import ScalarReward
from pmrobot.learn.build import make_learner
from pmrobot.learn.collectors import Job, RobotsSideBySide, run_jobs
from pmrobot.learn.config import TrainConfig
from pmrobot.learn.rollouts import EpisodeSpec, evaluate_greedy, run_programs
from pmrobot.learn.training import schedule
from pmrobot.world.worldfile import World


def _median_rate(measure, repeats: int) -> float:
    """Median over repeats of (count / seconds) from `measure() -> (count, seconds)`."""
    return statistics.median(count / seconds for count, seconds in (measure() for _ in range(repeats)))


def _trials_side_by_side(world: World, cfg: TrainConfig, seeds: int, trials: int, trial_times: list[float] | None = None) -> tuple[int, float]:
    """(robot steps, seconds) of `trials` learning trials of each of `seeds` seeds in one process,
    after one untimed trial each (torch's first calls on new tensor shapes cost milliseconds)."""
    envs = [WorldEnv(world, cfg.env) for _ in range(seeds)]
    learner = make_learner(cfg, envs[0], tuple(range(cfg.seed, cfg.seed + seeds)))
    def warm_up():
        yield EpisodeSpec(0, "learn")

    run_programs(envs, learner, [warm_up() for _ in range(seeds)])
    count = 0

    def program():
        nonlocal count
        for trial in range(trials):
            behaviour, random = schedule(trial, cfg.learner.random_trials)
            began = time.perf_counter()
            episode = yield EpisodeSpec(behaviour, "learn", random)
            count += episode.steps
            if trial_times is not None:
                trial_times.append(time.perf_counter() - began)

    start = time.perf_counter()
    run_programs(envs, learner, [program() for _ in range(seeds)])
    return count, time.perf_counter() - start


def _learner_step_us(env: WorldEnv, cfg: TrainConfig, seeds: int, calls: int = 1000) -> float:
    """Microseconds of one `Learner.step` (Steps 6-7 and the grid at s') for `seeds` seeds, on a real
    observation, every component learning."""
    learner = make_learner(cfg, env, tuple(range(cfg.seed, cfg.seed + seeds)))
    obs, _ = env.reset()
    states = np.repeat(learner.state_inputs(obs[None]), seeds, axis=0)
    u_q, rewards = np.zeros((seeds, 2)), np.zeros((seeds, learner.objectives), dtype=np.float32)
    terminal, mask = np.zeros(seeds, dtype=bool), np.ones((seeds, learner.objectives), dtype=np.float32)
    for _ in range(50):  # torch's first calls on new shapes
        learner.step(states, u_q, rewards, states, terminal, mask)
    start = time.perf_counter()
    for _ in range(calls):
        learner.step(states, u_q, rewards, states, terminal, mask)
    return (time.perf_counter() - start) / calls * 1e6


def _robot_floor_us(env: WorldEnv, calls: int = 5000) -> float:
    """Microseconds a robot's control step costs however sensors, controller and rewards are written:
    `Simulation.step` at the world's start pose (wheel terrain, the contact check, pymunk's step with
    the wheel model's callbacks: one step unless a solid is within reach) and the region distances
    that sensors and controller read."""
    env.reset()
    sim = env.sim
    position = sim.position
    start = time.perf_counter()
    for _ in range(calls):  # at rest with no torque: the robot stays where it is
        sim.step(0.0, 0.0)
        sim.region_distances(position)
    return (time.perf_counter() - start) / calls * 1e6


def _bare_pymunk_steps(sim, steps: int, h: float) -> tuple[int, float]:
    """(pymunk steps, seconds) of the world's space under pymunk's own integrators (no wheel model)."""
    with sim.pymunk_integrators() as space:
        start = time.perf_counter()
        for _ in range(steps):
            space.step(h)
        return steps, time.perf_counter() - start


def _env_steps(env: WorldEnv, steps: int) -> tuple[int, float]:
    """(environment steps, seconds) under the controller alone, resetting at each episode's end."""
    env.reset()
    zero = np.zeros(2)
    start = time.perf_counter()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(zero)
        if terminated or truncated:
            env.reset()
    return steps, time.perf_counter() - start


STEP_PARTS = {
    "physics": ("sim", "step"),
    "read-outs": ("env", "_read"),
    "observation": ("env", "_observe"),
    "controller": ("env", "controller_torques"),
}
"""the parts of an environment step `env_step_split` times: the simulation's step (the pymunk step
with the wheel model, the wheels' terrain, the contact check), the read-outs (pose and region
distances), the observation (sensors, field bearings, range beams) and the controller's torques"""


def env_step_split(env: WorldEnv, steps: int) -> dict[str, float]:
    """Microseconds per environment step under the controller alone, in all and per STEP_PARTS part
    (the rest: rewards, info and the step's own bookkeeping); each part timed by a wrapper, whose
    own cost (a few tenths of a microsecond) is counted in the part."""
    spent = dict.fromkeys(STEP_PARTS, 0.0)
    originals = {}
    for part, (owner, name) in STEP_PARTS.items():
        target = env.sim if owner == "sim" else env
        original = getattr(target, name)
        originals[part] = (target, name)

        def timed(*args, _original=original, _part=part):
            began = time.perf_counter()
            out = _original(*args)
            spent[_part] += time.perf_counter() - began
            return out

        setattr(target, name, timed)
    try:
        count, seconds = _env_steps(env, steps)
    finally:
        for target, name in originals.values():
            delattr(target, name)  # the class's method again
    total = seconds / count * 1e6
    split = {part: s / count * 1e6 for part, s in spent.items()}
    return {"total": total, **split, "the rest": total - sum(split.values())}


def _evaluation(env: WorldEnv, learner) -> tuple[int, float]:
    """(1, seconds) of one greedy evaluation: every behaviour and the controller alone."""
    start = time.perf_counter()
    evaluate_greedy(env, learner)
    return 1, time.perf_counter() - start


def _frames(render_env: WorldEnv, redraw_world: bool, count: int = 60) -> tuple[int, float]:
    """(frames, seconds) of step + rgb_array render; `redraw_world`: the baseline that draws the whole
    figure each frame instead of the cached background."""
    render_env.reset()
    render_env.render()  # the first frame draws the world once
    zero = np.zeros(2)
    start = time.perf_counter()
    for _ in range(count):
        render_env.step(zero)
        if redraw_world:
            render_env.renderer.redraw()
        render_env.render()
    return count, time.perf_counter() - start


def learner_split(world: World, cfg: TrainConfig, trials: int) -> dict:
    """Seconds of `trials` trials of training in the paper's schedule with the greedy evaluations
    (training's episodes, without run folders, cross-check or checkpoints), split into the
    environment's steps, the fitted learner's refits and the rest (acting: the Q-net's choices,
    learning steps or storing, bookkeeping)."""
    return _split(WorldEnv(world, cfg.env), cfg, trials, lambda trial: None)


def set_split(worlds: list[World], cfg: TrainConfig, trials: int) -> dict:
    """`learner_split` of a run across a set of worlds (`pmrobot train A B ...`): every world's fields
    solved first (as the run solves them at each world's first trial), then `trials` trials, each on
    the world training draws for it (`training_world`), the greedy evaluations on the first world."""
    from pmrobot.env.world_set_env import WorldSetEnv
    from pmrobot.learn.training import training_world

    before = _resident_mib()
    began = time.perf_counter()
    env = WorldSetEnv(worlds, cfg.env)
    for index in range(len(worlds)):
        env.world_env(index)
    fields_s = time.perf_counter() - began
    fields_mib = _resident_mib() - before
    split = _split(env, cfg, trials, lambda trial: {"world": training_world(len(worlds), cfg.seed, trial)}, greedy_options={"world": 0})
    return {"worlds": len(worlds), "fields_s": fields_s, "fields_mib": fields_mib, **split, "resident_mib": _resident_mib()}


def _resident_mib() -> float:
    """This process's resident memory [MiB] (Linux; NaN elsewhere)."""
    try:
        for line in open("/proc/self/status", encoding="ascii"):
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return float("nan")


def format_set_split(result: dict) -> str:
    r = result
    return "\n".join([
        f"training across {r['worlds']} worlds, {r['trials']} trials ({r['kind']} learner), on one core:",
        f"  fields of every world: {r['fields_s']:.1f} s ({r['fields_s'] / r['worlds']:.2f} s a world), +{r['fields_mib']:.0f} MiB "
        f"({r['fields_mib'] / r['worlds']:.1f} MiB a world)",
        f"  trials: {r['total_s']:.1f} s = environment {r['environment_s']:.1f} s + refits {r['refits_s']:.1f} s + acting {r['acting_s']:.1f} s "
        f"({r['total_s'] / r['trials'] * 1000:.0f} ms a trial; {r['transitions_per_trial']:.0f} transitions a trial)",
        f"  resident memory at the end: {r['resident_mib']:.0f} MiB",
    ])


def _split(env, cfg: TrainConfig, trials: int, options_of, greedy_options: dict | None = None) -> dict:
    learner = make_learner(cfg, env)
    env_s = 0.0
    step = env.step

    def timed_step(action):
        nonlocal env_s
        began = time.perf_counter()
        out = step(action)
        env_s += time.perf_counter() - began
        return out

    env.step = timed_step
    greedy = [EpisodeSpec(b, "greedy", options=greedy_options) for b in range(learner.objectives)]

    def program():
        for trial in range(trials):
            behaviour, random = schedule(trial, cfg.learner.random_trials)
            learner.set_schedule(trial, trials)
            yield EpisodeSpec(behaviour, "learn", random, options=options_of(trial))
            count = trial + 1
            if cfg.eval_every and (count % cfg.eval_every == 0 or count == trials):
                for spec in greedy:
                    _ = yield spec  # the episode comes back; it is not needed here

    start = time.perf_counter()
    run_programs([env], learner, [program()])
    total = time.perf_counter() - start
    refits = getattr(learner, "fit_seconds", 0.0)
    stored = len(learner.stores[0]) if hasattr(learner, "stores") else 0
    return {"kind": cfg.learner.kind, "trials": trials, "total_s": total, "environment_s": env_s, "refits_s": refits, "acting_s": total - env_s - refits,
            "transitions_per_trial": stored / trials}


LEARNER_ARMS = ("online", "fitted-store", "fitted-drawn")
"""the learners `compare_learners` times: the online one, and the fitted one with each `fit_targets`"""

REFIT_STORE_SIZES = (10_000, 100_000)
"""the store sizes a refit is timed at, besides the config's store_capacity"""

PROJECTED_TRIALS = (1_000, 4_000, 10_000)


def _arm(cfg: TrainConfig, arm: str) -> TrainConfig:
    kind, _, targets = arm.partition("-")
    learner = dataclasses.replace(cfg.learner, kind=kind, **({"fit_targets": targets} if targets else {}))
    return dataclasses.replace(cfg, learner=learner)


def _fill_store(learner, size: int, rng: np.random.Generator) -> None:
    """Seed 0's store holds `size` random transitions of the learner's shapes (inputs of unit spread,
    returns of a few units, a bootstrap in 99 of 100, every component learning)."""
    from pmrobot.learn.fitted import TransitionStore

    store = learner.stores[0]
    fresh = TransitionStore(store.capacity, store.widths["states"], learner.objectives)
    for name, width in fresh.widths.items():
        fresh.arrays[name] = rng.standard_normal((size, width)).astype(np.float32)
    fresh.arrays["masks"][:] = 1.0
    fresh.arrays["reach"][:] = np.where(rng.random((size, 1)) < 0.01, 0.0, 0.73).astype(np.float32)
    fresh.count = size
    learner.stores[0] = fresh


def refit_seconds(world: World, cfg: TrainConfig, rounds: int = 1) -> dict:
    """Seconds of one refit of each `fit_targets` (pool: the config's fit_target_pool), at REFIT_STORE_SIZES and the config's store
    capacity, on stores of random transitions of the config's shapes (medians of `rounds`, after an
    untimed first refit: torch's first calls on new shapes cost seconds)."""
    env, rng = WorldEnv(world, cfg.env), np.random.default_rng(0)
    sizes = sorted({*(s for s in REFIT_STORE_SIZES if s < cfg.learner.store_capacity), cfg.learner.store_capacity})
    out = {}
    for targets in ("store", "drawn", "pool"):
        learner = make_learner(_arm(cfg, f"fitted-{targets}"), env)
        _fill_store(learner, sizes[0], rng)
        learner.refit(0, cfg.learner.fit_lr)
        out[targets] = {}
        for size in sizes:
            _fill_store(learner, size, rng)
            times = []
            for _ in range(rounds):
                began = time.perf_counter()
                learner.refit(0, cfg.learner.fit_lr)
                times.append(time.perf_counter() - began)
            out[targets][str(size)] = statistics.median(times)
    return out


def projected_run_s(split: dict, refits: dict[str, float], fit_every: int, capacity: int, trials: int) -> float:
    """A fitted run's wall time projected from a measured one (`split`, `learner_split`): its seconds
    per trial apart from refits, times `trials`, plus a refit every fit_every trials at the store size
    it will have then (the measured transitions per trial, up to the capacity), its seconds read off
    `refits` (store size -> seconds, linear between the sizes measured, the smallest's below them)."""
    sizes = sorted(int(s) for s in refits)
    seconds = [refits[str(s)] for s in sizes]
    per_trial = (split["total_s"] - split["refits_s"]) / split["trials"]
    total = per_trial * trials
    for at in range(fit_every, trials, fit_every):
        total += float(np.interp(min(capacity, at * split["transitions_per_trial"]), sizes, seconds))
    return total


def robots_side_by_side(world: World, cfg: TrainConfig, counts: tuple[int, ...], trials: int = 60) -> dict:
    """Transitions collected per second by 1 robot (in this process) and by k robots side by side
    (`pmrobot.learn.collectors`, worker processes), the same `trials` learning trials of the paper's
    schedule on the first net (the fitted learner with trial_streams), the workers' start-up
    not counted; and whether every count collected the same transitions. Beside them, Gymnasium's
    AsyncVectorEnv of k robots stepping under the controller alone: robot steps per second with a
    round trip between processes every control step, against one robot's steps in this process."""
    drawn = _arm(cfg, "fitted-drawn")
    c = dataclasses.replace(drawn, learner=dataclasses.replace(drawn.learner, trial_streams=True))
    env = WorldEnv(world, c.env)
    env.fresh_physics = True
    learner = make_learner(c, env)
    jobs = [Job(EpisodeSpec(behaviour, "learn", random), t) for t, (behaviour, random) in ((t, schedule(t, c.learner.random_trials)) for t in range(trials))]

    def collected(results) -> tuple[int, bytes]:
        digest = hashlib.sha256()
        for _, transitions in results:
            for name in sorted(transitions):
                digest.update(transitions[name].tobytes())
        return sum(len(t["states"]) for _, t in results), digest.digest()

    began = time.perf_counter()
    count, reference = collected(run_jobs(env, learner, jobs, c.trials))
    one = count / (time.perf_counter() - began)
    rates, same = {"1": one}, True
    for k in counts:
        if k == 1:
            continue
        with RobotsSideBySide(env, c, c.seed, k) as crew:
            crew.load_net(learner.net.parameters(0))
            crew.run(jobs[:k])  # each worker's first episode: its first calls on new shapes
            began = time.perf_counter()
            count_k, digest = collected(crew.run(jobs))
            rates[str(k)] = count_k / (time.perf_counter() - began)
            same = same and digest == reference and count_k == count
    steps = 2000
    _, seconds = _env_steps(WorldEnv(world, cfg.env), steps)
    per_step = {"1": steps / seconds}
    for k in counts:
        if k == 1:
            continue
        vector = gym.vector.AsyncVectorEnv([lambda: ScalarReward(WorldEnv(world, cfg.env)) for _ in range(k)])
        try:
            vector.reset(seed=0)
            zeros = np.zeros((k, 2), dtype=np.float32)
            for _ in range(50):
                vector.step(zeros)
            began = time.perf_counter()
            for _ in range(steps // k):
                vector.step(zeros)
            per_step[str(k)] = (steps // k) * k / (time.perf_counter() - began)
        finally:
            vector.close()
    return {"trials": trials, "transitions_per_s": rates, "over_one_robot": {k: r / one for k, r in rates.items()}, "same_transitions": same,
            "async_vector_env_steps_per_s": per_step, "async_vector_env_over_one_robot": {k: r / per_step["1"] for k, r in per_step.items()}}


def compare_learners(world: World, cfg: TrainConfig, trials: int, rounds: int = 1, robots: tuple[int, ...] | None = None) -> dict:
    """The online and the fitted learner on `cfg` (its learner section otherwise as it is), the fitted
    one with each `fit_targets`, `trials` trials each, in alternation over `rounds`; the ratios of
    their wall times are the medians of the rounds'. Then a refit's seconds at three store sizes, the
    wall time of PROJECTED_TRIALS trials projected from the measured run (the measured one beside its
    own projection), and robots side by side at `robots` counts (default 1, 2, 4 and the machine's cores)."""
    torch.set_num_threads(1)
    runs = [{arm: learner_split(world, _arm(cfg, arm), trials) for arm in LEARNER_ARMS} for _ in range(rounds)]
    fields = ("total_s", "environment_s", "refits_s", "acting_s", "transitions_per_trial")
    median = {arm: {"trials": trials, **{f: statistics.median(r[arm][f] for r in runs) for f in fields}} for arm in LEARNER_ARMS}
    refits = refit_seconds(world, cfg, rounds)
    learner = cfg.learner
    capacity = str(learner.store_capacity)
    smallest = str(min(int(s) for s in refits["drawn"]))
    # fit_targets pool: its refits on the drawn run's steps (the two differ only in their refits)
    measured = {**{arm: median[arm] for arm in LEARNER_ARMS[1:]}, "fitted-pool": median["fitted-drawn"]}
    projected = {
        arm: {str(n): projected_run_s(split, refits[arm.split("-")[1]], learner.fit_every, learner.store_capacity, n) for n in (trials, *PROJECTED_TRIALS)}
        for arm, split in measured.items()
    }
    cores = os.cpu_count() or 1
    counts = robots or tuple(sorted({1, 2, 4, cores}))
    return {
        "world": world.name, "recipe": cfg.recipe, "trials": trials, "rounds": rounds, "cores": cores, **median,
        "fitted_over_online": {arm: statistics.median(r[arm]["total_s"] / r["online"]["total_s"] for r in runs) for arm in LEARNER_ARMS[1:]},
        "refit_s": refits,
        "refit_s_per_trial": {t: {s: v / learner.fit_every for s, v in sizes.items()} for t, sizes in refits.items()},
        "refit_at_capacity_over_smallest": {t: sizes[capacity] / sizes[smallest] for t, sizes in refits.items()},
        "projected_s": projected,
        "projected_over_1000": {arm: {n: p[n] / p["1000"] for n in ("4000", "10000")} for arm, p in projected.items()},
        "robots": robots_side_by_side(world, cfg, counts),
    }


def format_learners(result: dict) -> str:
    lines = [f"world {result['world']}, recipe {result['recipe']}: {result['trials']} trials of training with the greedy evaluations, "
             f"one core (medians of {result['rounds']} alternating round(s))"]
    for arm in LEARNER_ARMS:
        r = result[arm]
        over = f"   ({result['fitted_over_online'][arm]:.2f}x the online learner)" if arm in result["fitted_over_online"] else ""
        lines.append(
            f"  {arm:<13} {r['total_s']:>8.1f} s: environment {r['environment_s']:.1f} s, acting and learning steps "
            f"{r['acting_s']:.1f} s, refits {r['refits_s']:.1f} s{over}"
        )
    lines.append("  one refit, on a store of random transitions of the config's shapes [s per trial: the refit over fit_every]")
    for targets, sizes in result["refit_s_per_trial"].items():
        cells = ", ".join(f"{int(s):,} transitions {v:.3f}" for s, v in sizes.items())
        lines.append(f"    fit_targets {targets:<5}  {cells}   (at the capacity {result['refit_at_capacity_over_smallest'][targets]:.2f}x the smallest)")
    lines.append("  projected wall time (the measured run's seconds per trial apart from refits, and a refit every fit_every trials at its store's size)")
    for arm, p in result["projected_s"].items():
        cells = ", ".join(f"{int(n):,} trials {s:.0f} s" for n, s in p.items() if int(n) != result["trials"] or n in ("1000", "4000", "10000"))
        ratios = result["projected_over_1000"][arm]
        check = (f"the {result['trials']:,} measured: {result[arm]['total_s']:.0f} s, projected {p[str(result['trials'])]:.0f} s" if arm in result
                 else "on fitted-drawn's steps")
        lines.append(f"    {arm:<13} {cells}; 4,000 over 1,000 {ratios['4000']:.2f}x, 10,000 over 1,000 {ratios['10000']:.2f}x ({check})")
    robots = result["robots"]
    cells = ", ".join(f"{k}: {v:,.0f}/s ({robots['over_one_robot'][k]:.2f}x)" for k, v in robots["transitions_per_s"].items())
    lines.append(f"  robots side by side, transitions collected ({result['cores']} cores here; the same transitions at every count: "
                 f"{'yes' if robots['same_transitions'] else 'NO'})  {cells}")
    cells = ", ".join(f"{k}: {v:,.0f}/s ({robots['async_vector_env_over_one_robot'][k]:.2f}x)" for k, v in robots["async_vector_env_steps_per_s"].items())
    lines.append(f"  Gymnasium AsyncVectorEnv, robot steps under the controller alone, a round trip every step  {cells}")
    return "\n".join(lines)


RANGE_BEAMS = 16
"""the range sensor the benchmark prices: 16 beams, two segment queries each per step"""


def bench(world: World, cfg: TrainConfig, repeats: int = 5, steps: int = 2000, trials: int = 6, seeds: int = 8) -> dict:
    """Measure pymunk, environment and training step rates and the time of a full run, single core."""
    torch.set_num_threads(1)
    env = WorldEnv(world, cfg.env)
    h = cfg.env.dt / cfg.env.substeps
    learner = make_learner(cfg, env)
    render_env = WorldEnv(world, cfg.env, render_mode="rgb_array")
    trial_times: list[float] = []
    render_rate = _median_rate(lambda: _frames(render_env, False), repeats)
    redraw_rate = _median_rate(lambda: _frames(render_env, True), repeats)
    pymunk_rate = _median_rate(lambda: _bare_pymunk_steps(env.sim, steps * cfg.env.substeps, h), repeats)
    env_rate = _median_rate(lambda: _env_steps(env, steps), repeats)
    # The range sensor: the same steps with 16 beams, in alternation with none, so the ratio is of one moment.
    beams = RANGE_BEAMS
    plain = WorldEnv(world, dataclasses.replace(cfg.env, range_beams=0))
    ranged = WorldEnv(world, dataclasses.replace(cfg.env, range_beams=beams))
    range_pairs = [(_env_steps(plain, steps), _env_steps(ranged, steps)) for _ in range(repeats)]
    range_ratio = statistics.median((t_beams / c_beams) / (t_plain / c_plain) for (c_plain, t_plain), (c_beams, t_beams) in range_pairs)
    range_us = statistics.median(1e6 * (t_beams / c_beams - t_plain / c_plain) for (c_plain, t_plain), (c_beams, t_beams) in range_pairs)
    # One seed and many seeds in alternation, so that each ratio compares two runs of the same moment.
    pairs = [(_trials_side_by_side(world, cfg, 1, trials, trial_times), _trials_side_by_side(world, cfg, seeds, trials)) for _ in range(repeats)]
    train_rate = statistics.median(c / t for (c, t), _ in pairs)
    seeds_rate = statistics.median(c / t for _, (c, t) in pairs)
    seeds_ratio = statistics.median((c8 / t8) / (c1 / t1) for (c1, t1), (c8, t8) in pairs)
    learner_one = statistics.median(_learner_step_us(env, cfg, 1) for _ in range(repeats))
    learner_many = statistics.median(_learner_step_us(env, cfg, seeds) for _ in range(repeats))
    floor = statistics.median(_robot_floor_us(env) for _ in range(repeats))
    eval_seconds = 1.0 / _median_rate(lambda: _evaluation(env, learner), repeats)
    trial_seconds = statistics.median(trial_times)
    evaluations = cfg.trials // cfg.eval_every + 1 if cfg.eval_every else 0
    projected = trial_seconds * cfg.trials + eval_seconds * evaluations
    control_step_pymunk_rate = pymunk_rate / cfg.env.substeps  # bare pymunk per control step
    return {
        "world": world.name,
        "recipe": cfg.recipe,
        "substeps": cfg.env.substeps,
        "pymunk_steps_per_s": pymunk_rate,
        "env_steps_per_s": env_rate,
        "train_steps_per_s": train_rate,
        "seeds": seeds,
        f"seeds{seeds}_robot_steps_per_s": seeds_rate,
        "trial_s": trial_seconds,
        "evaluation_s": eval_seconds,
        "paper_recipe_projected_s": projected,
        "learner_step_us": {"1": learner_one, str(seeds): learner_many},
        "robot_floor_us": floor,
        "range_beams": beams,
        "range_sensor_us_per_step": range_us,
        "env_step_split_us": {"plain": env_step_split(plain, steps), f"{beams} beams": env_step_split(ranged, steps)},
        "rgb_array_frames_per_s": render_rate,
        "rgb_array_full_redraw_frames_per_s": redraw_rate,
        "ratios": {
            "rgb_array_cached_over_full_redraw": render_rate / redraw_rate,
            "env_cost_over_bare_pymunk": control_step_pymunk_rate / env_rate,
            "env_cost_over_one_bare_step": pymunk_rate / env_rate,
            "train_cost_over_env": env_rate / train_rate,
            f"env_step_with_{beams}_beams_over_without": range_ratio,
            f"seeds{seeds}_over_one_seed": seeds_ratio,
            # What seeds side by side could reach over one seed if everything else a step does
            # (sensors, controller, rewards, bookkeeping) cost nothing, for one seed and for many.
            f"seeds{seeds}_ceiling": seeds * (learner_one + floor) / (learner_many + seeds * floor),
        },
    }


def format_bench(result: dict) -> str:
    r, n = result["ratios"], result["seeds"]
    range_ratio = r[f"env_step_with_{result['range_beams']}_beams_over_without"]
    return "\n".join(
        [
            f"world {result['world']}, recipe {result['recipe']}, one core (medians of repeats)",
            f"  bare pymunk space.step   {result['pymunk_steps_per_s']:>12,.0f} /s",
            f"  environment step         {result['env_steps_per_s']:>12,.0f} /s   "
            f"({r['env_cost_over_bare_pymunk']:.1f}x the {result['substeps']} bare pymunk steps of a substepped control step, "
            f"{r['env_cost_over_one_bare_step']:.0f}x one)",
            *(f"    {name}: " + ", ".join(f"{part} {us:.1f}" for part, us in split.items()) + " us"
              for name, split in result["env_step_split_us"].items()),
            f"  range sensor             {result['range_sensor_us_per_step']:>12.0f} us a step for {result['range_beams']} beams "
            f"(an environment step with it costs {range_ratio:.2f}x one without, in alternation)",
            f"  training step            {result['train_steps_per_s']:>12,.0f} /s   ({r['train_cost_over_env']:.1f}x an environment step)",
            f"  {result['seeds']} seeds side by side   {result[f'seeds{n}_robot_steps_per_s']:>12,.0f} robot steps/s   "
            f"({r[f'seeds{n}_over_one_seed']:.1f}x one seed, in alternating runs)",
            f"  learner step             {result['learner_step_us']['1']:>12.0f} us for one seed, "
            f"{result['learner_step_us'][str(n)]:.0f} us for {n}",
            f"  a robot's floor          {result['robot_floor_us']:>12.1f} us   (pymunk step with the wheel model, terrain, "
            f"contact check, region distances)",
            f"  ceiling for {n} seeds     {r[f'seeds{n}_ceiling']:>12.1f}x  one seed, if sensors, controller, rewards and "
            f"bookkeeping cost nothing",
            f"  rgb_array frame          {result['rgb_array_frames_per_s']:>12.1f} /s   (step + render; "
            f"{r['rgb_array_cached_over_full_redraw']:.1f}x redrawing the whole figure each frame)",
            f"  one trial                {result['trial_s']:>12.3f} s",
            f"  one greedy evaluation    {result['evaluation_s']:>12.3f} s",
            f"  projected 1000-trial run {result['paper_recipe_projected_s']:>12.1f} s",
        ]
    )
