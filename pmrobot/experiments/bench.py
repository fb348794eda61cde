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
import statistics
import time

import numpy as np
import torch

from pmrobot.env.world_env import WorldEnv
from pmrobot.learn.build import make_learner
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
            behaviour, random = schedule(trial)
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
    env = WorldEnv(world, cfg.env)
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
    greedy = [EpisodeSpec(b, "greedy") for b in range(learner.objectives)]

    def program():
        for trial in range(trials):
            behaviour, random = schedule(trial)
            learner.set_schedule(trial, trials)
            yield EpisodeSpec(behaviour, "learn", random)
            count = trial + 1
            if cfg.eval_every and (count % cfg.eval_every == 0 or count == trials):
                for spec in greedy:
                    _ = yield spec  # the episode comes back; it is not needed here

    start = time.perf_counter()
    run_programs([env], learner, [program()])
    total = time.perf_counter() - start
    refits = getattr(learner, "fit_seconds", 0.0)
    return {"kind": cfg.learner.kind, "trials": trials, "total_s": total, "environment_s": env_s, "refits_s": refits, "acting_s": total - env_s - refits}


def compare_learners(world: World, cfg: TrainConfig, trials: int, rounds: int = 1) -> dict:
    """The online and the fitted learner on `cfg` (its learner section otherwise as it is), `trials`
    trials each, in alternation over `rounds`; the ratio of their wall times is the median of the rounds'."""
    import dataclasses

    torch.set_num_threads(1)
    kinds = {k: dataclasses.replace(cfg, learner=dataclasses.replace(cfg.learner, kind=k)) for k in ("online", "fitted")}
    runs = [{k: learner_split(world, c, trials) for k, c in kinds.items()} for _ in range(rounds)]
    median = {k: {f: statistics.median(r[k][f] for r in runs) for f in ("total_s", "environment_s", "refits_s", "acting_s")} for k in kinds}
    return {"trials": trials, "rounds": rounds, **median, "fitted_over_online": statistics.median(r["fitted"]["total_s"] / r["online"]["total_s"] for r in runs)}


def format_learners(result: dict) -> str:
    lines = [f"{result['trials']} trials of training with the greedy evaluations, one core (medians of {result['rounds']} alternating round(s))"]
    for k in ("online", "fitted"):
        r = result[k]
        lines.append(
            f"  {k:<7} learner  {r['total_s']:>8.1f} s: environment {r['environment_s']:.1f} s, acting and learning steps "
            f"{r['acting_s']:.1f} s, refits {r['refits_s']:.1f} s"
        )
    lines.append(f"  fitted over online   {result['fitted_over_online']:>6.2f}x wall time")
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
