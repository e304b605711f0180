target_sources(wflab PRIVATE case_config.cpp case_json.cpp case_schema.cpp suggest.cpp checkpoint.cpp
  output.cpp)
