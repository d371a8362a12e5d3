# mote_io: snapshot I/O (HDF5 in Phantom's HDF5 layout, Phantom native binary
# dumps). Independent of the rest of Mote; HDF5 stays a private dependency.
add_library(mote_io STATIC
  src/snapshot.cpp
  src/hdf5.cpp
  src/phantom.cpp
)
add_library(mote::io ALIAS mote_io)

target_compile_features(mote_io PUBLIC cxx_std_17)
target_include_directories(mote_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>
)

if(NOT HDF5_FOUND)
  find_package(HDF5 REQUIRED COMPONENTS C)
endif()
if(TARGET hdf5::hdf5)
  target_link_libraries(mote_io PRIVATE hdf5::hdf5)
else()
  target_include_directories(mote_io PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(mote_io PRIVATE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
  target_link_libraries(mote_io PRIVATE ${HDF5_C_LIBRARIES})
endif()

if(TARGET mote_flags)
  target_link_libraries(mote_io PRIVATE $<BUILD_INTERFACE:mote_flags>)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(mote_io PRIVATE -Wall -Wextra)
endif()

set_target_properties(mote_io PROPERTIES EXPORT_NAME io OUTPUT_NAME mote_io)
