# What the two front ends (the command line, the Python module) share: the error types and the
# number syntax, a run built from parameter text, the round-off ensemble call, the trajectory
# writer and the data folder. Neither front end includes the other.
add_library(obsverify_api number_syntax.cc parameter_args.cc loop_run.cc roundoff_run.cc
                          trajectory_file.cc)
obsverify_layer(obsverify_api api)
target_link_libraries(obsverify_api PUBLIC obsverify_reports fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(obsverify_api PUBLIC
  OBSVERIFY_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
