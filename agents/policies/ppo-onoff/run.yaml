# A trained valve controller (mount-env train).
algo: ppo
env_id: mount_env/HydroMountOnOff-v0
scenario: idle,idle-random,idle-load,runup,road
timesteps: 1000000
frame_stack: 1
residual:
  base: fxlms
  scale: 0.5
n_envs: 64
seed: 0
hyperparams:
  n_envs: 64
  n_timesteps: 1000000.0
  policy: MlpPolicy
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: lin_1e-4
  clip_range: 0.2
  ent_coef: 0.0
  normalize:
    norm_obs: true
    norm_reward: true
  policy_kwargs:
    net_arch:
    - 64
    - 64
    log_std_init: -2.0
  residual:
    base: fxlms
    scale: 0.5
  env_kwargs:
    scenario: idle,idle-random,idle-load,runup,road
    reward_lambda: 0.0
    randomize: ranges
    randomize_ranges:
      k_p: 0.2
      c_1: 0.2
      k_1: 0.2
      c_2: 0.2
      k_2: 0.2
    randomize_nonlinear: 2.0
    randomize_actuator: 0.15
env_kwargs:
  reward_lambda: 0.0
  randomize: ranges
  randomize_ranges:
    k_p: 0.2
    c_1: 0.2
    k_1: 0.2
    c_2: 0.2
    k_2: 0.2
  randomize_nonlinear: 2.0
  randomize_actuator: 0.15
observation_shape:
- 14
action: Box(-1.0, 1.0, (1,), float32)
command: mount-env train --conf ppo-onoff-fxlms
  --env mount_env/HydroMountOnOff-v0 --seeds 0-4 --workers 2 --eval-episodes 10 --out
  runs/ppo-onoff-fxlms
selected_at_step: 1007616
eval_episodes: 10
eval_reward: -317.5244772488798
