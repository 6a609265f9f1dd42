# Pneumatic actuator: 3/2 solenoid valve between atmosphere and a vacuum tank, ISO 6358 flow,
# polytropic air chamber. Constants of docs/actuator.md (built from practice; the
# paper gives no actuator model). SI units, absolute pressures.
p_atm: 101325.0  # Pa          atmosphere
p_vac: 40000.0   # Pa          vacuum tank (about -60 kPa gauge, as an intake-manifold source)
V_a: 2.0e-5      # m^3         air chamber, 20 cm^3
C: 3.0e-9        # m^3/(s Pa)  ISO 6358 sonic conductance of each path
b: 0.42          # 1           ISO 6358 critical pressure ratio
rho_0: 1.185     # kg/m^3      ISO 6358 reference density
n: 1.2           # 1           polytropic exponent (between isothermal 1.0 and adiabatic 1.4)
T: 293.0         # K           air temperature
tau_v: 2.0e-3    # s           valve first-order lag
A_a: 3.0e-4      # m^2         area on which chamber pressure acts on slug 2 (suggested: A_2)
dead_time: 0.0   # s           valve dead time (rounded to whole simulation steps)
R: 287.05        # J/(kg K)    specific gas constant of dry air
r_lin: 1.0e-3    # 1           flow made linear below 0.1 % pressure difference (laminar end)
