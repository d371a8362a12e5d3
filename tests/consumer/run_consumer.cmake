# Test consumer_find_package: installs a Mote build into a scratch prefix, then configures,
# builds and runs tests/consumer against it with find_package(mote). Any failure fails the test.
#
#   cmake -DMOTE_BINARY_DIR=<build> -DCONSUMER_SOURCE_DIR=<tests/consumer> -DWORK_DIR=<scratch>
#         [-DCONFIG=Release] [-DGENERATOR=...] [-DMAKE_PROGRAM=...] [-DCXX_COMPILER=...]
#         [-DC_COMPILER=...] [-DCXX_FLAGS=...] [-DEXE_LINKER_FLAGS=...] -P run_consumer.cmake
# CXX_FLAGS and EXE_LINKER_FLAGS are the build's own CMAKE_CXX_FLAGS and CMAKE_EXE_LINKER_FLAGS:
# a consumer compiles and links as the libraries were (a sanitizer's runtime,
# scripts/memory_ub_check.sh).
cmake_minimum_required(VERSION 3.20)

foreach(_var IN ITEMS MOTE_BINARY_DIR CONSUMER_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${_var} OR "${${_var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${_var}=... is required")
  endif()
endforeach()
if(NOT DEFINED CONFIG OR CONFIG STREQUAL "")
  set(CONFIG Release)
endif()

set(_prefix "${WORK_DIR}/prefix")
set(_build "${WORK_DIR}/build")

# Runs a command; on failure prints its output and fails the test.
function(_step title)
  message(STATUS "consumer: ${title}")
  execute_process(COMMAND ${ARGN}
    RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _out)
  if(NOT _rc EQUAL 0)
    message("${_out}")
    message(FATAL_ERROR "consumer: '${title}' failed (exit status ${_rc})")
  endif()
  set(_step_output "${_out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# 1. Install the build into the scratch prefix.
_step("install ${MOTE_BINARY_DIR} into ${_prefix}"
  "${CMAKE_COMMAND}" --install "${MOTE_BINARY_DIR}" --prefix "${_prefix}" --config "${CONFIG}")
file(GLOB_RECURSE _config_files "${_prefix}/*/moteConfig.cmake")
if(NOT _config_files)
  message(FATAL_ERROR "consumer: no moteConfig.cmake under ${_prefix}")
endif()
message(STATUS "consumer: installed ${_config_files}")

# 2. Configure the consumer against that prefix only.
set(_cfg_args -S "${CONSUMER_SOURCE_DIR}" -B "${_build}" --no-warn-unused-cli
  "-DCMAKE_PREFIX_PATH=${_prefix}"
  "-DCMAKE_BUILD_TYPE=${CONFIG}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
if(GENERATOR)
  list(APPEND _cfg_args -G "${GENERATOR}")
endif()
# each of these, where given, passes on to the consumer as CMAKE_<name>
foreach(_name IN ITEMS MAKE_PROGRAM CXX_COMPILER C_COMPILER CXX_FLAGS EXE_LINKER_FLAGS)
  if(${_name})
    list(APPEND _cfg_args "-DCMAKE_${_name}=${${_name}}")
  endif()
endforeach()
_step("configure the consumer" "${CMAKE_COMMAND}" ${_cfg_args})
message("${_step_output}")

# find_package must have taken Mote from the scratch prefix, not from elsewhere on the machine.
file(STRINGS "${_build}/CMakeCache.txt" _mote_dir REGEX "^mote_DIR:")
string(REGEX REPLACE "^mote_DIR:[A-Z]+=" "" _mote_dir "${_mote_dir}")
file(REAL_PATH "${_prefix}" _prefix_real)
file(REAL_PATH "${_mote_dir}" _mote_dir_real)
string(FIND "${_mote_dir_real}/" "${_prefix_real}/" _pos)
if(NOT _pos EQUAL 0)
  message(FATAL_ERROR "consumer: mote was found in '${_mote_dir}', not under ${_prefix}")
endif()

# 3. Build and run it.
_step("build the consumer" "${CMAKE_COMMAND}" --build "${_build}" --config "${CONFIG}" --parallel 2)
set(_exe "${_build}/mote_consumer")
if(NOT EXISTS "${_exe}" AND EXISTS "${_build}/${CONFIG}/mote_consumer${CMAKE_EXECUTABLE_SUFFIX}")
  set(_exe "${_build}/${CONFIG}/mote_consumer")
endif()
_step("run the consumer" "${_exe}")
message("${_step_output}")
message(STATUS "consumer: passed")
