"""Figures: a run's trajectories, torques and learning curves, a sweep's curves and thresholds (`plots`); animations of the learned behaviours (`animation`)."""
