# libFuzzer harnesses (OBSVERIFY_FUZZ, `make fuzz`, docs/fuzzing.md): each links only the
# libraries its reader lives in.
function(obsverify_fuzzer name library)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${library})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

obsverify_fuzzer(rig_log_fuzzer obsverify_replay)
obsverify_fuzzer(study_file_fuzzer obsverify_spec)
obsverify_fuzzer(claims_fuzzer obsverify_verify)
obsverify_fuzzer(model_file_fuzzer obsverify_models)
