# Nonlinear aspects of the virtual rig's "true" mount (docs/model.md). Assumed magnitudes,
# chosen so that each is noticeable but not dominant at engine amplitudes (0.1 mm):
# - turbulent orifice loss: at idle (25 Hz, 0.1 mm) the slugs move at about 0.04 and 0.11 m/s
#   (amplitude), so c_q |x_i'| adds up to about 10 % to c_1 and 20 % to c_2;
# - rubber stiffening: beta x^2 is 0.1 % at 0.1 mm and 10 % at 1 mm (road input).
orifice_turbulence: true
c_q1: 0.2        # N s^2/m^2
c_q2: 0.5        # N s^2/m^2
rubber_stiffening: true
beta: 1.0e+5     # 1/m^2
