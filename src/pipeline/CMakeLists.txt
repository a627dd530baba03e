# configs/ is compiled into the binary (EmbeddedConfigs) so presets work from any directory.
file(GLOB_RECURSE TSB_CONFIG_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/*.yaml)
set(TSB_EMBEDDED_CONFIGS ${CMAKE_BINARY_DIR}/generated/embedded_configs.cpp)
add_custom_command(
  OUTPUT ${TSB_EMBEDDED_CONFIGS}
  COMMAND ${CMAKE_COMMAND} -DCONFIG_DIR=${CMAKE_SOURCE_DIR}/configs -DOUT=${TSB_EMBEDDED_CONFIGS}
          -P ${CMAKE_SOURCE_DIR}/scripts/embed_configs.cmake
  DEPENDS ${TSB_CONFIG_FILES} ${CMAKE_SOURCE_DIR}/scripts/embed_configs.cmake
  COMMENT "Embedding configs/*.yaml")
tsb_add_layer(pipeline
  SRCS estimator.cpp ops_count.cpp presets.cpp run_options.cpp runner.cpp ${TSB_EMBEDDED_CONFIGS}
  DEPS tsb::trigger)
