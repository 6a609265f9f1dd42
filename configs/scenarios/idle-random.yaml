# Engine idle at a random speed (docs/environments.md): as idle.yaml, but the base speed is drawn
# uniformly in [600, 900] rpm at each episode, so the 2nd order lies anywhere in 20-30 Hz.
# 4th-order and drift sizes are ASSUMED (plausible, not measured).
# Units: SI, except engine speeds, which are in rpm (rev/min), the engine's own unit.
duration: 1.0          # s     episode length
rpm: 750.0             # rpm   nominal base engine speed (middle of the range)
rpm_min: 600.0         # rpm   lowest base speed drawn per episode (2nd order 20 Hz)
rpm_max: 900.0         # rpm   highest base speed drawn per episode (2nd order 30 Hz)
rpm_end: 750.0         # rpm   = rpm: no run-up (required with a drawn speed)
drift_rpm: 15.0        # rpm   slow speed drift amplitude about the drawn speed; assumed
drift_period: 4.0      # s     drift period, random phase per episode; assumed
order2_amplitude: 1.0e-4  # m  2nd-order displacement amplitude, 0.1 mm (paper)
order4_ratio: 0.2      # 1     4th-order amplitude / 2nd-order amplitude; assumed
order4_phase: 0.5      # rad   4th-order phase relative to twice the 2nd-order phase; assumed
road_rms: 0.0          # m     road (chassis) input RMS; none
road_cutoff: 25.0      # Hz    road input band limit (unused when road_rms is 0)
score: rms             # -     scored on the RMS of the dynamic transmitted force (the engine is all it carries)
score_from: 0.5        # s     scored from 0.5 s to the end; before it controllers converge
load_gain: 0.0         # 1     engine-order amplitude rise when an accessory load engages; no load event
load_rise: 0.1         # s     rise time of that amplitude (unused without a load event)
load_dip_rpm: 0.0      # rpm   idle-speed dip when the load engages; none
load_dip_time: 0.1     # s     time to the deepest point of the dip (unused without a load event)
load_time_min: 0.0     # s     earliest engaging time (unused without a load event)
load_time_max: 0.0     # s     latest engaging time (unused without a load event)
