"""What the commands run on trained runs: greedy evaluation and the paper's orderings (`evaluation`),
the best policy that needs no learning and what learning adds over it (`baselines`, `claims`),
figures (`plots`), statistics across runs (`runstats`), sweeps (`sweepfile`, `sweep`) and their
reports (`report`), Pareto fronts (`front`, `pareto`, `pareto_view`, `peers`), MORL-Baselines'
Envelope as a peer (`envelope`), animations (`animation`) and benchmarks (`bench`)."""
