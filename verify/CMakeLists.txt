# Claims and verdicts: loads data/claims.toml, measures every claim from the studies' runs.
add_library(obsverify_verify verdict.cc claims_file.cc verifier.cc departure_groups.cc)
obsverify_layer(obsverify_verify verify)
target_link_libraries(obsverify_verify PUBLIC obsverify_runner)
