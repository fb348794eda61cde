"""`pmrobot validate-dynamics`: drive the pymunk robot and the reference model with the same torques.

Scenarios (20 s each at the trainer's control step): straight, spin in place, torque steps,
sinusoids and random torques, each on ground of torque scale 1, 0.8 and 0.2; a drive across
stripes of slippery and danger ground; and, given a world, a drive across that world's own terrain
(its obstacles and walls left out, so that only the dynamics are compared). The reference is given
the terrain scale the simulation found under each wheel at each step.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from pmrobot.physics.reference import POSE_NAMES, ReferenceModel
from pmrobot.physics.simulation import Simulation
from pmrobot.world.region import Region
from pmrobot.world.worldfile import RobotParams, World

DURATION_S = 20.0
TOLERANCES = {"x": 5e-3, "y": 5e-3, "phi": 1e-3, "v": 1e-3, "phidot": 1e-3}
"""Largest allowed |pymunk - reference| over a scenario: m, m, rad, m/s, rad/s."""
ERROR_ORDER = ("v", "phi", "phidot", "x", "y")
_OPEN_HALF_SIZE = 100.0  # m; no scenario gets near the walls


@dataclass
class ScenarioResult:
    name: str
    max_errors: dict[str, float]
    tolerances: dict[str, float]
    passed: bool
    simulated: np.ndarray
    """(steps + 1, 5) states of pymunk, columns as `model.POSE_NAMES`"""
    reference: np.ndarray
    terrain_steps: int = 0
    """steps with a wheel on slippery or danger ground"""
    split_steps: int = 0
    """steps with the two wheels on ground of different scale"""

    def as_dict(self) -> dict:
        return {
            "name": self.name,
            "max_errors": {k: self.max_errors[k] for k in ERROR_ORDER},
            "tolerances": {k: self.tolerances[k] for k in ERROR_ORDER},
            "passed": self.passed,
            "terrain_steps": self.terrain_steps,
            "split_steps": self.split_steps,
        }


def _open_world(robot: RobotParams, scale: float) -> World:
    h = _OPEN_HALF_SIZE
    regions = ()
    if scale != 1.0:
        kind = "slippery" if scale >= 0.5 else "danger"
        inner = h - 1.0
        regions = (Region("ground", kind, scale, polygon=((-inner, -inner), (inner, -inner), (inner, inner), (-inner, inner))),)
    return World("open", ((-h, -h), (h, h)), (0.0, 0.0), 0.0, (h - 2, h - 2), 0.3, robot, regions)


def _stripes_world(robot: RobotParams) -> World:
    h = _OPEN_HALF_SIZE
    regions = []
    for i, x in enumerate(np.arange(1.0, 40.0, 3.0)):
        kind, scale = ("slippery", 0.8) if i % 2 == 0 else ("danger", 0.2)
        regions.append(Region(f"stripe-{i}", kind, scale, polygon=((x, -h + 1), (x + 1.5, -h + 1), (x + 1.5, h - 1), (x, h - 1))))
    return World("stripes", ((-h, -h), (h, h)), (0.0, 0.0), 0.0, (h - 2, h - 2), 0.3, robot, tuple(regions))


def _terrain_only(world: World) -> World:
    """The world's slippery and danger regions, with its walls pushed far out and no obstacles."""
    (x0, y0), (x1, y1) = world.bounds
    pad = _OPEN_HALF_SIZE
    return dataclasses.replace(
        world,
        bounds=((x0 - pad, y0 - pad), (x1 + pad, y1 + pad)),
        regions=tuple(r for r in world.regions if r.kind != "obstacle"),
    )


def torque_profiles(steps: int, dt: float) -> dict[str, np.ndarray]:
    """The named (steps, 2) torque sequences [u_r, u_l] of the scenarios."""
    t = np.arange(steps) * dt
    rng = np.random.default_rng(20030101)
    levels = rng.uniform(-0.01, 0.03, size=(int(math.ceil(steps * dt / 2.0)) + 1, 2))
    return {
        "straight": np.tile([0.01, 0.01], (steps, 1)),
        "spin": np.tile([0.01, -0.01], (steps, 1)),
        "steps": levels[(t // 2.0).astype(int)],
        "sinusoid": np.stack([0.012 + 0.01 * np.sin(0.9 * t), 0.012 + 0.01 * np.sin(0.5 * t + 1.0)], axis=1),
        "random": rng.uniform(-0.01, 0.03, size=(steps, 2)),
    }


def run_scenario(name: str, world: World, torques: np.ndarray, dt: float, substeps: int, adaptive: bool = True) -> ScenarioResult:
    sim = Simulation(world, dt=dt, substeps=substeps, adaptive=adaptive)
    ref = ReferenceModel(world.robot, dt)
    simulated = np.empty((len(torques) + 1, 5))
    reference = np.empty_like(simulated)
    simulated[0] = reference[0] = sim.state()
    terrain_steps = split_steps = 0
    for i, (u_r, u_l) in enumerate(torques):
        scales = sim.step(u_r, u_l)
        terrain_steps += min(scales) < 1.0
        split_steps += scales[0] != scales[1]
        simulated[i + 1] = sim.state()
        reference[i + 1] = ref.step(reference[i], (u_r, u_l), scales)
    errors = np.abs(simulated - reference).max(axis=0)
    max_errors = {k: float(errors[POSE_NAMES.index(k)]) for k in ERROR_ORDER}
    passed = all(max_errors[k] <= TOLERANCES[k] for k in ERROR_ORDER)
    return ScenarioResult(name, max_errors, dict(TOLERANCES), passed, simulated, reference, terrain_steps, split_steps)


def validate_dynamics(world: World | None = None, dt: float = 0.1, substeps: int = 4, adaptive: bool = True) -> list[ScenarioResult]:
    """Run every scenario; with a world, its robot parameters and its terrain are the ones checked."""
    robot = world.robot if world is not None else RobotParams()
    steps = int(round(DURATION_S / dt))
    profiles = torque_profiles(steps, dt)
    results = []
    for scale in (1.0, 0.8, 0.2):
        ground = _open_world(robot, scale)
        for profile, torques in profiles.items():
            results.append(run_scenario(f"{profile}@{scale:g}", ground, torques, dt, substeps, adaptive))
    # A weave: the wheels cross each boundary at different moments.
    t = np.arange(steps) * dt
    weave = np.stack([0.008 + 0.001 * np.sin(0.4 * t), 0.008 - 0.001 * np.sin(0.4 * t)], axis=1)
    results.append(run_scenario("boundaries", _stripes_world(robot), weave, dt, substeps, adaptive))
    if world is not None:
        # Along the start heading (towards the target in most worlds), swaying a little.
        sway = np.stack([0.008 + 2e-4 * np.sin(0.6 * t), 0.008 - 2e-4 * np.sin(0.6 * t)], axis=1)
        results.append(run_scenario(f"terrain:{world.name}", _terrain_only(world), sway, dt, substeps, adaptive))
    return results


def report(results: list[ScenarioResult]) -> dict:
    """The `validate-dynamics --json` object."""
    return {"scenarios": [r.as_dict() for r in results], "passed": all(r.passed for r in results)}


def certificate(results: list[ScenarioResult], dt: float, substeps: int, adaptive: bool) -> dict:
    """The cross-check's figures as a run folder keeps them (physics.json): the settings it ran
    at, the pymunk version, and the worst errors and tolerances of every scenario."""
    import pymunk

    return {"pymunk": pymunk.version, "dt": dt, "substeps": substeps, "adaptive_substeps": adaptive, "duration_s": DURATION_S, **report(results)}


def certificate_line(cert: dict) -> str:
    """One line of a certificate: scenarios within tolerance, the worst position and speed errors, the settings."""
    scenarios = cert["scenarios"]
    worst = {k: max(s["max_errors"][k] for s in scenarios) for k in ERROR_ORDER}
    passed = sum(s["passed"] for s in scenarios)
    steps = f"{cert['substeps']} substeps{' (1 when no solid is near)' if cert['adaptive_substeps'] else ''}"
    return (
        f"physics: pymunk {cert['pymunk']} against the paper's model, {passed}/{len(scenarios)} scenarios within tolerance; "
        f"worst |x|,|y| {max(worst['x'], worst['y']):.1e} m, |v| {worst['v']:.1e} m/s, |phi| {worst['phi']:.1e} rad; dt {cert['dt']:g} s, {steps}"
    )


def format_table(results: list[ScenarioResult]) -> str:
    head = f"{'scenario':<18}" + "".join(f"{'|d' + k + '|':>12}" for k in ERROR_ORDER) + "  result"
    unit = {"v": "m/s", "phi": "rad", "phidot": "rad/s", "x": "m", "y": "m"}
    tol = f"{'tolerance':<18}" + "".join(f"{TOLERANCES[k]:>12.1e}" for k in ERROR_ORDER)
    units = f"{'':<18}" + "".join(f"{'[' + unit[k] + ']':>12}" for k in ERROR_ORDER)
    rows = [
        f"{r.name:<18}" + "".join(f"{r.max_errors[k]:>12.2e}" for k in ERROR_ORDER) + ("  ok" if r.passed else "  FAIL")
        for r in results
    ]
    passed = sum(r.passed for r in results)
    return "\n".join([head, units, tol, *rows, f"{passed}/{len(results)} scenarios within tolerance"])
