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
score: rms             # -     scored on the RMS of the dynamic transmitted force (the engine is all it carries)
score_from: 0.5        # s     scored from 0.5 s to the end; before it controllers converge
load_gain: 0.0         # 1     engine-order amplitude rise when an accessory load engages; no load event
load_rise: 0.1         # s     rise time of that amplitude (unused without a load event)
load_dip_rpm: 0.0      # rpm   idle-speed dip when the load engages; none
load_dip_time: 0.1     # s     time to the deepest point of the dip (unused without a load event)
load_time_min: 0.0     # s     earliest engaging time (unused without a load event)
load_time_max: 0.0     # s     latest engaging time (unused without a load event)
