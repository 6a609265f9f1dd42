# Engine run-up (docs/environments.md): the base speed rises linearly 600 -> 6000 rpm over the
# episode, so the 2nd order sweeps 20 -> 200 Hz (the engine band) at 0.1 mm, below the 0.3 mm
# engine-vibration bound. 4th order as at idle (ASSUMED); no drift, the sweep dominates.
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
