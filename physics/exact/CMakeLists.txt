# mote_exact: exact and similarity solutions of the test problems (Riemann, sound wave, Sedov,
# DUSTYBOX, DUSTYWAVE, DUSTYSHOCK, DUSTYDIFFUSE) and error-norm helpers. Pure double-precision
# host code with no dependencies.
add_library(mote_exact STATIC
  src/riemann.cpp
  src/soundwave.cpp
  src/sedov.cpp
  src/dustybox.cpp
  src/dustywave.cpp
  src/dustydiffuse.cpp)
add_library(mote::exact ALIAS mote_exact)
target_include_directories(mote_exact PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(mote_exact PUBLIC cxx_std_17)
target_compile_options(mote_exact PRIVATE -Wall -Wextra)
set_target_properties(mote_exact PROPERTIES POSITION_INDEPENDENT_CODE ON)
