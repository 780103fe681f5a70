add_library(obsverify_models field_message.cc loop_config.cc parameter_docs.cc loop_parameters.cc
                             parameter_fields.cc reference.cc
                             reference_samples.cc relay.cc expression_parser.cc
                             expression_compiler.cc expression_program.cc
                             model_file.cc)
obsverify_layer(obsverify_models models)
# A model file is read with the bounded reader and the TOML text check of io/.
target_link_libraries(obsverify_models PRIVATE obsverify_io)
# The model-file loader reads TOML (models/model_file.cc); the fuzz build uses toml++
# header-only, as the study-file reader does (studies/spec/CMakeLists.txt).
if(OBSVERIFY_FUZZ)
  target_link_libraries(obsverify_models PRIVATE obsverify_toml_header_only)
else()
  target_link_libraries(obsverify_models PRIVATE tomlplusplus::tomlplusplus)
endif()
