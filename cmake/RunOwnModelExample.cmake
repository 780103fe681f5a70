# ctest's OwnModel.InstalledPackage (docs/extending.md): install this build into a fresh
# prefix, configure examples/own_model against it as an outside project would
# (find_package(obsverify) through CMAKE_PREFIX_PATH), build it and run it; the example's own
# checks decide, then the checks of cart_verify below. Run as cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -P this file.
string(RANDOM LENGTH 10 tag)
set(work ${WORK_DIR}/own_model-${tag})
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work})

function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()

step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${work}/prefix)
# The private headers stay private (docs/extending.md §6.4): the command line's libraries are
# installed for obsverify_add_executable, their headers are not.
foreach(private api cli reports solvers/loop/simulate_loop.h solvers/integrators/system_step.h)
  if(EXISTS ${work}/prefix/include/obsverify/${private})
    message(FATAL_ERROR "installed a private header: include/obsverify/${private}")
  endif()
endforeach()
foreach(public io/input_file.h solvers/integrators/simulate_system.h studies/convergence.h
               models/switching_mode.h verify/verifier.h)
  if(NOT EXISTS ${work}/prefix/include/obsverify/${public})
    message(FATAL_ERROR "public header not installed: include/obsverify/${public}")
  endif()
endforeach()
set(launcher)
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
step(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/own_model -B ${work}/build
     -DCMAKE_PREFIX_PATH=${work}/prefix -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${launcher})
step(${CMAKE_COMMAND} --build ${work}/build)
step(${work}/build/own_model)

# The C++ route (obsverify_add_executable): cart_verify is obsverify's command line with the
# cart registered as cart_cpp. check(<exit status> "<regex>[;<regex>...]" <arguments...>): the
# run of cart_verify with the arguments ends with that status, and its standard output and
# error together match every regular expression. A new check is one more call.
function(check status regexes)
  execute_process(COMMAND ${work}/build/cart_verify ${ARGN} WORKING_DIRECTORY ${work}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "${status}")
    message(FATAL_ERROR "cart_verify ${ARGN}: exit ${rc}, expected ${status}\n${out}${err}")
  endif()
  foreach(regex IN LISTS regexes)
    if(NOT "${out}${err}" MATCHES "${regex}")
      message(FATAL_ERROR "cart_verify ${ARGN}: output does not match '${regex}'\n${out}${err}")
    endif()
  endforeach()
endfunction()

check(0 "(^|\n)cart_cpp: cart with Coulomb friction" models)
check(0 "\"status\": \"ok\";\"ise\": [0-9]"
      simulate --model cart_cpp --solver euler --dt 1e-3 --T 2 --json)
check(2 "^obsverify: error: model 'cart_cpp' has no jacobian \\(needed by solver rosenbrock4\\)\n$"
      simulate --model cart_cpp --solver rosenbrock4)
# The model file beside the C++ model, in one process: cart and cart_cpp.
check(0 "\"status\": \"ok\";\"model\": \"cart\""
      simulate --model ${SOURCE_DIR}/examples/own_model/cart.toml --solver euler --dt 1e-3 --T 2
      --json)
# The cart project's study and claims on the C++ model: the same files with the study's model
# named cart_cpp instead of the model file, so that both routes are judged by one claims file.
set(cpp ${work}/cpp_project)
file(MAKE_DIRECTORY ${cpp}/studies)
file(READ ${SOURCE_DIR}/examples/own_model/studies/cart.toml study)
string(REPLACE "model = \"../cart.toml\"" "model = \"cart_cpp\"" cpp_study "${study}")
if(cpp_study STREQUAL study)
  message(FATAL_ERROR "examples/own_model/studies/cart.toml does not name model ../cart.toml")
endif()
file(WRITE ${cpp}/studies/cart.toml "${cpp_study}")
file(COPY ${SOURCE_DIR}/examples/own_model/claims.toml DESTINATION ${cpp})
set(verdicts
    "reproduced +cart.reference_ise " "reproduced +cart.reference_ise_e2 "
    "reproduced +cart.euler_ise " "differs +cart.euler_isc " "realisation +cart.euler_ise_e2 "
    "reproduced +cart.ladder_finest " "reproduced +cart.ladder_order "
    "reproduced +cart.gains_min "
    "8 claims: 6 reproduced, 0 reproduced-generic, 1 realisation, 1 differ, 0 not checkable; 0 not as expected")
check(0 "${verdicts}" verify --claims ${cpp}/claims.toml --strict --no-progress)
check(0 "8 claims: 6 reproduced, 1 differ"
      reproduce --data ${cpp} --out ${cpp}/report --no-progress)
foreach(out report.html report.md plots/map_cart_gains.svg tables/map_cart_gains.csv)
  if(NOT EXISTS ${cpp}/report/${out})
    message(FATAL_ERROR "cart_verify reproduce wrote no ${out}")
  endif()
endforeach()
file(REMOVE_RECURSE ${work})
