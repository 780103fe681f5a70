add_library(obsverify_models loop_config.cc reference.cc)
obsverify_layer(obsverify_models models)
