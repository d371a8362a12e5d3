# apps/: the shared driver (common/), the test problems (problems/) and one thin binary per problem.
add_library(mote_app STATIC common/src/app.cpp common/src/snapshot_io.cpp common/src/dust_auto.cpp)
add_library(mote::app ALIAS mote_app)
target_include_directories(mote_app PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common/include>)
target_link_libraries(mote_app PUBLIC mote_physics mote_config mote_io PRIVATE $<BUILD_INTERFACE:mote_flags>)
target_compile_definitions(mote_app PRIVATE MOTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_library(mote_problems STATIC problems/src/sod.cpp problems/src/soundwave.cpp problems/src/sedov.cpp problems/src/box.cpp problems/src/dusty.cpp problems/src/disc.cpp problems/src/mhd.cpp)
target_include_directories(mote_problems PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/problems/include>)
target_link_libraries(mote_problems PUBLIC mote_app mote_exact PRIVATE $<BUILD_INTERFACE:mote_flags>)

# The binaries (MOTE_BUILD_APPS); the libraries above are built for the benchmark too.
if(NOT MOTE_BUILD_APPS)
  return()
endif()
foreach(app sod soundwave sedov box dustywave dustydiffuse dustybox dustyshock dustysettle dustydisc alfvenwave orszagtang divblob briowu mhdwave rotor)
  add_executable(mote-${app} ${app}/main.cpp)
  target_link_libraries(mote-${app} PRIVATE mote_problems mote_flags)
endforeach()

add_executable(mote-dustywave-study dustywave_study/main.cpp)
target_link_libraries(mote-dustywave-study PRIVATE mote_problems mote_flags)

# mote-study: the speed/accuracy study driver (library for the tests, thin main).
add_library(mote_study STATIC study/src/study.cpp)
target_include_directories(mote_study PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/study/include>)
target_link_libraries(mote_study PUBLIC mote_problems PRIVATE $<BUILD_INTERFACE:mote_flags>)
add_executable(mote-study study/main.cpp)
target_link_libraries(mote-study PRIVATE mote_study mote_flags)
target_compile_definitions(mote-study PRIVATE MOTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MOTE_BINARY_DIR="${PROJECT_BINARY_DIR}")
