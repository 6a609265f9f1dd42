# ppo-suite-joint: the shipped ppo-suite's recipe (agents/policies/ppo-suite, seed 4): ppo-suite-ft.yml's
# (every suite scenario, the model's randomisation, from the idle policy) with the joint observer.
#   mount-env train --conf ppo-suite-joint --init-from agents/policies/ppo-idle --seeds 0-4 --workers 2 \
#       --eval-episodes 10 --out runs/ppo-suite-joint
# The network and normalisation are ppo-idle's (64 x 64, normalised observations and rewards);
# a lower learning rate, so that what it learnt at idle is refined rather than overwritten.
# observer="joint": the mount's parameter estimates as 5 more rows; their weights start at zero
# (agents/rl/warm_start.py), so the policy begins as ppo-idle's.
mount_env/HydroMount-v0:
  n_envs: 64
  n_timesteps: !!float 2e6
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
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  env_kwargs:
    scenario: idle,idle-random,idle-load,runup,road
    preroll_command: 0.5
    observer: joint
    randomize: ranges
    randomize_ranges: {k_p: 0.2, c_1: 0.2, k_1: 0.2, c_2: 0.2, k_2: 0.2}
    randomize_nonlinear: 2.0
    randomize_actuator: 0.15
