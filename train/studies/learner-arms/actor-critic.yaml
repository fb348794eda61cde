# Issue 42's last arm: the vector actor-critic (train/actor-critic.yaml: a policy per behaviour, a value
# head per objective learning from every behaviour's steps, PPO's update), on the paper world, design
# seeds 100-104, 4,000 trials (about 600,000 environment steps for all three behaviours: three PPOs at 200k).
#   pmrobot sweep train/studies/learner-arms/actor-critic.yaml --out runs/arms-actor-critic
name: arms-actor-critic
worlds: [../../../worlds/paper.yaml]
configs: [../../actor-critic.yaml]
seeds: 100-104
trials: 4000
