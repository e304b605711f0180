target_sources(wflab PRIVATE sweep_plan.cpp sweep_runner.cpp)
