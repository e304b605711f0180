target_sources(wflab PRIVATE grid.cpp layout.cpp mixing_length.cpp turbine.cpp discretization.cpp
  linearization.cpp sensitivity.cpp steady_state.cpp wind_farm_model.cpp horizon.cpp)
