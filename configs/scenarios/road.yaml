# Idle engine on a moving vehicle (docs/environments.md): the idle engine of idle.yaml plus road
# input from the chassis side, below 30 Hz at over 0.3 mm: band-limited white noise (ideal
# zero-phase low-pass at road_cutoff), drawn per episode, 0.5 mm RMS. Sizes ASSUMED.
# Units: SI, except engine speeds, which are in rpm (rev/min), the engine's own unit.
duration: 1.0          # s     episode length (also the period of the road input)
rpm: 750.0             # rpm   base engine speed (2nd order 25 Hz)
rpm_min: 750.0         # rpm   lowest base speed drawn per episode; = rpm: fixed speed
rpm_max: 750.0         # rpm   highest base speed drawn per episode; = rpm: fixed speed
rpm_end: 750.0         # rpm   base speed at t = duration; = rpm: no run-up
drift_rpm: 15.0        # rpm   slow speed drift amplitude; assumed
drift_period: 4.0      # s     drift period, random phase per episode; assumed
order2_amplitude: 1.0e-4  # m  2nd-order displacement amplitude, 0.1 mm (paper)
order4_ratio: 0.2      # 1     4th-order amplitude / 2nd-order amplitude; assumed
order4_phase: 0.5      # rad   4th-order phase relative to twice the 2nd-order phase; assumed
road_rms: 5.0e-4       # m     road displacement RMS over the episode, 0.5 mm (> 0.3 mm); assumed
road_cutoff: 25.0      # Hz    road band limit (< 30 Hz): every multiple of 1/duration up to it
