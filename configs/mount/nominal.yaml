# Nominal hydraulic mount (SI units), docs/model.md.
# Only k_p comes from the paper (Turnip, Hong & Park 2009, Sec. 4). Every other value is a
# consistent, physically plausible ASSUMPTION: fluid density 1070 kg/m^3, m_i = rho L_i A_i,
# inertia track 10 mm x 40 mm, orifice 2 19.5 mm x 10 mm. Label results made with it as such.
k_r: 1.0e+5      # N/m     main rubber; assumed, gives a static deflection of about 7.7 mm under 800 N
k_p: 19412.0     # N/m     bulge spring constant: the paper's EKF result (Sec. 4)
A_p: 3.5e-3      # m^2     effective piston area of the upper chamber; assumed
A_1: 7.85e-5     # m^2     orifice 1 (inertia track, 10 mm diameter); assumed geometry
A_2: 3.0e-4      # m^2     orifice 2 (19.5 mm diameter); assumed geometry
m_1: 3.4e-3      # kg      slug 1 = 1070 kg/m^3 x 40 mm x A_1; assumed
m_2: 3.2e-3      # kg      slug 2 = 1070 kg/m^3 x 10 mm x A_2; assumed
c_1: 0.08        # N s/m   orifice-1 damping, chosen for a damping ratio of about 0.19; assumed
c_2: 0.30        # N s/m   orifice-2 damping, chosen for a damping ratio of about 0.15; assumed
k_1: 3.1         # N/m     lower-chamber compliance seen by slug 1; assumed
k_2: 175.0       # N/m     working-chamber / decoupler compliance seen by slug 2; assumed
