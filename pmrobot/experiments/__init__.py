"""What the commands run on trained runs: greedy evaluation and the paper's orderings (`evaluation`),
figures (`plots`), statistics across runs (`runstats`), sweeps (`sweepfile`, `sweep`) and their
reports (`report`), Pareto fronts (`pareto`, `front`), MORL-Baselines' Envelope as a peer
(`envelope`), animations (`animation`) and benchmarks (`bench`)."""
