# ppo-onoff-joint: ppo-onoff.yml with the joint observer (the ablation: do online parameter
# estimates in the observation help on plants the policy was not trained on?).
#   mount-env train --conf ppo-onoff-joint --env mount_env/HydroMountOnOff-v0 --seeds 0-2 --workers 2 --plant family:8 --eval-seeds 1 --out runs/ppo-onoff-joint
# Production valves are on/off solenoids: the action is the valve's state each control step.
# Trained as ppo-suite is (the suite's scenarios, the model's randomisation; docs/control.md).
mount_env/HydroMountOnOff-v0:
  n_envs: 64
  n_timesteps: !!float 2.5e6
  policy: 'MlpPolicy'
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  learning_rate: lin_3e-4
  ent_coef: 0.0
  normalize: "{'norm_obs': True, 'norm_reward': True}"
  policy_kwargs: "dict(net_arch=[128, 128])"
  env_kwargs:
    scenario: idle,idle-random,idle-load,runup,road
    randomize: ranges
    randomize_ranges: {k_p: 0.2, c_1: 0.2, k_1: 0.2, c_2: 0.2, k_2: 0.2}
    randomize_nonlinear: 2.0
    randomize_actuator: 0.15
    observer: joint
