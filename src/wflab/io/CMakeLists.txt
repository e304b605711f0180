target_sources(wflab PRIVATE checkpoint.cpp output.cpp)
# io/output.hpp takes an nlohmann::json (json_fwd.hpp), so users of the library need its headers.
target_link_libraries(wflab PUBLIC nlohmann_json::nlohmann_json)
