# ppo-suite: the continuous-valve suite recipe from scratch, RL-Zoo style (its study:
# agents/policies/ppo-suite/study-scratch.md; the shipped ppo-suite is ppo-suite-joint.yml's).
#   mount-env train --conf ppo-suite --seeds 0-4 --workers 2 --out runs/ppo-suite
# Trained on the identified model only, with its randomisation (docs/control.md, "Training
# across the suite"): every episode draws one of the benchmark suite's scenarios, the mount's
# five unknown parameters uniformly within +-20 %, the nonlinear aspects' strengths
# log-uniformly within [1/2, 2] x the 'true' plant's, the actuator unit's p_vac, V_a, C and
# tau_v uniformly within +-15 %. The held-out family (benchmark --plant family:8) is never
# trained on.
mount_env/HydroMount-v0:
  n_envs: 64
  n_timesteps: !!float 6e6
  policy: 'MlpPolicy'
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  clip_range: 0.2
  ent_coef: 0.0
  frame_stack: 1
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  policy_kwargs: "dict(net_arch=[128, 128], log_std_init=-1.0)"
  env_kwargs:
    scenario: idle,idle-random,idle-load,runup,road
    preroll_command: 0.5
    randomize: ranges
    randomize_ranges: {k_p: 0.2, c_1: 0.2, k_1: 0.2, c_2: 0.2, k_2: 0.2}
    randomize_nonlinear: 2.0
    randomize_actuator: 0.15
