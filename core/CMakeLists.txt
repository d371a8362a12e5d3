# core/: the kernel layer's concepts (execution spaces, parallel patterns, fields, neighbour search)
# plus the scene (config) and snapshot (io) libraries.
add_library(mote_core STATIC
  src/execution_space.cpp
  src/fields.cpp
  src/neighbours.cpp)
add_library(mote::core ALIAS mote_core)
target_include_directories(mote_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mote_core PUBLIC Threads::Threads PRIVATE $<BUILD_INTERFACE:mote_flags>)
if(MOTE_USE_FLOAT)
  target_compile_definitions(mote_core PUBLIC MOTE_USE_FLOAT)
endif()
target_compile_options(mote_core PUBLIC $<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)
# The list's distances with every multiply and add rounded on its own (no FMA contraction), the
# arithmetic the device build reproduces (backends/cuda/neighbours.cu), so both give the same list.
set_source_files_properties(src/neighbours.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/config/CMakeLists.txt)
  add_subdirectory(config)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
