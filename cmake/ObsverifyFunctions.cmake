# Installed with the package (find_package(obsverify) includes it):
#
#   obsverify_add_executable(<name> MODELS <sources...>)
#
# builds <name>, obsverify's whole command line (every subcommand, study files, claims files,
# the report) with the C++ models of <sources...> on it beside the built-in ones. Each model
# registers from its source with OBSVERIFY_REGISTER_MODEL(Function)
# (solvers/systems/model_registry.h).
# The sources are compiled into the executable itself, so every registration is linked in, with
# the user's compiler and flags, against the same installed headers the libraries were built
# with; a registration from another model interface version is refused at start-up with both
# numbers (docs/cli.md, "Your own C++ models").
function(obsverify_add_executable name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "MODELS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "obsverify_add_executable(${name}): unexpected arguments "
                        "'${arg_UNPARSED_ARGUMENTS}' (usage: <name> MODELS <sources...>)")
  endif()
  if(NOT arg_MODELS)
    message(FATAL_ERROR "obsverify_add_executable(${name}): MODELS <sources...> is required")
  endif()
  add_executable(${name} ${arg_MODELS})
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_link_libraries(${name} PRIVATE obsverify::main obsverify::solvers)
endfunction()
