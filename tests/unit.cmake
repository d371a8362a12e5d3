# Unit tests of the kernel layer and the hydro loops (one executable, every test body run on every
# enabled execution space). Included from tests/CMakeLists.txt after find_package(GTest) and
# include(GoogleTest); each test becomes its own ctest entry labelled "unit".
add_executable(mote_unit_tests
  ${CMAKE_CURRENT_LIST_DIR}/test_parallel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_kernels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_neighbours.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_density_force.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_dust_drag.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_list_check.cpp)
target_include_directories(mote_unit_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(mote_unit_tests PRIVATE mote::physics GTest::gtest GTest::gtest_main)
if(TARGET mote_flags)
  target_link_libraries(mote_unit_tests PRIVATE mote_flags)
endif()
gtest_discover_tests(mote_unit_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS unit ENVIRONMENT OMP_WAIT_POLICY=passive)
