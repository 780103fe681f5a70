# Generic file safety, below every other layer: bounded reading of input files, atomic
# replacement of output files, removal of a temporary file when a signal ends the program, and
# the folder operations behind an output folder the tool owns; and the check of a TOML file's
# text that runs before toml++ parses it (study, claims and model files).
add_library(obsverify_io input_file.cc atomic_file.cc signal_cleanup.cc owned_folder.cc
                        toml_text.cc)
obsverify_layer(obsverify_io io)
target_link_libraries(obsverify_io PUBLIC fmt::fmt)
