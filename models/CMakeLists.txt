add_library(obsverify_models field_message.cc loop_config.cc parameter_docs.cc loop_parameters.cc
                             parameter_fields.cc reference.cc
                             reference_samples.cc relay.cc)
obsverify_layer(obsverify_models models)
