target_sources(wflab PRIVATE input_schedule.cpp case_config.cpp case_json.cpp case_schema.cpp suggest.cpp checkpoint.cpp
  output.cpp)
