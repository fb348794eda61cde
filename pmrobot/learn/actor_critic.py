"""Vector actor-critic (`learner.kind: actor_critic`): a policy per behaviour and one critic whose heads
learn every objective from every behaviour's data, which is cross-criticism for the critic.

Each behaviour k has its own actor, a tanh network from the state to one logit per torque pair of the
grid; in its own trials it samples from their softmax, and greedily it takes their argmax. The critic
has a value head per objective (`ac_critic: per_objective`, one network each, as SB3's PPO keeps its
value net apart; or `shared`, one trunk). Each behaviour's trials fill a rollout of whole episodes;
once it holds `ac_rollout` steps, that behaviour's actor takes PPO's clipped update (Schulman et al.,
2017) for `ac_epochs` passes of `ac_batch_size` minibatches, with GAE(lambda) advantages from its own
objective's head, while every head learns from the same minibatches: the behaviour's own head towards
its GAE return, every other objective's head towards its V-trace target (Espeholt et al., 2018),
which corrects the other behaviour's actions by the truncated likelihood ratios pi_j(a|s) / pi_k(a|s)
so that head j still learns the value of behaviour j. With cross-criticism off, only head k learns
from behaviour k's data. On-policy the V-trace target is the GAE return, so with cross-criticism off
each behaviour is PPO on its objective alone.

Acting runs on numpy copies of the actors' weights (they change only at updates): one small matrix
product per step. Between updates nothing learns, so the rollout of behaviour k is always collected by
the actor it updates. The initialisation is SB3's (orthogonal, gain sqrt 2 in the hidden layers, 0.01
at the logits, 1 at the values; Adam with eps 1e-5).
"""

from __future__ import annotations

import math
import time

import numpy as np
import torch

from pmrobot.learn.learner import GridActing
from pmrobot.learn.learner_config import LearnerConfig
from pmrobot.learn.runfolder import AC_NET_KEY

ROLLOUT_FIELDS = ("states", "actions", "logp", "rewards", "next_states", "terminal", "last")
"""a step of a rollout: state inputs, grid pair index, its log-probability under the acting policy,
rewards per objective, next state inputs, terminal (no bootstrap) and last step of its episode"""

UPDATE_STREAM = 3
"""each seed's minibatch order comes from generator (seed, UPDATE_STREAM)"""


def _mlp(widths: list[int], out_gain: float, generator: torch.Generator) -> torch.nn.Sequential:
    layers: list[torch.nn.Module] = []
    for i, (n_in, n_out) in enumerate(zip(widths[:-1], widths[1:])):
        last = i == len(widths) - 2
        linear = torch.nn.Linear(n_in, n_out)
        with torch.no_grad():
            torch.nn.init.orthogonal_(linear.weight, gain=out_gain if last else math.sqrt(2), generator=generator)
            linear.bias.zero_()
        layers += [linear] if last else [linear, torch.nn.Tanh()]
    return torch.nn.Sequential(*layers)


def rollout_tensors(steps: list[tuple]) -> dict[str, torch.Tensor]:
    """A rollout's steps (tuples in ROLLOUT_FIELDS order) as one tensor per field: what an update learns
    from, and what a checkpoint keeps of a rollout not yet learnt from."""
    columns = list(zip(*steps))
    return {
        "states": torch.from_numpy(np.stack(columns[0]).astype(np.float32)),
        "actions": torch.tensor(columns[1], dtype=torch.int64),
        "logp": torch.tensor(columns[2], dtype=torch.float32),
        "rewards": torch.from_numpy(np.stack(columns[3]).astype(np.float32)),
        "next_states": torch.from_numpy(np.stack(columns[4]).astype(np.float32)),
        "terminal": torch.tensor(columns[5], dtype=torch.bool),
        "last": torch.tensor(columns[6], dtype=torch.bool),
    }


class ActorCriticNets:
    """Each seed's actors (one per behaviour) and critics (one with a head per objective, or one per
    objective), as `torch.nn.ModuleDict`s, with an Adam optimiser per network."""

    def __init__(self, cfg: LearnerConfig, state_inputs: int, objectives: int, seeds: tuple[int, ...], candidates: int):
        self.objectives, self.candidates = objectives, candidates
        hidden = [cfg.ac_hidden] * cfg.ac_layers
        self.modules: list[torch.nn.ModuleDict] = []
        self.optimisers: list[dict[str, torch.optim.Adam]] = []
        for seed in seeds:
            generator = torch.Generator().manual_seed(seed)
            nets = {f"actor{k}": _mlp([state_inputs, *hidden, candidates], 0.01, generator) for k in range(objectives)}
            if cfg.ac_critic == "shared":
                nets["critic"] = _mlp([state_inputs, *hidden, objectives], 1.0, generator)
            else:
                nets.update({f"critic{k}": _mlp([state_inputs, *hidden, 1], 1.0, generator) for k in range(objectives)})
            module = torch.nn.ModuleDict(nets)
            self.modules.append(module)
            self.optimisers.append({name: torch.optim.Adam(net.parameters(), lr=cfg.ac_lr, eps=1e-5) for name, net in module.items()})
        self.shared = cfg.ac_critic == "shared"

    def values(self, seed: int, states: torch.Tensor) -> torch.Tensor:
        """(rows, objectives) state values."""
        m = self.modules[seed]
        if self.shared:
            return m["critic"](states)
        return torch.cat([m[f"critic{k}"](states) for k in range(self.objectives)], dim=1)

    def log_policy(self, seed: int, behaviour: int, states: torch.Tensor) -> torch.Tensor:
        """(rows, candidates) log-probabilities of behaviour's policy."""
        return torch.log_softmax(self.modules[seed][f"actor{behaviour}"](states), dim=1)

    def parameters(self, seed: int = 0) -> dict[str, torch.Tensor]:
        """Seed `seed`'s tensors in the saved format: ac.<net>.<layer>.weight / .bias and the marker."""
        out = {f"ac.{k}": v.detach().clone() for k, v in self.modules[seed].state_dict().items()}
        out[AC_NET_KEY] = torch.tensor(self.objectives)
        return out

    def load_parameters(self, params: dict[str, torch.Tensor], seed: int = 0) -> None:
        if set(params) != set(self.parameters(seed)):
            raise KeyError(f"actor-critic tensors {sorted(params)} are not those of this config's nets")
        self.modules[seed].load_state_dict({k[3:]: v for k, v in params.items() if k != AC_NET_KEY})

    def actor_arrays(self, seed: int) -> list[list[tuple[np.ndarray, np.ndarray]]]:
        """Per layer, the actors' stacked (weights (behaviours, out, in), biases (behaviours, out)) as numpy."""
        m = self.modules[seed]
        actors = [[layer for layer in m[f"actor{k}"] if isinstance(layer, torch.nn.Linear)] for k in range(self.objectives)]
        return [(np.stack([a[i].weight.detach().numpy() for a in actors]).astype(np.float32),
                 np.stack([a[i].bias.detach().numpy() for a in actors]).astype(np.float32)) for i in range(len(actors[0]))]


class VectorActorCritic(GridActing):
    """The vector actor-critic of one or more seeds, with the other learners' interface to the
    rollouts: `q_grid` (here each behaviour's log-probabilities over the grid), `act`, `step`, checkpoints."""

    def __init__(self, cfg: LearnerConfig, bound: float, input_offset: np.ndarray, input_scale: np.ndarray, objectives: int, seeds: tuple[int, ...] = (0,), controllers: tuple | None = None):
        super().__init__(cfg, bound, input_offset, input_scale, objectives, seeds, controllers)
        self.net = ActorCriticNets(cfg, len(self._offset), objectives, self.seeds, len(self.grid))
        self.update_rngs = [np.random.default_rng([seed, UPDATE_STREAM]) for seed in self.seeds]
        self._gammas = np.array(cfg.gammas()[:objectives], dtype=np.float64)
        n = len(self.seeds)
        self._acting = [self.net.actor_arrays(s) for s in range(n)]
        self._chosen: list[tuple[int, int, float] | None] = [None] * n  # (behaviour, pair, log-probability) of the last sampled choice
        self._episode: list[list[tuple]] = [[] for _ in range(n)]  # the running episode's steps (ROLLOUT_FIELDS)
        self._rollouts: list[list[list[tuple]]] = [[[] for _ in range(objectives)] for _ in range(n)]  # finished episodes' steps per behaviour
        self.updates = [[0] * objectives for _ in range(n)]
        """PPO updates so far, per seed and behaviour"""
        self.fit_seconds = 0.0

    # -- acting ---------------------------------------------------------------------------------

    def _log_probs(self, seed: int, state: np.ndarray) -> np.ndarray:
        h = np.broadcast_to(np.asarray(state, dtype=np.float32), (self.objectives, len(state)))
        layers = self._acting[seed]
        for i, (w, b) in enumerate(layers):
            h = np.einsum("goi,gi->go", w, h) + b
            if i < len(layers) - 1:
                h = np.tanh(h)
        h = h - h.max(axis=1, keepdims=True)
        return h - np.log(np.exp(h).sum(axis=1, keepdims=True))

    def q_grid(self, states: np.ndarray) -> np.ndarray:
        """(seeds, behaviours, candidates): each behaviour's log-probabilities over the grid at states
        (seeds, inputs). Its argmax is the greedy choice; they are not values, and weigh nothing against another behaviour's."""
        return np.stack([self._log_probs(s, states[s]) for s in range(len(self.seeds))])

    def act(self, q_grid: np.ndarray, behaviour: int, reward: float, seed: int = 0, learning: bool = False) -> np.ndarray:
        """Greedy: the argmax; learning: a pair drawn from the behaviour's policy (remembered for `step`)."""
        if not learning:
            self._chosen[seed] = None
            return self.greedy(q_grid, behaviour)
        logp = q_grid[behaviour].astype(np.float64)
        cdf = np.cumsum(np.exp(logp))
        pair = min(int(np.searchsorted(cdf, self.rngs[seed].random() * cdf[-1], side="right")), len(cdf) - 1)
        self._chosen[seed] = (behaviour, pair, float(logp[pair]))
        return self.grid[pair]

    def explore(self, u_opt: np.ndarray, reward: float, seed: int = 0) -> np.ndarray:
        raise NotImplementedError("the actor-critic explores by sampling its policy (`act`)")

    def set_schedule(self, trial: int, trials: int, seed: int = 0) -> None:
        """Nothing changes with the trial: the step size is constant, as PPO's at SB3's defaults."""

    def step(self, states: np.ndarray, u_q: np.ndarray, rewards: np.ndarray, next_states: np.ndarray, terminal: np.ndarray, mask: np.ndarray, ended: np.ndarray | None = None) -> np.ndarray:
        """Add every learning seed's step to its running episode; an episode that ended joins its
        behaviour's rollout, and a rollout of `ac_rollout` steps or more is learnt from and emptied.
        Returns the log-probabilities at s' (seeds, behaviours, candidates), after any update."""
        terminal = np.asarray(terminal, dtype=bool)
        ended = terminal | (terminal if ended is None else np.asarray(ended, dtype=bool))
        for s in range(len(self.seeds)):
            chosen = self._chosen[s]
            if chosen is None or not mask[s].any():
                continue
            behaviour, pair, logp = chosen
            self._episode[s].append((states[s].copy(), pair, logp, np.asarray(rewards[s], dtype=np.float32).copy(), next_states[s].copy(),
                                     bool(terminal[s]), bool(ended[s])))
            if ended[s]:
                rollout = self._rollouts[s][behaviour]
                rollout.extend(self._episode[s])
                self._episode[s] = []
                self._chosen[s] = None
                if len(rollout) >= self.cfg.ac_rollout:
                    self.update(s, behaviour)
        return self.q_grid(next_states)

    # -- learning -------------------------------------------------------------------------------

    def targets(self, seed: int, behaviour: int, rows: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """(V-trace targets (steps, objectives), behaviour's GAE advantages (steps,)) of a rollout of
        `behaviour`'s, from the nets as they are: for head j, with rho = c = min(1, pi_j(a|s) / pi_k(a|s)),
        v_t = V_j(s_t) + sum_u gamma^(u-t) (prod lambda c) rho_u delta_u, which is GAE's return where j = k."""
        cfg, net = self.cfg, self.net
        with torch.no_grad():
            values = net.values(seed, rows["states"]).double()
            ahead = net.values(seed, rows["next_states"]).double() * (~rows["terminal"]).double()[:, None]
            actions = rows["actions"].view(-1, 1)
            ratios = torch.ones_like(values)
            for j in range(self.objectives):
                if j != behaviour:
                    ratios[:, j] = torch.exp(net.log_policy(seed, j, rows["states"]).gather(1, actions).squeeze(1).double() - rows["logp"].double())
        clipped = ratios.clamp(max=1.0).numpy()
        gammas = self._gammas[None, :]
        delta = clipped * (rows["rewards"].double().numpy() + gammas * ahead.numpy() - values.numpy())
        carry = gammas * cfg.ac_gae_lambda * clipped * (~rows["last"]).numpy()[:, None]
        diff = np.zeros_like(delta)
        following = np.zeros(self.objectives)
        for t in range(len(delta) - 1, -1, -1):
            following = delta[t] + carry[t] * following
            diff[t] = following
        targets = values.numpy() + diff
        return torch.from_numpy(targets.astype(np.float32)), torch.from_numpy(diff[:, behaviour].astype(np.float32))

    def update(self, seed: int, behaviour: int) -> None:
        """PPO's update of behaviour's actor on its rollout, and the critic's heads learning from it
        (those where `masks[behaviour]` is 1), then the rollout is emptied."""
        began = time.perf_counter()
        cfg, net = self.cfg, self.net
        steps = self._rollouts[seed][behaviour]
        rows = rollout_tensors(steps)
        targets, advantages = self.targets(seed, behaviour, rows)
        learns = torch.from_numpy(self.masks[behaviour].astype(np.float32))
        spread = targets.var(dim=0).clamp(min=1e-8) if net.shared else torch.ones(self.objectives)
        weights = learns / spread  # a shared trunk: every head in units of its targets' spread
        module, optimisers = net.modules[seed], net.optimisers[seed]
        actor, actor_opt = module[f"actor{behaviour}"], optimisers[f"actor{behaviour}"]
        critics = ["critic"] if net.shared else [f"critic{j}" for j in range(self.objectives) if learns[j] > 0]
        n, size = len(steps), cfg.ac_batch_size
        rng = self.update_rngs[seed]
        for _ in range(cfg.ac_epochs):
            order = torch.from_numpy(rng.permutation(n))
            for start in range(0, n, size):
                batch = order[start : start + size]
                states = rows["states"][batch]
                logp_all = torch.log_softmax(actor(states), dim=1)
                logp = logp_all.gather(1, rows["actions"][batch].view(-1, 1)).squeeze(1)
                adv = advantages[batch]
                if len(batch) > 1:
                    adv = (adv - adv.mean()) / (adv.std() + 1e-8)
                ratio = torch.exp(logp - rows["logp"][batch])
                policy_loss = -torch.min(ratio * adv, ratio.clamp(1 - cfg.ac_clip, 1 + cfg.ac_clip) * adv).mean()
                entropy = -(logp_all.exp() * logp_all).sum(dim=1).mean()
                actor_opt.zero_grad()
                (policy_loss - cfg.ac_entropy * entropy).backward()
                torch.nn.utils.clip_grad_norm_(actor.parameters(), cfg.ac_max_grad_norm)
                actor_opt.step()
                values = net.values(seed, states)
                value_loss = (((targets[batch] - values) ** 2).mean(dim=0) * weights).sum()
                for name in critics:
                    optimisers[name].zero_grad()
                (cfg.ac_value_coef * value_loss).backward()
                for name in critics:
                    torch.nn.utils.clip_grad_norm_(module[name].parameters(), cfg.ac_max_grad_norm)
                    optimisers[name].step()
        self._rollouts[seed][behaviour] = []
        self.updates[seed][behaviour] += 1
        self._acting[seed] = net.actor_arrays(seed)
        self.fit_seconds += time.perf_counter() - began

    def take_td_error(self, seed: int = 0) -> np.ndarray:
        """No TD errors are kept (live logs show NaN)."""
        return np.full(self.objectives, np.nan)

    # -- checkpoints ----------------------------------------------------------------------------

    def state_dict(self, seed: int = 0) -> dict:
        """One seed's nets, optimisers, unfinished rollouts and random streams (checkpoints fall between trials)."""
        rollouts = {}
        for k, steps in enumerate(self._rollouts[seed]):
            if steps:
                rollouts[str(k)] = rollout_tensors(steps)
        return {
            "net": self.net.parameters(seed),
            "optimisers": {name: opt.state_dict() for name, opt in self.net.optimisers[seed].items()},
            "rollouts": rollouts,
            "updates": list(self.updates[seed]),
            "rng": self.rngs[seed].bit_generator.state,
            "update_rng": self.update_rngs[seed].bit_generator.state,
        }

    def load_net(self, params: dict, seed: int = 0) -> None:
        self.net.load_parameters(params, seed)
        self._acting[seed] = self.net.actor_arrays(seed)

    def load_state_dict(self, state: dict, seed: int = 0) -> None:
        self.load_net(state["net"], seed)
        self.rngs[seed].bit_generator.state = state["rng"]
        if "optimisers" in state:
            for name, opt in self.net.optimisers[seed].items():
                opt.load_state_dict(state["optimisers"][name])
            self.update_rngs[seed].bit_generator.state = state["update_rng"]
            self.updates[seed] = list(state["updates"])
            self._rollouts[seed] = [[] for _ in range(self.objectives)]
            for key, r in state["rollouts"].items():
                self._rollouts[seed][int(key)] = [
                    (r["states"][i].numpy(), int(r["actions"][i]), float(r["logp"][i]), r["rewards"][i].numpy(), r["next_states"][i].numpy(),
                     bool(r["terminal"][i]), bool(r["last"][i]))
                    for i in range(len(r["states"]))
                ]
