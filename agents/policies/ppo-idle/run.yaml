# A trained valve controller (mount-env train).
algo: ppo
env_id: mount_env/HydroMount-v0
scenario: idle
timesteps: 3000000
n_envs: 64
seed: 0
observation_shape:
- 11
action: Box(-1.0, 1.0, (1,), float32)
command: mount-env train --algo ppo --env mount_env/HydroMount-v0 --timesteps 3000000
  --scenario idle --seed 0 --out agents/policies/ppo-idle
