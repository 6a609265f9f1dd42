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
