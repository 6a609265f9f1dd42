# PPO hyperparameters, RL-Zoo style: top-level keys are env ids. Used by `mount-env train`
# and by `python -m rl_zoo3.train --algo ppo --env mount_env/HydroMount-v0 --gym-packages mount_env`.
mount_env/HydroMount-v0:
  # The shipped policy (agents/policies/ppo-idle) is this entry, trained by
  # mount-env train --algo ppo --env mount_env/HydroMount-v0 --scenario idle --seed 0 --out agents/policies/ppo-idle
  n_envs: 64
  n_timesteps: !!float 1.4e7
  policy: 'MlpPolicy'
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  clip_range: 0.2
  ent_coef: 0.0
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-1.0)"
  # Episodes start with the valve held at 0.5 (the mean of the command that cancels the
  # 2nd and 4th orders), so the policy is not taught to avoid the one-off static-load step
  # of leaving the rest position (see preroll_command in the env's docs).
  env_kwargs:
    preroll_command: 0.5
mount_env/HydroMountOnOff-v0:
  n_envs: 64
  n_timesteps: !!float 3e6
  policy: 'MlpPolicy'
  n_steps: 64
  batch_size: 1024
  n_epochs: 5
  gamma: 0.98
  learning_rate: !!float 3e-4
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  policy_kwargs: "dict(net_arch=[64, 64])"
mount_env/HydroMountCycle-v0:
  n_envs: 64
  n_timesteps: !!float 2e5
  policy: 'MlpPolicy'
  n_steps: 16
  batch_size: 256
  n_epochs: 5
  gamma: 0.9
  learning_rate: !!float 3e-4
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  policy_kwargs: "dict(net_arch=[64, 64])"
