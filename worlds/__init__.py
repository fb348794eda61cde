"""The shipped worlds (YAML files), installed as the package data `pmrobot.worlds`: `pmrobot worlds`
lists them, and `pmrobot train paper` or `WorldEnv(world="paper")` finds one by name from any folder."""
