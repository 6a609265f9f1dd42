# A trained valve controller (mount-env train).
algo: ppo
env_id: mount_env/HydroMount-v0
scenario: idle
timesteps: 14000000
n_envs: 64
seed: 0
hyperparams:
  n_envs: 64
  n_timesteps: 14000000.0
  policy: MlpPolicy
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  clip_range: 0.2
  ent_coef: 0.0
  normalize:
    norm_obs: true
    norm_reward: true
  policy_kwargs:
    net_arch:
    - 64
    - 64
    log_std_init: -1.0
  env_kwargs:
    preroll_command: 0.5
env_kwargs:
  preroll_command: 0.5
observation_shape:
- 13
action: Box(-1.0, 1.0, (1,), float32)
command: mount-env train --algo ppo --env mount_env/HydroMount-v0 --scenario idle
  --seed 0 --out agents/policies/ppo-idle
selected_at_step: 11200000
eval_episodes: 4
eval_reward: -14.474884212440507
