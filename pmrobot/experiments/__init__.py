"""What the commands run on trained runs, in one sub-room per concern (each imports only those below it):

- `campaigns/`: sweep files, sweeps on a pool or Ray, their reports and statistics across runs;
- `fronts/`: Pareto fronts and hypervolumes, peers, MORL-Baselines' Envelope as one;
- `evaluation/`: greedy rollouts of a run, the best policy that needs no learning (`baselines`), the
  claims that learning beats it (`claims`), held-out tasks (`tasks`), the interval every read-out quotes;
- `optimum/`: the reference optimum (`solve`) and every behaviour's gap to it (`gaps`);
- `media/`: figures of a run and of sweeps (`plots`), animations (`animation`);
- `bench`: step rates and the time of a run, as ratios measured in one run.
"""
