add_executable(obsverify-bench closed_loop_benchmark.cc rig_log_benchmark.cc)
target_link_libraries(obsverify-bench PRIVATE obsverify_cli_lib benchmark::benchmark)
target_compile_definitions(obsverify-bench PRIVATE OBSVERIFY_BINARY="$<TARGET_FILE:obsverify>")
add_dependencies(obsverify-bench obsverify)
