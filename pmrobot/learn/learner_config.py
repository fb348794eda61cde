"""`LearnerConfig`: the learner's settings (the `learner:` section of a training config). Plain data,
no torch and nothing of the environment: configs and sweeps read it without loading either."""

from __future__ import annotations

from dataclasses import dataclass

LEARNER_KINDS = ("online", "fitted", "actor_critic")
AC_CRITICS = ("per_objective", "shared")
"""the actor-critic's critic forms (`LearnerConfig.ac_critic`)"""
FIT_LOSSES = ("mse", "huber")
FIT_NETS = ("pair_input", "heads")
"""the fitted learner's net forms (`LearnerConfig.fit_net`)"""
FIT_TARGETS = ("store", "drawn", "pool")
"""which transitions a refit iteration computes targets for (`FittedLearner.refit`)"""
SAFE_BACKUPS = ("sum", "maximin")
"""the safe objective's Bellman backups (`pmrobot.learn.backups`)"""


@dataclass(frozen=True)
class LearnerConfig:
    gamma: float = 0.7
    """discount per control step"""
    gamma_energy: float = 0.0
    """the energy component's own discount; 0: gamma"""
    gamma_hasty: float = 0.0
    """the hasty component's own discount; 0: gamma"""
    gamma_safe: float = 0.0
    """the safe component's own discount; 0: gamma"""

    def gammas(self) -> tuple[float, float, float]:
        """Discount per objective, in OBJECTIVES order."""
        return tuple(g or self.gamma for g in (self.gamma_energy, self.gamma_hasty, self.gamma_safe))
    lr: float = 0.001
    """SGD step size on 0.5 * TD error^2"""
    lr_final_factor: float = 1.0
    """the step size falls linearly over the trials to this fraction of `lr` (1: constant), so that
    the greedy behaviours settle instead of flipping between late snapshots"""
    grid_size: int = 5
    """the max over U_q searches a grid_size x grid_size grid of (u_qr, u_ql)"""
    hidden: int = 50
    """hidden sigmoid units per objective (paper: 50)"""
    init_scale: float = 0.5
    """initial weights uniform in [-init_scale, init_scale]"""
    sigma_max_factor: float = 2.0
    """sigma_max = sigma_max_factor x the torque bound (the paper's sigma is unitless)"""
    cross_criticism: bool = True
    """every component learns at every step; false: component k learns only in behaviour k's trials"""
    replay: int = 0
    """experience replay: after each step's own update, one more SGD step on the mean TD error of
    this many transitions drawn uniformly from the last `replay_capacity` (0: none, the paper's
    learner learns from each transition once, as it happens)"""
    replay_capacity: int = 50_000
    """transitions the replay memory keeps per seed (the oldest go first)"""
    target_tau: float = 0.0
    """a target network: the bootstrap max_a Q_k(s', a) comes from a copy of the nets that follows
    them by Polyak averaging, target <- (1 - tau) target + tau net after every update (0: none, the
    paper's learner bootstraps from the nets themselves)"""
    n_step: int = 1
    """n-step returns: each (s, a) moves towards the next n rewards, discounted, plus gamma^n
    max_a Q_k at the state n steps on (fewer at an episode's end, where the last ones are updated
    together); 1: the paper's one-step target. Every component still learns from every behaviour's
    steps, so for another behaviour's objective the n rewards are those of the behaviour that drove.
    The fitted learner counts in stored transitions (holds of `action_hold` steps): each is stored
    with the next n holds' discounted rewards and bootstraps n holds on (the sum backup only)"""
    kind: str = "online"
    """which learner: `online`, the paper's (one SGD step per control step on the sigmoid nets, as
    the keys above say), or `fitted`, batch fitted vector Q-iteration (the `fit_*` keys below): every
    transition is stored and, every `fit_every` trials, a tanh network over (state, action) with one
    output per objective is refitted on the whole store towards targets from its frozen self; or
    `actor_critic`, a policy per behaviour and a critic with a head per objective that learns from
    every behaviour's data (the `ac_*` keys, `pmrobot.learn.actor_critic`)"""
    fit_every: int = 30
    """fitted: refit after every this many trials (before the next one starts)"""
    fit_iterations: int = 2
    """fitted: Q-iterations per refit, each against a frozen copy of the net (the target changes
    only here, at refits)"""
    fit_batches: int = 250
    """fitted: minibatch steps of the optimiser per iteration"""
    fit_batch_size: int = 256
    """fitted: transitions per minibatch, drawn uniformly from the store"""
    fit_lr: float = 0.001
    """fitted: the Adam step size"""
    fit_lr_final_factor: float = 1.0
    """fitted: the step size falls linearly over the trials to this fraction of fit_lr (1: constant)"""
    fit_targets: str = "store"
    """fitted: `store`, every iteration computes the targets of the whole store and standardises on
    them (its cost grows with the store); or `drawn`, only of the transitions its minibatches draw
    (at most fit_batches x fit_batch_size, whatever the store holds), standardised on those: the
    same target for the same frozen net, at a cost that stops growing once the store is larger
    than the draws; or `pool`, each iteration draws `fit_target_pool` distinct transitions from the
    store (all of them while it holds fewer), computes their targets, and its minibatches draw from
    them: a cost bounded by the pool, each iteration fitted on fewer distinct transitions"""
    fit_target_pool: int = 16_384
    """fitted, fit_targets pool: the transitions whose targets an iteration computes"""
    fit_loss: str = "mse"
    """fitted: `mse`, or `huber` (quadratic within one normalised unit of the target, linear beyond)"""
    fit_net: str = "pair_input"
    """fitted: the net's form. `pair_input`: the state and a torque pair in, one value per objective
    out, so scoring the grid is one row per pair (Riedmiller's NFQ form); `heads`: the state in, one
    value per objective and grid pair out (DQN's form, Mnih et al. 2015), the grid scored in one
    row. With heads a random trial draws grid pairs (uniform over the grid at every choice, or as
    `random_segment` says): a head scores only the pairs of the grid"""
    fit_hidden: int = 64
    """fitted: tanh units per hidden layer, shared by the objectives' outputs"""
    fit_layers: int = 2
    """fitted: hidden layers"""
    fit_shared: bool = True
    """fitted: the objectives' outputs share the hidden layers; false: one network per objective
    (as the paper's vector Q-net), each of fit_layers x fit_hidden, evaluated together"""
    fit_normalise_targets: bool = True
    """fitted: each objective's outputs are fitted to its targets standardised (mean and spread of
    that objective's targets at each iteration; the last layer is rescaled so that the net's values
    do not jump), so that every objective weighs alike in the loss whatever its reward's scale"""
    action_hold: int = 3
    """fitted: the Q-net's torque pair is chosen every this many control steps and held between
    (a transition spans the hold: its rewards summed with their discounts); 1: chosen every step"""
    epsilon_start: float = 0.2
    """fitted: in a behaviour's (not random) trials, the chance of a uniformly random grid torque pair
    at each choice instead of the greedy one, falling linearly over the trials to epsilon_end"""
    epsilon_end: float = 0.02
    epsilon_fraction: float = 1.0
    """fitted: epsilon reaches epsilon_end after this share of the trials and stays there (1: it falls
    over the whole run; DQN's schedule is 1.0 to 0.05 over the first 0.1, SB3's default)"""
    random_trials: bool = True
    """every other trial of each behaviour is a random-action trial (the paper's schedule: E, H, S,
    E*, H*, S*, ...); false: every trial is a behaviour's own, exploring by epsilon alone (as DQN)"""
    random_segment: float = 0.0
    """fitted: the random trials' exploration. 0: a fresh torque pair uniform over the box at every
    choice (the paper's random trials; it averages out, so no route of a sustained offset is ever
    seen). N > 0: a grid pair drawn uniformly and kept for a geometric number of choices of mean N
    (each choice spans `action_hold` steps), then another (temporally extended exploration, as in
    Dabney et al.'s ez-greedy, 2021), restarting with each trial"""
    store_capacity: int = 500_000
    """fitted: transitions the store keeps per seed (the oldest go first); it grows as filled"""
    ac_hidden: int = 64
    """actor_critic: tanh units per hidden layer of every actor and critic (SB3's MlpPolicy: 64)"""
    ac_layers: int = 2
    """actor_critic: hidden layers"""
    ac_critic: str = "per_objective"
    """actor_critic: `per_objective`, one value network per objective (as SB3's PPO keeps its value net
    apart from its policy); `shared`, one trunk with a value head per objective, each head's loss in
    units of its targets' spread"""
    ac_lr: float = 0.0003
    """actor_critic: Adam's step size for every network (PPO's default)"""
    ac_rollout: int = 2048
    """actor_critic: a behaviour learns once its finished episodes hold at least this many steps (PPO: 2048)"""
    ac_epochs: int = 10
    """actor_critic: passes over a rollout per update"""
    ac_batch_size: int = 256
    """actor_critic: steps per minibatch"""
    ac_clip: float = 0.2
    """actor_critic: PPO's clip on the likelihood ratio"""
    ac_gae_lambda: float = 0.95
    """actor_critic: GAE's lambda, and V-trace's for the heads learning from another behaviour's data"""
    ac_entropy: float = 0.0
    """actor_critic: the entropy bonus's weight"""
    ac_value_coef: float = 0.5
    """actor_critic: the value loss's weight"""
    ac_max_grad_norm: float = 0.5
    """actor_critic: each network's gradient is clipped to this norm"""
    safe_backup: str = "sum"
    """the safe objective's Bellman backup (`pmrobot.learn.backups`): `sum`, the return of its
    rewards (as every objective's); or `maximin`, the discounted safety Bellman equation on the
    step's safety margin (the capped distance from danger), whose value is the least margin still
    to come. Both learners take it (the online one with n_step 1 and no replay)"""
    safe_margin_cap_m: float = 3.0
    """maximin: the margin is the distance from danger up to this [m]; beyond it every route is as safe"""
    safe_inside_depth: float = 0.0
    """maximin: inside danger the margin is minus this times the depth (how far inside, `info`'s
    `danger_depth`). 0: every point inside is as unsafe as the edge, so routes that must all cross
    danger are not ranked; 1: a signed distance, so a shallower crossing is the safer one"""
    safe_contact_margin: float = -1.0
    """maximin: the margin of a step whose contact with an obstacle or wall begins"""
    safe_timeout_margin: float = -1.0
    """maximin: a run cut off by the time limit ends there with this margin (its last transition is
    terminal for the safe objective), so that a route that never arrives is never the safest"""
    trial_streams: bool = False
    """fitted: each trial draws its exploration from a random stream of its own, generator (seed,
    TRIAL_STREAM, trial), instead of one stream through the run, and every episode starts from a
    new physics space: a trial then depends only on the net and its index, so that the trials
    between two refits can run side by side on several robots (`pmrobot train --envs K`) with the
    same results however many there are"""
    constant_trials: bool = False
    """before the first trial of a new run, drive every constant grid torque pair once on each
    behaviour's controller (the policies that need no learning, as `pmrobot evaluate` drives them)
    and learn from those episodes as from any trial: the store then holds the constants' routes,
    the best one's among them, from the start (demonstrations, as in DQfD)"""
