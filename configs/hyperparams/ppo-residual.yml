# ppo-residual: a residual policy over FxLMS (agents/rl/residual.py): the valve gets FxLMS's
# command plus 0.5 x the policy's action, and the policy sees FxLMS's action as one more row.
#   mount-env train --conf ppo-residual --seeds 0-4 --workers 2 --eval-episodes 10 --out runs/ppo-residual
# Trained as ppo-suite.yml is (every suite scenario, the model's randomisation; the held-out
# family never), from scratch: SB3 starts the action mean near 0, so the first rollouts play
# FxLMS with exploration noise. That noise is small (log_std_init -2: a spread of 0.135, 0.03
# in the valve command): with -1 (0.37, as the plain policies start) the rollouts' reward was
# twice FxLMS's own, the policy's mean drifted and its evaluations fell steadily below FxLMS's
# from the first 100,000 steps on (seeds 0 and 1, the notes of issue 11). This file is for
# mount-env train only: RL Zoo does not know the key 'residual'.
mount_env/HydroMount-v0:
  n_envs: 64
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: lin_1e-4
  clip_range: 0.2
  ent_coef: 0.0
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-2.0)"
  residual: {base: fxlms, scale: 0.5}
  env_kwargs:
    scenario: idle,idle-random,idle-load,runup,road
    preroll_command: 0.5
    randomize: ranges
    randomize_ranges: {k_p: 0.2, c_1: 0.2, k_1: 0.2, c_2: 0.2, k_2: 0.2}
    randomize_nonlinear: 2.0
    randomize_actuator: 0.15
