# SAC hyperparameters, RL-Zoo style (continuous-action ids only).
mount_env/HydroMount-v0:
  # The shipped policy (agents/policies/sac-idle) is this entry, trained by
  # mount-env train --algo sac --env mount_env/HydroMount-v0 --timesteps 1200000 --scenario idle --seed 0 --out agents/policies/sac-idle
  n_envs: 16
  n_timesteps: !!float 1.2e6
  policy: 'MlpPolicy'
  learning_rate: !!float 3e-4
  buffer_size: 300000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.98
  tau: 0.02
  train_freq: 1
  gradient_steps: 1
  normalize: "{'norm_obs': True, 'norm_reward': False}"
  policy_kwargs: "dict(net_arch=[64, 64])"
  env_kwargs:  # as for PPO: episodes start with the valve held at 0.5
    preroll_command: 0.5
mount_env/HydroMountCycle-v0:
  n_envs: 16
  n_timesteps: !!float 1e5
  policy: 'MlpPolicy'
  learning_rate: !!float 3e-4
  buffer_size: 100000
  batch_size: 256
  learning_starts: 1000
  gamma: 0.9
  normalize: "{'norm_obs': True, 'norm_reward': False}"
  policy_kwargs: "dict(net_arch=[64, 64])"
