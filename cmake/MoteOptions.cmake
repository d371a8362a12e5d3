# Build options of Mote. Every option is prefixed MOTE_.
option(MOTE_ENABLE_OPENMP  "Build the OpenMP(+SIMD) CPU backend" ON)
option(MOTE_ENABLE_THREADS "Build the std::thread pool CPU backend" ON)
option(MOTE_ENABLE_SIMD    "Use std::experimental::simd in CPU pair loops (scalar path otherwise)" ON)
option(MOTE_USE_FLOAT      "Single precision particle fields (double by default)" OFF)
option(MOTE_NATIVE         "Compile for the build machine's CPU (-march=native)" ON)
# The test suite runs in a float build too: a bound float cannot meet is given for each precision
# (test::by_precision in tests/harness.hpp), and a problem float cannot resolve (linear waves of
# amplitude 1e-4) skips there with the reason.
option(MOTE_BUILD_TESTS    "Build the test suite" ON)
option(MOTE_BUILD_APPS     "Build the apps" ON)
option(MOTE_BUILD_BENCH    "Build mote-bench" ON)

# CUDA: a compile-only target (no GPU is needed) whenever nvcc is found.
set(MOTE_CUDA_COMPILER "/usr/local/cuda/bin/nvcc" CACHE FILEPATH "nvcc used for the CUDA compile check")
if(EXISTS "${MOTE_CUDA_COMPILER}")
  set(_mote_cuda_default ON)
else()
  set(_mote_cuda_default OFF)
endif()
option(MOTE_ENABLE_CUDA_CHECK "Compile the device loop bodies with nvcc (compile only)" ${_mote_cuda_default})
# The device backend (memory space, patterns, the loop bodies of physics/cuda/loops.cu) built with
# nvcc; without a GPU its tests skip. Architectures: CMAKE_CUDA_ARCHITECTURES (default 90, H100).
# It is written for double precision (its neighbour list and reductions), so a float build
# (MOTE_USE_FLOAT) has it off by default and refuses it below.
if(MOTE_USE_FLOAT)
  set(_mote_cuda_default OFF)
endif()
option(MOTE_ENABLE_CUDA "Build the CUDA device backend" ${_mote_cuda_default})
# The device API emulated on the host (backends/src/device_host.cpp): runs the device step and the
# device tests without a GPU, to check their logic (serial, measures nothing). Needs CUDA off.
option(MOTE_DEVICE_EMULATION "Emulate the device backend on the host (tests without a GPU)" OFF)
if(MOTE_DEVICE_EMULATION AND MOTE_ENABLE_CUDA)
  message(FATAL_ERROR "MOTE_DEVICE_EMULATION needs MOTE_ENABLE_CUDA=OFF (the emulation replaces the CUDA backend)")
endif()
# HIP: the same device sources (backends/cuda/*.cu, physics/cuda/*.cu) compiled by hipcc for AMD
# GPUs (Debian: hipcc, libamdhip64-dev, librocprim-dev); one device backend per build, so it needs
# CUDA and the emulation off. At run time it is the same backend, --backend cuda.
option(MOTE_ENABLE_HIP "Build the device backend with hipcc (AMD GPUs) from the CUDA sources" OFF)
set(MOTE_HIP_COMPILER "/usr/bin/hipcc" CACHE FILEPATH "hipcc used for the HIP device backend")
set(MOTE_HIP_ARCH "gfx90a" CACHE STRING "AMD GPU architectures of the HIP build (--offload-arch, ;-separated)")
if(MOTE_ENABLE_HIP AND (MOTE_ENABLE_CUDA OR MOTE_DEVICE_EMULATION))
  message(FATAL_ERROR "MOTE_ENABLE_HIP needs MOTE_ENABLE_CUDA=OFF and MOTE_DEVICE_EMULATION=OFF (one device backend per build)")
endif()
if(MOTE_ENABLE_HIP AND NOT EXISTS "${MOTE_HIP_COMPILER}")
  message(FATAL_ERROR "MOTE_ENABLE_HIP: MOTE_HIP_COMPILER '${MOTE_HIP_COMPILER}' does not exist (apt-get install hipcc libamdhip64-dev librocprim-dev)")
endif()
if(MOTE_USE_FLOAT AND (MOTE_ENABLE_CUDA OR MOTE_ENABLE_HIP OR MOTE_DEVICE_EMULATION))
  message(FATAL_ERROR "MOTE_USE_FLOAT=ON needs MOTE_ENABLE_CUDA, MOTE_ENABLE_HIP and MOTE_DEVICE_EMULATION OFF "
                      "(the device backend is written for double precision; a float build runs on the CPU backends)")
endif()
if(MOTE_ENABLE_CUDA)
  if(NOT CMAKE_CUDA_COMPILER)
    set(CMAKE_CUDA_COMPILER "${MOTE_CUDA_COMPILER}")
  endif()
  if(NOT CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90)
  endif()
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
  set(CMAKE_CUDA_STANDARD 17)
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
endif()

# Warning and optimisation flags applied to Mote's own targets.
add_library(mote_flags INTERFACE)
add_library(mote::flags ALIAS mote_flags)
target_compile_options(mote_flags INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -fno-math-errno>
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:${MOTE_NATIVE}>>:-march=native>)
if(MOTE_USE_FLOAT)
  target_compile_definitions(mote_flags INTERFACE MOTE_USE_FLOAT)
endif()
