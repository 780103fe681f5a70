# The Python module (python/, docs/extending.md §7): on when pybind11, the Python headers and
# NumPy are there. The system's python3 is the Debian one (/usr/bin/python3) unless
# -DPython3_EXECUTABLE says otherwise: an interpreter earlier on PATH (pyenv, a venv) would
# not see Debian's python3-numpy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(obsverify_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(obsverify_python_default ON)
endif()
option(OBSVERIFY_PYTHON "Build the Python module (pybind11, python3-dev, python3-numpy)"
       ${obsverify_python_default})
if(OBSVERIFY_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "OBSVERIFY_PYTHON needs pybind11-dev, python3-dev and python3-numpy")
  endif()
  # The static libraries end up inside a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
