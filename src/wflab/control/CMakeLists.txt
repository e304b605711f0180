target_sources(wflab PRIVATE settings.cpp registry.cpp greedy.cpp input_schedule.cpp fixed.cpp sfo.cpp ampc_rti.cpp ampc_terminal.cpp filters.cpp esc.cpp yaw_actuator.cpp)
