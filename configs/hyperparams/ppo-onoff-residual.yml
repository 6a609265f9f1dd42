# ppo-onoff-residual: a residual policy on the on/off valve (agents/rl/residual.py): phase
# switching's pulse, its duty and its offset each corrected by up to 0.2 (of a period) by the
# policy's two numbers.
#   mount-env train --conf ppo-onoff-residual --env mount_env/HydroMountOnOff-v0 --seeds 0-4 --workers 2 \
#       --eval-episodes 10 --out runs/ppo-onoff-residual
# log_std_init -2 (a spread of 0.135, 0.027 of a period in duty and offset: the pulse's edges
# jitter by about a control step at idle): the first rollouts play phase switching with a
# little noise. Trained as ppo-onoff is (the suite's scenarios, the model's randomisation; the
# held-out family never). For mount-env train only: RL Zoo does not know the key 'residual'.
mount_env/HydroMountOnOff-v0:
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
  residual: {base: phase, scale: 0.2}
  env_kwargs:
    scenario: idle,idle-random,idle-load,runup,road
    randomize: ranges
    randomize_ranges: {k_p: 0.2, c_1: 0.2, k_1: 0.2, c_2: 0.2, k_2: 0.2}
    randomize_nonlinear: 2.0
    randomize_actuator: 0.15
