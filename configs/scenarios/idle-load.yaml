# Engine idle with an accessory load (docs/environments.md): the idle engine of idle.yaml, and the
# air-conditioning compressor engages at a random time in [0.8, 1.2] s. Its torque raises the
# engine orders by half within 0.1 s (load_gain, load_rise) and the idle speed dips by 40 rpm,
# deepest 0.1 s after engaging, recovering within about 0.5 s (9 % of the dip left) as the
# idle-speed controller catches the load. All load sizes ASSUMED (plausible, not measured): "about
# half within 0.1 s" and "some tens of rpm, recovered within about 0.5 s" as the issue puts them.
# Scored on the engine orders, followed through the step, from 0.5 s to the end (2 s: 0.8 s after
# the latest engagement, so every episode's scored window holds the transient and the new level).
# Units: SI, except engine speeds, which are in rpm (rev/min), the engine's own unit.
duration: 2.0          # s     episode length
rpm: 750.0             # rpm   base engine speed (2nd order 25 Hz)
rpm_min: 750.0         # rpm   lowest base speed drawn per episode; = rpm: fixed speed
rpm_max: 750.0         # rpm   highest base speed drawn per episode; = rpm: fixed speed
rpm_end: 750.0         # rpm   base speed at t = duration; = rpm: no run-up
drift_rpm: 15.0        # rpm   slow speed drift amplitude (+/- 0.5 Hz of the 2nd order); assumed
drift_period: 4.0      # s     drift period, random phase per episode; assumed
order2_amplitude: 1.0e-4  # m  2nd-order displacement amplitude before the load, 0.1 mm (paper)
order4_ratio: 0.2      # 1     4th-order amplitude / 2nd-order amplitude; assumed
order4_phase: 0.5      # rad   4th-order phase relative to twice the 2nd-order phase; assumed
road_rms: 0.0          # m     road (chassis) input RMS; none at idle on a standing vehicle
road_cutoff: 25.0      # Hz    road input band limit (unused when road_rms is 0)
score: orders          # -     scored on the 2nd and 4th engine orders, followed through the load step
score_from: 0.5        # s     scored from 0.5 s to the end; before it controllers converge
load_gain: 0.5         # 1     engine orders rise by half when the compressor engages; assumed
load_rise: 0.1         # s     within 0.1 s (smooth step); assumed
load_dip_rpm: 40.0     # rpm   idle-speed dip of 40 rpm; assumed
load_dip_time: 0.1     # s     deepest 0.1 s after engaging, 9 % left at 0.5 s; assumed
load_time_min: 0.8     # s     earliest engaging time (uniform per episode)
load_time_max: 1.2     # s     latest engaging time
