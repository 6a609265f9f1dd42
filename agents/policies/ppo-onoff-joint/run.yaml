# A trained valve controller (mount-env train).
algo: ppo
env_id: mount_env/HydroMountOnOff-v0
scenario: idle,idle-random,idle-load,runup,road
timesteps: 2500000
frame_stack: 1
n_envs: 64
seed: 0
hyperparams:
  n_envs: 64
  n_timesteps: 2500000.0
  policy: MlpPolicy
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  ent_coef: 0.0
  normalize:
    norm_obs: true
    norm_reward: true
  policy_kwargs:
    net_arch:
    - 128
    - 128
  env_kwargs:
    scenario: idle,idle-random,idle-load,runup,road
    randomize: ranges
    randomize_ranges:
      k_p: 0.2
      c_1: 0.2
      k_1: 0.2
      c_2: 0.2
      k_2: 0.2
    randomize_nonlinear: 2.0
    randomize_actuator: 0.15
    observer: joint
env_kwargs:
  randomize: ranges
  randomize_ranges:
    k_p: 0.2
    c_1: 0.2
    k_1: 0.2
    c_2: 0.2
    k_2: 0.2
  randomize_nonlinear: 2.0
  randomize_actuator: 0.15
  observer: joint
observation_shape:
- 18
action: Discrete(2)
command: mount-env train --conf ppo-onoff-joint --env mount_env/HydroMountOnOff-v0
  --seeds 0-2 --workers 2 --plant family:8 --eval-seeds 1 --eval-episodes 10 --out
  /work/runs/ppo-onoff-joint
selected_at_step: 2501120
eval_episodes: 10
eval_reward: -260.9613351498584
