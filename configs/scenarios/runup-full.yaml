# Full engine run-up, the actuator's out-of-band limit (docs/environments.md, docs/control.md): the
# base speed rises linearly 600 -> 6000 rpm over 1 s, so the 2nd order sweeps 20 -> 200 Hz (the
# engine band) at 0.1 mm, below the 0.3 mm engine-vibration bound. Above about 50 Hz the pneumatic
# valve has no authority, so no controller gains on its scored half (110 -> 200 Hz): it is shipped
# to show that limit and is NOT in the default suite (mount_env.scenarios.DEFAULT_SUITE).
# 4th order as at idle (ASSUMED); no drift, the sweep dominates.
# Units: SI, except engine speeds, which are in rpm (rev/min), the engine's own unit.
duration: 1.0          # s     episode length
rpm: 600.0             # rpm   base speed at t = 0 (2nd order 20 Hz)
rpm_min: 600.0         # rpm   = rpm: fixed start speed (required for a run-up)
rpm_max: 600.0         # rpm   = rpm: fixed start speed (required for a run-up)
rpm_end: 6000.0        # rpm   base speed at t = duration (2nd order 200 Hz), reached linearly
drift_rpm: 0.0         # rpm   no speed drift during the run-up
drift_period: 4.0      # s     drift period (unused when drift_rpm is 0)
order2_amplitude: 1.0e-4  # m  2nd-order displacement amplitude, 0.1 mm
order4_ratio: 0.2      # 1     4th-order amplitude / 2nd-order amplitude; assumed
order4_phase: 0.5      # rad   4th-order phase relative to twice the 2nd-order phase; assumed
road_rms: 0.0          # m     road (chassis) input RMS; none
road_cutoff: 25.0      # Hz    road input band limit (unused when road_rms is 0)
score: orders          # -     scored on the 2nd and 4th engine orders, followed along the sweep
score_from: 0.5        # s     scored over the second half (110 -> 200 Hz)
load_gain: 0.0         # 1     engine-order amplitude rise when an accessory load engages; no load event
load_rise: 0.1         # s     rise time of that amplitude (unused without a load event)
load_dip_rpm: 0.0      # rpm   idle-speed dip when the load engages; none
load_dip_time: 0.1     # s     time to the deepest point of the dip (unused without a load event)
load_time_min: 0.0     # s     earliest engaging time (unused without a load event)
load_time_max: 0.0     # s     latest engaging time (unused without a load event)
