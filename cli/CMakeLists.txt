add_library(obsverify_cli_lib cli_util.cc result_json.cc simulate_command.cc poles_command.cc
                              gains_command.cc reproduce_command.cc
                              workprecision_command.cc)
target_link_libraries(obsverify_cli_lib PUBLIC obsverify_verify fmt::fmt CLI11::CLI11
                                               nlohmann_json::nlohmann_json)
add_executable(obsverify main.cc)
target_link_libraries(obsverify PRIVATE obsverify_cli_lib)
