# The study-file language: TOML reading, studies as data, measures, expressions, formulas.
add_library(obsverify_spec published_value.cc expression.cc formulas.cc measure.cc study.cc
                           user_text.cc toml_reader.cc study_file.cc map_spec.cc
                           parameter_keys.cc roundoff_parameters.cc model_entries.cc
                           model_study.cc)
obsverify_layer(obsverify_spec studies/spec)
if(OBSVERIFY_FUZZ)
  target_link_libraries(obsverify_spec PUBLIC obsverify_replay obsverify_toml_header_only)
else()
  target_link_libraries(obsverify_spec PUBLIC obsverify_replay tomlplusplus::tomlplusplus)
endif()
