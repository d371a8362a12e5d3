# End-to-end tests of the app binaries (label "app") and bit-reproducibility across backends and
# restarts (label "validation"). Included from tests/CMakeLists.txt after find_package(GTest) and
# include(GoogleTest):  include(${CMAKE_CURRENT_SOURCE_DIR}/apps.cmake)
if(NOT TARGET mote_problems OR NOT TARGET mote-sod OR NOT TARGET mote-box OR NOT TARGET mote-study
   OR NOT TARGET mote-dustywave-study)
  return()  # apps not built (MOTE_BUILD_APPS=OFF)
endif()

set(_mote_app_bins
  MOTE_SOD_BIN="$<TARGET_FILE:mote-sod>"
  MOTE_SOUNDWAVE_BIN="$<TARGET_FILE:mote-soundwave>"
  MOTE_SEDOV_BIN="$<TARGET_FILE:mote-sedov>"
  MOTE_BOX_BIN="$<TARGET_FILE:mote-box>"
  MOTE_STUDY_BIN="$<TARGET_FILE:mote-study>"
  MOTE_DUSTYWAVE_STUDY_BIN="$<TARGET_FILE:mote-dustywave-study>"
  MOTE_ORSZAGTANG_BIN="$<TARGET_FILE:mote-orszagtang>")

add_executable(test_apps ${CMAKE_CURRENT_LIST_DIR}/test_apps.cpp)
target_include_directories(test_apps PRIVATE ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(test_apps PRIVATE GTest::gtest GTest::gtest_main mote_problems mote_flags)
target_compile_definitions(test_apps PRIVATE ${_mote_app_bins}
  MOTE_TEST_SCENES="${CMAKE_CURRENT_LIST_DIR}/scenes")
add_dependencies(test_apps mote-sod mote-soundwave mote-sedov mote-box mote-orszagtang mote-study mote-dustywave-study)
gtest_discover_tests(test_apps DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)

add_executable(test_reproducible ${CMAKE_CURRENT_LIST_DIR}/test_reproducible.cpp)
target_include_directories(test_reproducible PRIVATE ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(test_reproducible PRIVATE GTest::gtest GTest::gtest_main mote_problems mote_flags)
target_compile_definitions(test_reproducible PRIVATE ${_mote_app_bins})
add_dependencies(test_reproducible mote-sod mote-box mote-orszagtang)
# OMP_WAIT_POLICY=passive: with as many OpenMP threads as cores on a loaded machine (parallel ctest,
# shared CI), libgomp's spinning barriers slowed the openmp_x2 cases from 25 ms to 15-20 s.
# The results are the same bits either way.
gtest_discover_tests(test_reproducible DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS validation ENVIRONMENT OMP_WAIT_POLICY=passive)
unset(_mote_app_bins)
