add_library(obsverify_models field_message.cc loop_config.cc parameter_docs.cc reference.cc
                             reference_samples.cc relay.cc)
obsverify_layer(obsverify_models models)
