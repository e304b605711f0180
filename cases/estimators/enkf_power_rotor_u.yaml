# The EnKF with power and the nacelle anemometers (rotor-mean u) of every turbine.
enkf:
  members: 50
  initial_state: uniform
measurements:
  power: {sigma_w: 2.0e4}
  rotor_u: {sigma_ms: 0.1}
