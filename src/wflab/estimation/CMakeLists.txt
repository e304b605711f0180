target_sources(wflab PRIVATE settings.cpp localization.cpp sensors.cpp analysis.cpp open_loop.cpp enkf.cpp)
