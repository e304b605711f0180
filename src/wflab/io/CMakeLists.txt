target_sources(wflab PRIVATE estimator_config.cpp fault_config.cpp csv.cpp controller_config.cpp input_schedule.cpp inflow_schedule.cpp case_layout.cpp case_config.cpp case_checker.cpp case_reader.cpp case_json.cpp yaml_tree.cpp case_schema.cpp case_reference.cpp checkpoint.cpp
  output.cpp snapshots.cpp json_reader.cpp run_folder.cpp)
