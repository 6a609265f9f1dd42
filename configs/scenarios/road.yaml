# Idle engine on a moving vehicle (docs/environments.md): the idle engine of idle.yaml plus road
# input from the chassis side, below 30 Hz at over 0.3 mm: band-limited white noise (ideal
# zero-phase low-pass at road_cutoff), drawn per episode, 0.5 mm RMS. Sizes ASSUMED.
# Scored on the engine orders: the road input is not the valve's to cancel (no controller here
# predicts it). The band ends at 15 Hz (body and wheel-hop modes lie below it), 10 Hz clear of the
# 25 Hz 2nd order: with a 25 Hz band the road had a component on the order itself, 2-3 times the
# engine's 2nd-order force, which no order tracker can tell from it and the valve cannot cancel
# (the oracle's headroom was 3-6 dB). At 15 Hz the tracker's windows keep the road 32 dB below the
# passive orders (20 Hz: 10 dB), measured on seed 0.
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
road_cutoff: 15.0      # Hz    road band limit (< 30 Hz), 10 Hz below the 2nd order: see the header
score: orders          # -     scored on the 2nd and 4th engine orders: the road input is not the valve's to cancel
score_from: 0.5        # s     scored from 0.5 s to the end; before it controllers converge
load_gain: 0.0         # 1     engine-order amplitude rise when an accessory load engages; no load event
load_rise: 0.1         # s     rise time of that amplitude (unused without a load event)
load_dip_rpm: 0.0      # rpm   idle-speed dip when the load engages; none
load_dip_time: 0.1     # s     time to the deepest point of the dip (unused without a load event)
load_time_min: 0.0     # s     earliest engaging time (unused without a load event)
load_time_max: 0.0     # s     latest engaging time (unused without a load event)
