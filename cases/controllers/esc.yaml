# ESC with the paper's settings ([BENCH] §4.1) and the spec's proposals (controllers.md §3, §7).
#   wflab run --case cases/paper_3x3.yaml --load-state SPINUP.ckp --controller esc \
#             --controller-config cases/controllers/esc.yaml --duration 40000 --out OUT
# Every key is shown with its default; --set gain_yaw=0.05 gives the x10 sensitivity run.
esc:
  amp_yaw_deg: 2.0              # A_gamma [deg]
  amp_ct: 0.05                  # A_nu [-]
  frequency_set: spread         # spread | literal | explicit (then freq_yaw_rad_s, freq_ct_rad_s: one per turbine)
  hpf_rad_s: 0.002              # high-pass cut-off [rad/s]
  lpf_rad_s: 0.002              # low-pass cut-off [rad/s]
  gain_yaw: 5.0e-3              # k_gamma: yaw_hat[deg] += k * g[MW/deg] per step
  gain_ct: 5.0e-4               # k_nu: ct_hat += k * g[MW per unit C'_T] per step
  power_unit: MW                # W | MW
  gradient_scaling: two_over_amplitude   # two_over_amplitude | none
  filter_discretization: tustin # tustin | backward_euler
  yaw_rate_limit_deg_s: 0.0     # extension (issue 25): ESC's own yaw drive, at most this rate [deg/s]; 0 = none
  yaw_dead_band_deg: 0.0        # extension: the drive starts only when the yaw command is farther than this [deg]; 0 = none
