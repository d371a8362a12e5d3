# backends/: the Serial, Threads (std::thread pool) and OpenMP runners behind the parallel patterns,
# selected at build time by MOTE_ENABLE_* and at run time by --backend; a CUDA compile-only check.
set(MOTE_HAVE_OPENMP ${MOTE_ENABLE_OPENMP})
set(MOTE_HAVE_THREADS ${MOTE_ENABLE_THREADS})
set(MOTE_HAVE_SIMD ${MOTE_ENABLE_SIMD})
set(MOTE_HAVE_DEVICE OFF)
if(MOTE_ENABLE_CUDA OR MOTE_DEVICE_EMULATION)
  set(MOTE_HAVE_DEVICE ON)
endif()
configure_file(include/mote/backends/build_config.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/mote/backends/build_config.hpp)
target_include_directories(mote_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_sources(mote_core PRIVATE src/thread_pool.cpp)
if(MOTE_ENABLE_OPENMP)
  target_link_libraries(mote_core PUBLIC OpenMP::OpenMP_CXX)
endif()

if(MOTE_ENABLE_CUDA_CHECK)
  # Compiles the density loop body for the device with nvcc: proof that loop bodies are
  # device-clean (no virtual calls, allocation or exceptions). Nothing runs on a GPU here.
  set(_cu_obj ${CMAKE_CURRENT_BINARY_DIR}/density_check.o)
  add_custom_command(
    OUTPUT ${_cu_obj}
    COMMAND ${MOTE_CUDA_COMPILER} -std=c++17 -arch=sm_90 -c
            ${CMAKE_CURRENT_SOURCE_DIR}/cuda/density_check.cu -o ${_cu_obj}
            -I${CMAKE_SOURCE_DIR}/core/include -I${CMAKE_SOURCE_DIR}/physics/include
            -I${CMAKE_CURRENT_SOURCE_DIR}/include -I${CMAKE_CURRENT_BINARY_DIR}/include
            $<$<BOOL:${MOTE_USE_FLOAT}>:-DMOTE_USE_FLOAT>
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cuda/density_check.cu
            ${CMAKE_SOURCE_DIR}/physics/include/mote/physics/kernels.hpp
            ${CMAKE_SOURCE_DIR}/physics/include/mote/physics/hydro/density.hpp
            ${CMAKE_SOURCE_DIR}/physics/include/mote/physics/hydro/force.hpp
            ${CMAKE_SOURCE_DIR}/physics/include/mote/physics/mhd/force.hpp
            ${CMAKE_SOURCE_DIR}/physics/include/mote/physics/mhd/params.hpp
            ${CMAKE_SOURCE_DIR}/core/include/mote/core/box.hpp
    COMMENT "nvcc: compiling the density, hydro force and MHD loop bodies for sm_90 (compile-only check)")
  add_custom_target(mote_cuda_check ALL DEPENDS ${_cu_obj})
endif()

# The device backend's runtime (memory space, sort, scan, reductions), or a stub that reports
# "no device" where it is not built. Device code includes only headers of core/ and physics/, so
# it takes their include paths rather than linking their (host) libraries.
if(MOTE_ENABLE_CUDA)
  add_library(mote_device STATIC cuda/runtime.cu cuda/patterns.cu cuda/neighbours.cu cuda/fields.cu src/device_fields.cpp ${CMAKE_SOURCE_DIR}/physics/cuda/loops.cu
              ${CMAKE_SOURCE_DIR}/physics/cuda/loops_1d.cu ${CMAKE_SOURCE_DIR}/physics/cuda/loops_2d.cu
              ${CMAKE_SOURCE_DIR}/physics/cuda/loops_3d.cu)
  target_link_libraries(mote_device PUBLIC CUDA::cudart)
  target_compile_options(mote_device PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall,-Wextra>)
elseif(MOTE_DEVICE_EMULATION)
  add_library(mote_device STATIC src/device_host.cpp src/device_fields.cpp)
  target_link_libraries(mote_device PUBLIC mote_core PRIVATE $<BUILD_INTERFACE:mote_flags>)
else()
  add_library(mote_device STATIC src/device_stub.cpp)
  target_link_libraries(mote_device PRIVATE $<BUILD_INTERFACE:mote_flags>)
endif()
add_library(mote::device ALIAS mote_device)
target_include_directories(mote_device PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/core/include>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/physics/include>)
if(MOTE_USE_FLOAT)
  target_compile_definitions(mote_device PUBLIC MOTE_USE_FLOAT)
endif()
