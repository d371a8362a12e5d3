# backends/: the Serial, Threads (std::thread pool) and OpenMP runners behind the parallel patterns,
# selected at build time by MOTE_ENABLE_* and at run time by --backend; a CUDA compile-only check.
set(MOTE_HAVE_OPENMP ${MOTE_ENABLE_OPENMP})
set(MOTE_HAVE_THREADS ${MOTE_ENABLE_THREADS})
set(MOTE_HAVE_SIMD ${MOTE_ENABLE_SIMD})
# std::experimental::simd is trusted only once it has been seen to work: cmake/simd_probe.cpp runs
# the pair loops' masked operations with this build's compiler and flags against the same sums
# done lane by lane, and a toolchain that gets them wrong builds the scalar loops instead, with a
# warning (clang 14 with libstdc++ 12 on an AVX-512 CPU leaves every masked assignment undone:
# the hydro forces came out zero).
if(MOTE_HAVE_SIMD)
  set(_mote_probe_flags -std=c++17 -O2)
  if(MOTE_NATIVE)
    list(APPEND _mote_probe_flags -march=native)
  endif()
  try_run(_mote_simd_ran _mote_simd_built ${CMAKE_CURRENT_BINARY_DIR}/simd_probe
          ${PROJECT_SOURCE_DIR}/cmake/simd_probe.cpp
          COMPILE_DEFINITIONS ${_mote_probe_flags})
  if(NOT _mote_simd_built OR NOT "${_mote_simd_ran}" STREQUAL "0")
    if(_mote_simd_built)
      set(_mote_why "it compiles but its masked operations give wrong lanes (cmake/simd_probe.cpp exited ${_mote_simd_ran})")
    else()
      set(_mote_why "cmake/simd_probe.cpp does not compile")
    endif()
    message(WARNING "MOTE_ENABLE_SIMD: std::experimental::simd is not usable with ${CMAKE_CXX_COMPILER_ID} "
                    "${CMAKE_CXX_COMPILER_VERSION} and these flags: ${_mote_why}. The pair loops are built scalar.")
    set(MOTE_HAVE_SIMD OFF)
  else()
    message(STATUS "MOTE_ENABLE_SIMD: std::experimental::simd passes cmake/simd_probe.cpp")
  endif()
endif()
set(MOTE_HAVE_DEVICE OFF)
if(MOTE_ENABLE_CUDA OR MOTE_ENABLE_HIP OR MOTE_DEVICE_EMULATION)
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
set(_mote_device_sources cuda/runtime.cu cuda/patterns.cu cuda/neighbours.cu cuda/fields.cu
    ${CMAKE_SOURCE_DIR}/physics/cuda/loops.cu ${CMAKE_SOURCE_DIR}/physics/cuda/loops_1d.cu
    ${CMAKE_SOURCE_DIR}/physics/cuda/loops_2d.cu ${CMAKE_SOURCE_DIR}/physics/cuda/loops_3d.cu
    ${CMAKE_SOURCE_DIR}/physics/cuda/loops_1d_wendland.cu ${CMAKE_SOURCE_DIR}/physics/cuda/loops_2d_wendland.cu
    ${CMAKE_SOURCE_DIR}/physics/cuda/loops_3d_wendland.cu)
if(MOTE_ENABLE_CUDA)
  add_library(mote_device STATIC ${_mote_device_sources} src/device_fields.cpp src/device_neighbours.cpp src/device_runtime.cpp)
  target_link_libraries(mote_device PUBLIC CUDA::cudart)
  target_compile_options(mote_device PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall,-Wextra>)
elseif(MOTE_ENABLE_HIP)
  # The same sources through hipcc, one object each (custom commands: CMake's HIP language wants a
  # ROCm installation layout that Debian's packages do not have), linked with the host code by
  # the usual C++ linker against the HIP runtime. The device code is all in these objects (no
  # relocatable device code), so no device link step is needed.
  find_library(MOTE_HIP_RUNTIME amdhip64 REQUIRED)
  set(_hip_objs)
  set(_hip_arch_flags)
  foreach(_a IN LISTS MOTE_HIP_ARCH)
    list(APPEND _hip_arch_flags --offload-arch=${_a})
  endforeach()
  file(GLOB _hip_deps CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/include/mote/backends/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/include/mote/backends/*.cuh
       ${CMAKE_SOURCE_DIR}/core/include/mote/core/*.hpp ${CMAKE_SOURCE_DIR}/physics/cuda/*.cuh
       ${CMAKE_SOURCE_DIR}/physics/include/mote/physics/*.hpp ${CMAKE_SOURCE_DIR}/physics/include/mote/physics/*/*.hpp)
  foreach(_src IN LISTS _mote_device_sources)
    get_filename_component(_abs ${_src} ABSOLUTE)
    get_filename_component(_name ${_src} NAME_WE)  # the sources' names are unique
    set(_obj ${CMAKE_CURRENT_BINARY_DIR}/hip/${_name}.o)
    # HIP's __dadd_rn and __dmul_rn are the plain operators, which clang fuses by default: the list's
    # pair tests (device_list_passes.hpp) round as the host's only without contraction
    set(_contract)
    if(_name STREQUAL "neighbours")
      set(_contract -ffp-contract=off)
    endif()
    add_custom_command(
      OUTPUT ${_obj}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/hip
      COMMAND ${MOTE_HIP_COMPILER} -x hip -std=c++17 -O3 -fPIC -Wall -Wextra ${_contract} ${_hip_arch_flags}
              -I${CMAKE_SOURCE_DIR}/core/include -I${CMAKE_SOURCE_DIR}/physics/include
              -I${CMAKE_CURRENT_SOURCE_DIR}/include -I${CMAKE_CURRENT_BINARY_DIR}/include
              $<$<BOOL:${MOTE_USE_FLOAT}>:-DMOTE_USE_FLOAT> -c ${_abs} -o ${_obj}
      DEPENDS ${_abs} ${_hip_deps}
      COMMENT "hipcc: ${_src} for ${MOTE_HIP_ARCH}"
      VERBATIM)
    list(APPEND _hip_objs ${_obj})
  endforeach()
  set_source_files_properties(${_hip_objs} PROPERTIES EXTERNAL_OBJECT TRUE GENERATED TRUE)
  add_library(mote_device STATIC ${_hip_objs} src/device_fields.cpp src/device_neighbours.cpp src/device_runtime.cpp)
  target_link_libraries(mote_device PUBLIC ${MOTE_HIP_RUNTIME} PRIVATE $<BUILD_INTERFACE:mote_flags>)
elseif(MOTE_DEVICE_EMULATION)
  add_library(mote_device STATIC src/device_host.cpp src/device_fields.cpp src/device_neighbours.cpp src/device_runtime.cpp)
  target_link_libraries(mote_device PUBLIC mote_core PRIVATE $<BUILD_INTERFACE:mote_flags>)
else()
  add_library(mote_device STATIC src/device_stub.cpp)
  target_link_libraries(mote_device PRIVATE $<BUILD_INTERFACE:mote_flags>)
endif()
add_library(mote::device ALIAS mote_device)
# the list's pair tests round as the host build's (core/src/neighbours.cpp); this matters where the
# bodies run on the host (the emulation), and costs nothing where they are kernels
set_source_files_properties(src/device_neighbours.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(mote_device PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/core/include>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/physics/include>)
if(MOTE_USE_FLOAT)
  target_compile_definitions(mote_device PUBLIC MOTE_USE_FLOAT)
endif()
