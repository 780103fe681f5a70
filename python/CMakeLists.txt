# obsverify for Python 3: the package obsverify/ (its functions) around the extension _core.
# In the build tree the package is build/python/obsverify/; `cmake --install` puts it where
# the interpreter imports from (OBSVERIFY_PYTHON_INSTALL_DIR, under the prefix).
set(package_dir ${CMAKE_BINARY_DIR}/python/obsverify)
pybind11_add_module(obsverify_python NO_EXTRAS module.cc)
set_target_properties(obsverify_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(obsverify_python PRIVATE obsverify_cli_lib)
configure_file(obsverify/__init__.py ${package_dir}/__init__.py COPYONLY)

# The interpreter's own platlib relative to the prefix (Debian: lib/python3.X/dist-packages
# under /usr/local, which /usr/bin/python3 imports from).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
get_filename_component(site_name ${platlib} NAME)
set(relative lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${site_name})
string(FIND "${platlib}" "${CMAKE_INSTALL_PREFIX}/" at)
if(at EQUAL 0)
  string(LENGTH "${CMAKE_INSTALL_PREFIX}/" n)
  string(SUBSTRING "${platlib}" ${n} -1 relative)
endif()
set(OBSVERIFY_PYTHON_INSTALL_DIR ${relative} CACHE STRING
    "Where `cmake --install` puts the obsverify package, relative to the prefix")
install(TARGETS obsverify_python LIBRARY DESTINATION ${OBSVERIFY_PYTHON_INSTALL_DIR}/obsverify)
install(FILES obsverify/__init__.py DESTINATION ${OBSVERIFY_PYTHON_INSTALL_DIR}/obsverify)

if(OBSVERIFY_BUILD_TESTS)
  enable_testing()
  add_test(NAME Python.Pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.Pytest PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OBSVERIFY_BINARY=$<TARGET_FILE:obsverify>;OBSVERIFY_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
