# No nonlinear aspects: the plant is exactly the linear model of paper Eqs. (1)-(5).
orifice_turbulence: false
c_q1: 0.0
c_q2: 0.0
rubber_stiffening: false
beta: 0.0
