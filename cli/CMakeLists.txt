# The obsverify binary: argument parsing and printing only.
add_library(obsverify_cli_lib cli_util.cc loop_options.cc simulate_command.cc poles_command.cc
  gains_command.cc study_command.cc converge_command.cc roundoff_command.cc model_roundoff.cc
  verify_command.cc reproduce_command.cc workprecision_command.cc map_command.cc rig_synth_command.cc
  identify_command.cc replay_command.cc rig_common.cc parameter_options.cc model_options.cc
  models_command.cc)
obsverify_layer(obsverify_cli_lib cli)
target_link_libraries(obsverify_cli_lib PUBLIC obsverify_api fmt::fmt CLI11::CLI11
                                               nlohmann_json::nlohmann_json)
# MPI (docs/mpi.md) is the executable's alone: the libraries, and a user's build against the
# installed package, never need it.
add_executable(obsverify main.cc cli_main.cc mpi_session.cc)
target_link_libraries(obsverify PRIVATE obsverify_cli_lib)
if(OBSVERIFY_HAVE_MPI)
  target_link_libraries(obsverify PRIVATE MPI::MPI_C)
  target_compile_definitions(obsverify PRIVATE OBSVERIFY_HAVE_MPI=1)
endif()
# The same command line as a library with main(), installed as obsverify::main: an executable
# of obsverify_add_executable (cmake/ObsverifyFunctions.cmake) is the user's models linked
# with it. Built without MPI, so that a user's build never needs it.
# Its entry point without MPI is compiled once, for it and for the tests that run the command line
# in process (cli::MainInProcess).
add_library(obsverify_cli_entry OBJECT cli_main.cc mpi_session.cc)
target_link_libraries(obsverify_cli_entry PUBLIC obsverify_cli_lib)
add_library(obsverify_main STATIC main.cc $<TARGET_OBJECTS:obsverify_cli_entry>)
target_link_libraries(obsverify_main PUBLIC obsverify_cli_lib)
