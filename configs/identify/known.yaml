# Known parameters for `mount-env identify --known` (SI units): geometry and the static test.
# Same values as nominal.yaml (docs/model.md, "The nominal mount": assumed). Unknown keys (k_p, c_1, c_2, k_1,
# k_2) may be added as initial guesses; the nominal values are used for those left out.
k_r: 1.0e+5      # N/m     main rubber (static test)
A_p: 3.5e-3      # m^2     effective piston area
A_1: 7.85e-5     # m^2     orifice 1
A_2: 3.0e-4      # m^2     orifice 2
m_1: 3.4e-3      # kg      slug 1
m_2: 3.2e-3      # kg      slug 2
k_p: 27000.0     # N/m     initial guess, 40 % off the paper's 19412 on purpose
