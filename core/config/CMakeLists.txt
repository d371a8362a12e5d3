# mote_config: scene files (TOML) checked against a typed key schema, key=value
# overrides from the command line, and the command-line parser shared by the apps.
add_library(mote_config STATIC
  src/schema.cpp
  src/scene.cpp
  src/cli.cpp
  src/format.cpp)
add_library(mote::config ALIAS mote_config)
target_include_directories(mote_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(mote_config PUBLIC cxx_std_17)
# toml++ is an implementation detail (only src/ includes it), hence PRIVATE.
target_link_libraries(mote_config PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(mote_config PRIVATE -Wall -Wextra)
set_target_properties(mote_config PROPERTIES EXPORT_NAME config)
