# Stereo event simulator and digital twins (issue 4): spline motion, procedural textures, planar
# scenes, ray casting, ESIM/v2e event generation, twin presets and output. Paths relative to
# src/events.
list(APPEND TSB_EVENTS_SIM_SRCS
  sim/spline.cpp
  sim/texture.cpp
  sim/scene.cpp
  sim/renderer.cpp
  sim/camera_rays.cpp
  sim/event_simulator.cpp)
list(APPEND TSB_EVENTS_SIM_SRCS sim/twin.cpp)
# The twin presets find ../shared/data by default (overridable by TwinOptions::data_dir or
# $TSB_SHARED_DATA_DIR).
set_source_files_properties(sim/twin.cpp PROPERTIES COMPILE_DEFINITIONS "TSB_SHARED_DATA_DIR=\"${TSB_SHARED_DATA_DIR}\"")
