# Installation of Mote's libraries and headers, and the CMake package `mote`:
#
#   find_package(mote 0.1 REQUIRED [COMPONENTS core config io physics exact])
#   target_link_libraries(app PRIVATE mote::physics)
#
# Layout under the prefix: include/mote/..., lib/libmote_*.a, lib/cmake/mote/{moteConfig,
# moteConfigVersion,moteTargets}.cmake. Only the libraries defined in this build are installed
# (io and exact are optional subprojects).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MOTE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/mote"
    CACHE STRING "Where moteConfig.cmake is installed, relative to the prefix")
mark_as_advanced(MOTE_INSTALL_CMAKEDIR)

# Library targets and their exported names (mote_<x> -> mote::<x>).
set(_mote_install_targets "")
set(_mote_components "")
foreach(_lib IN ITEMS core device config io physics exact)
  if(TARGET mote_${_lib})
    set_target_properties(mote_${_lib} PROPERTIES EXPORT_NAME ${_lib})
    list(APPEND _mote_install_targets mote_${_lib})
    list(APPEND _mote_components ${_lib})
  endif()
endforeach()

install(TARGETS ${_mote_install_targets}
  EXPORT moteTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT mote_development
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT mote_runtime
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT mote_runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Public headers: every include/ tree of the installed libraries, plus the generated
# build_config.hpp (which backends this build carries). Templates (*.in) are not installed.
set(_mote_header_dirs
  ${PROJECT_SOURCE_DIR}/core/include
  ${PROJECT_SOURCE_DIR}/backends/include
  ${PROJECT_BINARY_DIR}/backends/include)
if(TARGET mote_config)
  list(APPEND _mote_header_dirs ${PROJECT_SOURCE_DIR}/core/config/include)
endif()
if(TARGET mote_io)
  list(APPEND _mote_header_dirs ${PROJECT_SOURCE_DIR}/core/io/include)
endif()
if(TARGET mote_physics)
  list(APPEND _mote_header_dirs ${PROJECT_SOURCE_DIR}/physics/include)
endif()
if(TARGET mote_exact)
  list(APPEND _mote_header_dirs ${PROJECT_SOURCE_DIR}/physics/exact/include)
endif()
foreach(_dir IN LISTS _mote_header_dirs)
  if(IS_DIRECTORY "${_dir}")
    install(DIRECTORY "${_dir}/"
      DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
      COMPONENT mote_development
      FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h" PATTERN "*.inl")
  endif()
endforeach()

install(EXPORT moteTargets
  NAMESPACE mote::
  FILE moteTargets.cmake
  DESTINATION ${MOTE_INSTALL_CMAKEDIR}
  COMPONENT mote_development)

# Values recorded in moteConfig.cmake (the dependencies the static libraries carry).
set(MOTE_CONFIG_WITH_OPENMP OFF)
if(MOTE_ENABLE_OPENMP)
  set(MOTE_CONFIG_WITH_OPENMP ON)
endif()
set(MOTE_CONFIG_WITH_THREADS OFF)
if(MOTE_ENABLE_THREADS)
  set(MOTE_CONFIG_WITH_THREADS ON)
endif()
set(MOTE_CONFIG_WITH_CUDA OFF)
if(MOTE_ENABLE_CUDA)
  set(MOTE_CONFIG_WITH_CUDA ON)
endif()
set(MOTE_CONFIG_USE_FLOAT OFF)
if(MOTE_USE_FLOAT)
  set(MOTE_CONFIG_USE_FLOAT ON)
endif()
set(MOTE_CONFIG_WITH_HDF5 OFF)
if(TARGET mote_io)
  set(MOTE_CONFIG_WITH_HDF5 ON)
endif()
set(MOTE_CONFIG_WITH_TOMLPP OFF)
if(TARGET mote_config)
  set(MOTE_CONFIG_WITH_TOMLPP ON)
endif()
set(MOTE_CONFIG_COMPONENTS "${_mote_components}")

configure_package_config_file(
  ${CMAKE_CURRENT_LIST_DIR}/moteConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/moteConfig.cmake
  INSTALL_DESTINATION ${MOTE_INSTALL_CMAKEDIR})
# 0.x: minor versions may break the interface.
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/cmake/moteConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/cmake/moteConfig.cmake
  ${PROJECT_BINARY_DIR}/cmake/moteConfigVersion.cmake
  DESTINATION ${MOTE_INSTALL_CMAKEDIR}
  COMPONENT mote_development)

unset(_mote_install_targets)
unset(_mote_components)
unset(_mote_header_dirs)
