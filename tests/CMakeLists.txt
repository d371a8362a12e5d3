# tests/: GoogleTest suites registered with ctest. Labels: unit (seconds), validation (exact
# solutions, under a minute each), app (the binaries and their error handling), install (the CMake
# package), long (resolution studies; excluded from the default run).
find_package(GTest REQUIRED)
include(GoogleTest)

include(unit.cmake)

# mote_gtest(name label [RUN_SERIAL] sources...): RUN_SERIAL for a suite whose assertions compare
# CPU times (test_study), so that ctest -j runs nothing beside it
function(mote_gtest name label)
  cmake_parse_arguments(PARSE_ARGV 2 MG "RUN_SERIAL" "" "")
  add_executable(${name} ${MG_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main mote_flags)
  set(serial)
  if(MG_RUN_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  # passive OpenMP waits: the x4 spaces oversubscribe CI's two cores (busy-waiting threads slow
  # tiny problems by 10-100x); results are the same bits either way
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} ENVIRONMENT OMP_WAIT_POLICY=passive
                       ${serial})
endfunction()

mote_gtest(test_config unit test_config.cpp)
target_link_libraries(test_config PRIVATE mote::config)
mote_gtest(test_io unit test_io.cpp)
target_link_libraries(test_io PRIVATE mote::io)
mote_gtest(test_exact unit test_exact.cpp)
target_link_libraries(test_exact PRIVATE mote::exact)
mote_gtest(test_exact_dust unit test_exact_dust.cpp)
target_link_libraries(test_exact_dust PRIVATE mote::exact)

if(MOTE_BUILD_APPS)
  mote_gtest(test_problems validation test_problems.cpp)
  target_link_libraries(test_problems PRIVATE mote_problems)
  mote_gtest(test_modules validation test_modules.cpp)
  target_link_libraries(test_modules PRIVATE mote_problems)
  mote_gtest(test_dust validation test_dust.cpp)
  target_link_libraries(test_dust PRIVATE mote_problems)
  mote_gtest(test_dust_auto validation test_dust_auto.cpp)
  target_link_libraries(test_dust_auto PRIVATE mote_problems)
  mote_gtest(test_dust_extremes validation test_dust_extremes.cpp)
  target_link_libraries(test_dust_extremes PRIVATE mote_problems)
  mote_gtest(test_study validation RUN_SERIAL test_study.cpp)
  target_link_libraries(test_study PRIVATE mote_study)
  mote_gtest(test_disc validation test_disc.cpp)
  target_link_libraries(test_disc PRIVATE mote_problems)
  mote_gtest(test_mhd validation test_mhd.cpp)
  target_link_libraries(test_mhd PRIVATE mote_problems)
  target_compile_definitions(test_mhd PRIVATE MOTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  include(${CMAKE_CURRENT_SOURCE_DIR}/apps.cmake)
endif()

include(consumer.cmake)

# The device backend: runs everywhere, each GPU test skipping with the runtime's reason where no
# device is usable. Label: device (bench/gpu_check.sh runs it on a GPU machine).
mote_gtest(test_device device test_device.cpp)
target_link_libraries(test_device PRIVATE mote::core mote::device)
target_include_directories(test_device PRIVATE ${PROJECT_SOURCE_DIR}/physics/include)
if(MOTE_ENABLE_CUDA OR MOTE_ENABLE_HIP OR MOTE_DEVICE_EMULATION)
  target_compile_definitions(test_device PRIVATE MOTE_TEST_DEVICE_BUILT)
endif()
# The whole step on the device against the CPU, from the test problems' scenes.
if(MOTE_BUILD_APPS)
  mote_gtest(test_device_step device test_device_step.cpp)
  target_link_libraries(test_device_step PRIVATE mote_problems)
endif()
