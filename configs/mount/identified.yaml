# The identified mount the environments use by default (plant="identified").
# Made by the identification pipeline from a virtual-rig record of the nominal mount:
#   mount-env rig --excitation multisine --duration 3 --rate 10000 --snr-db 40 --seed 0 --out rig-multisine.csv
#   mount-env identify rig-multisine.csv --known configs/identify/known.yaml --out configs/mount/identified.yaml
# The true (rig) mount is configs/mount/nominal.yaml; the difference is the identification error.
# Mount identified by mount-env (joint method) from rig-multisine.csv.
# SI units. Top-level keys: a complete mount parameter file; 'sigma': 1-sigma of
# each identified parameter; 'identification': how it was obtained.
k_r: 100000.0
k_p: 19413.480695105747
A_p: 0.0035
A_1: 7.85e-05
A_2: 0.0003
m_1: 0.0034
m_2: 0.0032
c_1: 0.08046523971750986
c_2: 0.2996971877039661
k_1: 3.115865140347853
k_2: 174.99961044560314
sigma:
  c_1: 0.0003879398220336959
  k_1: 0.018120401895483983
  c_2: 0.0003323830721679897
  k_2: 0.08908382835034052
  k_p: 5.737204406476678
identification:
  method: joint
  record: rig-multisine.csv
  samples: 30000
  fit_error: 0.010093152243977138
  undetermined: []
  initial_guess:
    c_1: 0.08
    k_1: 3.1
    c_2: 0.3
    k_2: 175.0
    k_p: 27000.0
  identifiability:
    rank: 5
    fisher_eigenvalues:
    - 18236546.010290224
    - 3960348.5886503896
    - 789624.1434516141
    - 43017.559165246326
    - 29561.671743432413
    condition_number: 616.8983326980402
    prior_sigma_log: 0.5
    excited_band_hz:
    - 5.000000000000001
    - 200.00000000000003
    excited_bins: 196
    least_informed_direction:
      c_1: -0.012077242279218364
      k_1: 0.9999102348238457
      c_2: -0.005425214845648577
      k_2: -0.0013549907970985542
      k_p: -0.0015471125584823886
    ekf_estimate:
      c_1: 0.0799747535090071
      k_1: 3.107678026833715
      c_2: 0.29968410283755414
      k_2: 174.9915667543923
      k_p: 19413.126587220846
    ekf_sigma:
      c_1: 0.0013546576096710183
      k_1: 0.06268730224184063
      c_2: 0.0010477904566322464
      k_2: 0.2811438858161682
      k_p: 18.08920731510624
    noise_sigma_x: 1.0117913483226945e-06
    noise_sigma_F_T: 0.11932380329630882
    refinement_iterations: 5
    force_offset: 3.1129197629863036e-05
  notes: []
