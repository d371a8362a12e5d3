# The installed package works: `cmake --install` this build into a scratch prefix, then
# configure, build and run tests/consumer (find_package(mote)) against it.
# Included from tests/CMakeLists.txt:  include(${CMAKE_CURRENT_SOURCE_DIR}/consumer.cmake)
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DMOTE_BINARY_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_LIST_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_find_package
    -DCONFIG=$<CONFIG>
    -DGENERATOR=${CMAKE_GENERATOR}
    -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DC_COMPILER=${CMAKE_C_COMPILER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_LIST_DIR}/consumer/run_consumer.cmake)
# Installs the whole build, so it runs after every target is built (ctest runs after the build);
# RESOURCE_LOCK keeps two runs of it from sharing the scratch prefix.
set_tests_properties(consumer_find_package PROPERTIES
  LABELS install
  TIMEOUT 900
  RESOURCE_LOCK mote_consumer_prefix)
