"""The robot's dynamics: the paper's state-space model with an exact zero-order hold (`reference`),
the robot in pymunk (`simulation`, behind the fence of `chipmunk`, the only module that touches
pymunk's private handles), the cross-check of the two (`crosscheck`), and the wheel-torque grids
an agent searches (`torques`). Nothing is imported here, so that `torques` stays pymunk-free."""
