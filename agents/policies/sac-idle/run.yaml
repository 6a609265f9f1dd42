# A trained valve controller (mount-env train).
algo: sac
env_id: mount_env/HydroMount-v0
scenario: idle
timesteps: 1200000
n_envs: 16
seed: 0
hyperparams:
  n_envs: 16
  n_timesteps: 500000.0
  policy: MlpPolicy
  learning_rate: 0.0003
  buffer_size: 300000
  batch_size: 256
  learning_starts: 5000
  gamma: 0.98
  tau: 0.02
  train_freq: 1
  gradient_steps: 1
  normalize:
    norm_obs: true
    norm_reward: false
  policy_kwargs:
    net_arch:
    - 64
    - 64
  env_kwargs:
    preroll_command: 0.5
env_kwargs:
  preroll_command: 0.5
observation_shape:
- 13
action: Box(-1.0, 1.0, (1,), float32)
command: mount-env train --algo sac --env mount_env/HydroMount-v0 --timesteps 1200000
  --scenario idle --seed 0 --out agents/policies/sac-idle
selected_at_step: 1140000
eval_episodes: 4
eval_reward: -22.067430443350517
