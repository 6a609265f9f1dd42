# Engine idle (docs/environments.md): inline-4, 4-stroke at 750 rpm, whose 2nd order is the paper's
# 25 Hz at 0.1 mm (f2 = rpm / 30 Hz). A 4th-order harmonic and a slow speed drift make it
# realistic; their sizes are ASSUMED (plausible, not measured).
# Units: SI, except engine speeds, which are in rpm (rev/min), the engine's own unit.
duration: 1.0          # s     episode length
rpm: 750.0             # rpm   base engine speed (2nd order 25 Hz)
rpm_min: 750.0         # rpm   lowest base speed drawn per episode; = rpm: fixed speed
rpm_max: 750.0         # rpm   highest base speed drawn per episode; = rpm: fixed speed
rpm_end: 750.0         # rpm   base speed at t = duration; = rpm: no run-up
drift_rpm: 15.0        # rpm   slow speed drift amplitude (+/- 0.5 Hz of the 2nd order); assumed
drift_period: 4.0      # s     drift period, random phase per episode; assumed
order2_amplitude: 1.0e-4  # m  2nd-order displacement amplitude, 0.1 mm (paper)
order4_ratio: 0.2      # 1     4th-order amplitude / 2nd-order amplitude; assumed
order4_phase: 0.5      # rad   4th-order phase relative to twice the 2nd-order phase; assumed
road_rms: 0.0          # m     road (chassis) input RMS; none at idle on a standing vehicle
road_cutoff: 25.0      # Hz    road input band limit (unused when road_rms is 0)
