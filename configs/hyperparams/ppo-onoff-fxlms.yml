# ppo-onoff-fxlms: a residual policy on the on/off valve over FxLMS (agents/rl/residual.py):
# FxLMS's command plus 0.5 x the policy's action, played through the sigma-delta modulator
# (agents/modulator.py), as the classical `fxlms-onoff` plays FxLMS's own command.
#   mount-env train --conf ppo-onoff-fxlms --env mount_env/HydroMountOnOff-v0 --seeds 0-4 --workers 2 \
#       --eval-episodes 10 --out runs/ppo-onoff-fxlms
# Trained as ppo-residual.yml is (the suite's scenarios, the model's randomisation; the held-out
# family never; the small exploration noise of log_std_init -2), with one change: no valve-
# activity penalty (reward_lambda 0). The modulator switches the valve about 600 times a second;
# at the default weight 0.1 each switch costs 0.1, about 15 times the vibration term at 24 dB,
# so the reward would teach the policy to stop the modulator switching, which is to stop
# controlling. The benchmark scores dB only; docs/control.md reports the switching rate.
# For mount-env train only: RL Zoo does not know the key 'residual'.
mount_env/HydroMountOnOff-v0:
  n_envs: 64
  n_timesteps: !!float 1e6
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
  policy_kwargs: "dict(net_arch=[64, 64], log_std_init=-2.0)"
  residual: {base: fxlms, scale: 0.5}
  env_kwargs:
    scenario: idle,idle-random,idle-load,runup,road
    reward_lambda: 0.0
    randomize: ranges
    randomize_ranges: {k_p: 0.2, c_1: 0.2, k_1: 0.2, c_2: 0.2, k_2: 0.2}
    randomize_nonlinear: 2.0
    randomize_actuator: 0.15
