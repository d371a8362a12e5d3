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
# The emulation compiles the device loops (instantiated in device_solver.cpp) without FMA
# contraction, the CPU's loops with it: the two then round differently, as a GPU's and the CPU's do
# (nvcc fuses multiply-adds where it chooses), so the device tests' tolerances are checked against
# a real difference of rounding rather than a bitwise copy of the CPU's arithmetic.
if(MOTE_DEVICE_EMULATION)
  set_source_files_properties(src/device_solver.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()
