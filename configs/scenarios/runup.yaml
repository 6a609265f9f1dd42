# Slow in-gear run-up inside the band (docs/environments.md): the base speed rises linearly
# 600 -> 1200 rpm over the 3 s episode, so the 2nd order sweeps 20 -> 40 Hz, where the pneumatic
# actuator has authority (docs/control.md, "Where a pneumatic mount has authority").
# Why 1200 and not the issue's 1500 rpm (50 Hz): on the identified model the valve out-forces the
# passive 2nd order up to about 55 Hz, but on the held-out plants (mount_env.family) only up to
# about 35 Hz (1050 rpm; at 50 Hz it makes half the passive force), and to 1500 rpm the oracle's
# headroom on them fell to 8.9-16.4 dB (to 1350 rpm: 10.6-18.5; to 1200 rpm: 13.0-22.9;
# python benchmarks/headroom.py, docs/control.md). 200 rpm/s is an ASSUMED gentle in-gear
# pull-away; amplitude 0.1 mm as at idle (ASSUMED constant over the sweep); 4th order as at idle
# (ASSUMED); no drift, the sweep dominates.
# Scored on the engine orders (their amplitude changes along the sweep) from 0.5 s: 700 -> 1200 rpm.
# Units: SI, except engine speeds, which are in rpm (rev/min), the engine's own unit.
duration: 3.0          # s     episode length
rpm: 600.0             # rpm   base speed at t = 0 (2nd order 20 Hz)
rpm_min: 600.0         # rpm   = rpm: fixed start speed (required for a run-up)
rpm_max: 600.0         # rpm   = rpm: fixed start speed (required for a run-up)
rpm_end: 1200.0        # rpm   base speed at t = duration (2nd order 40 Hz), reached linearly
drift_rpm: 0.0         # rpm   no speed drift during the run-up
drift_period: 4.0      # s     drift period (unused when drift_rpm is 0)
order2_amplitude: 1.0e-4  # m  2nd-order displacement amplitude, 0.1 mm (as at idle; assumed)
order4_ratio: 0.2      # 1     4th-order amplitude / 2nd-order amplitude; assumed
order4_phase: 0.5      # rad   4th-order phase relative to twice the 2nd-order phase; assumed
road_rms: 0.0          # m     road (chassis) input RMS; none
road_cutoff: 25.0      # Hz    road input band limit (unused when road_rms is 0)
score: orders          # -     scored on the 2nd and 4th engine orders, followed along the sweep
score_from: 0.5        # s     scored from 0.5 s (700 rpm) to the end; before it controllers converge
load_gain: 0.0         # 1     engine-order amplitude rise when an accessory load engages; no load event
load_rise: 0.1         # s     rise time of that amplitude (unused without a load event)
load_dip_rpm: 0.0      # rpm   idle-speed dip when the load engages; none
load_dip_time: 0.1     # s     time to the deepest point of the dip (unused without a load event)
load_time_min: 0.0     # s     earliest engaging time (unused without a load event)
load_time_max: 0.0     # s     latest engaging time (unused without a load event)
