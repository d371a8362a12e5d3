# physics/: kernels, hydrodynamics and the solver; exact solutions for the test problems.
add_library(mote_physics STATIC src/hydro_solver.cpp src/host_solver_1d.cpp src/host_solver_2d.cpp
  src/host_solver_3d.cpp src/device_solver.cpp)
add_library(mote::physics ALIAS mote_physics)
target_include_directories(mote_physics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(mote_physics PUBLIC mote_core mote_device PRIVATE $<BUILD_INTERFACE:mote_flags>)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/exact/CMakeLists.txt)
  add_subdirectory(exact)
endif()
