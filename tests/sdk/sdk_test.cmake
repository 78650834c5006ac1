# cmake -DBINARY_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DCXX_COMPILER=...] [-DLAUNCHER=...]
#       [-DWERROR=ON] -DNM=... -P sdk_test.cmake
#
# The SDK as a user gets it: installs only the `sdk` component of the build tree into a fresh
# prefix (nothing has to be built for that), then configures and builds each project from that
# prefix alone, in its own build directory (`cmake -S X -B W/X -DCMAKE_PREFIX_PATH=W/prefix`):
#   examples/rail_alpha_beta, examples/planar_ukf   the example plugins
#   tests/sdk/c_header                              C99 only: the header is plain C; a C plugin
#   tests/sdk/fake_host                             a dlopen stand-in for the host
# Checks that every plugin exports exactly mcbench_plugin_init (nm -D --defined-only) and runs
# the C program and the fake host over both examples.
foreach(var BINARY_DIR SOURCE_DIR WORK_DIR NM)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "sdk_test.cmake: -D${var}= is required")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "failed (${rc}): ${command}\n${out}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix} --component sdk)
foreach(f include/mcbench/estimator_plugin.h include/mcbench/estimator_plugin.hpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
file(GLOB_RECURSE config ${prefix}/*/mcbenchConfig.cmake)
if(NOT config)
  message(FATAL_ERROR "no mcbenchConfig.cmake under ${prefix}")
endif()

set(configure_args -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
if(LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}
                             -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER})
endif()
if(WERROR)
  list(APPEND configure_args -DCMAKE_CXX_FLAGS=-Werror -DCMAKE_C_FLAGS=-Werror)
endif()

foreach(project examples/rail_alpha_beta examples/planar_ukf tests/sdk/c_header tests/sdk/fake_host)
  get_filename_component(name ${project} NAME)
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/${project} -B ${WORK_DIR}/${name} ${configure_args})
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/${name})
endforeach()

foreach(plugin rail_alpha_beta/rail_alpha_beta.so planar_ukf/planar_ukf.so c_header/c_plugin.so)
  set(so ${WORK_DIR}/${plugin})
  if(NOT EXISTS ${so})
    message(FATAL_ERROR "plugin not built: ${so}")
  endif()
  run(${NM} -D --defined-only ${so})
  string(REGEX MATCHALL "[^\n]+" lines "${run_output}")
  set(symbols "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^.* " "" symbol "${line}")
    list(APPEND symbols ${symbol})
  endforeach()
  if(NOT symbols STREQUAL "mcbench_plugin_init")
    message(FATAL_ERROR "${plugin} exports '${symbols}', expected exactly mcbench_plugin_init")
  endif()
  message(STATUS "${plugin}: exports only mcbench_plugin_init")
endforeach()

run(${WORK_DIR}/c_header/c_header_test)
message(STATUS "${run_output}")
set(host ${WORK_DIR}/fake_host/fake_host)
foreach(check "rail_alpha_beta/rail_alpha_beta.so;rail" "rail_alpha_beta/rail_alpha_beta.so;abi"
              "planar_ukf/planar_ukf.so;planar" "planar_ukf/planar_ukf.so;abi")
  list(GET check 0 so)
  list(GET check 1 mode)
  run(${host} ${WORK_DIR}/${so} ${mode})
  message(STATUS "${run_output}")
endforeach()
