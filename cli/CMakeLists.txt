add_library(obsverify_cli_lib
  cli_util.cc result_json.cc loop_options.cc study_json.cc convergence_json.cc claims_json.cc
  report_document.cc
  simulate_command.cc poles_command.cc gains_command.cc study_command.cc converge_command.cc
  roundoff_command.cc verify_command.cc reproduce_command.cc report_writer.cc gnuplot.cc
  workprecision_command.cc rig_commands.cc)
target_link_libraries(obsverify_cli_lib PUBLIC obsverify_verify fmt::fmt CLI11::CLI11
                                               nlohmann_json::nlohmann_json)
target_compile_definitions(obsverify_cli_lib PUBLIC
  OBSVERIFY_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
add_executable(obsverify main.cc)
target_link_libraries(obsverify PRIVATE obsverify_cli_lib)
