# obsverify for Python 3: the package obsverify/ (its functions) around the extension _core.
# In the build tree the package is build/python/obsverify/; `cmake --install` puts it where
# the interpreter imports from (OBSVERIFY_PYTHON_INSTALL_DIR, under the prefix).
set(package_dir ${CMAKE_BINARY_DIR}/python/obsverify)
pybind11_add_module(obsverify_python NO_EXTRAS module.cc)
set_target_properties(obsverify_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(obsverify_python PRIVATE obsverify_api)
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
# The `python3` first on PATH may be another interpreter of the same version (a pyenv one, say)
# that does not read the system's dist-packages: a path file in its own site-packages lets it
# import the installed package too. Only for a plain install into the configured prefix (no
# DESTDIR, no --prefix elsewhere such as the tests' temporary one), and only when the versions
# match, since the extension is built for this ABI.
install(CODE "
  find_program(obsverify_path_python python3 NO_CACHE)
  set(dir \"\${CMAKE_INSTALL_PREFIX}/${OBSVERIFY_PYTHON_INSTALL_DIR}\")
  if(obsverify_path_python AND \"\$ENV{DESTDIR}\" STREQUAL \"\"
     AND \"\${CMAKE_INSTALL_PREFIX}\" STREQUAL \"${CMAKE_INSTALL_PREFIX}\")
    execute_process(COMMAND \${obsverify_path_python} -c
      \"import site, sys; print(sys.version_info[0], sys.version_info[1], site.getsitepackages()[0])\"
      OUTPUT_VARIABLE out OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
    separate_arguments(out)
    list(LENGTH out n)
    if(rc EQUAL 0 AND n EQUAL 3)
      list(GET out 0 major)
      list(GET out 1 minor)
      list(GET out 2 site)
      if(major EQUAL ${Python3_VERSION_MAJOR} AND minor EQUAL ${Python3_VERSION_MINOR}
         AND NOT site STREQUAL dir AND IS_DIRECTORY \"\${site}\")
        message(STATUS \"Installing: \${site}/obsverify.pth (for \${obsverify_path_python})\")
        file(WRITE \"\${site}/obsverify.pth\" \"\${dir}\\n\")
      endif()
    endif()
  endif()
")

if(OBSVERIFY_BUILD_TESTS)
  enable_testing()
  add_test(NAME Python.Pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.Pytest PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;OBSVERIFY_BINARY=$<TARGET_FILE:obsverify>;OBSVERIFY_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
