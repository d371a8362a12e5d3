# A separate project that uses an installed Mote through find_package(mote): the check that the
# installed headers, libraries and moteConfig.cmake (with its dependencies) are complete.
# Run by the ctest test consumer_find_package (tests/consumer.cmake -> run_consumer.cmake).
cmake_minimum_required(VERSION 3.20)
project(mote_consumer LANGUAGES CXX)   # CXX only on purpose: moteConfig.cmake must cope

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mote 0.1 REQUIRED COMPONENTS core physics)
message(STATUS "mote ${mote_VERSION} from ${mote_DIR}: components ${mote_COMPONENTS}, "
               "OpenMP ${mote_WITH_OPENMP}, float ${mote_USE_FLOAT}")

add_executable(mote_consumer main.cpp extras.cpp)
target_link_libraries(mote_consumer PRIVATE mote::physics)
# The optional libraries, where the installation carries them: their static link
# dependencies (HDF5, toml++) must come from moteConfig.cmake.
foreach(_comp IN ITEMS config io exact)
  if(TARGET mote::${_comp})
    string(TOUPPER ${_comp} _up)
    target_link_libraries(mote_consumer PRIVATE mote::${_comp})
    target_compile_definitions(mote_consumer PRIVATE MOTE_CONSUMER_HAVE_${_up}=1)
  endif()
endforeach()

enable_testing()
add_test(NAME mote_consumer COMMAND mote_consumer)
