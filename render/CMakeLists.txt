# Figure rendering: the off-screen GL context (OSMesa, only in gl/osmesa_context.cpp), the canvas,
# colormaps, frame folders, panels and strip layouts. Never includes sim/: it renders what is
# on disk. render/golden/ is its own target (radar4d_golden).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)

add_library(radar4d_render
  gl/gl_context.cpp
  gl/osmesa_context.cpp
  gl/gl_functions.cpp
  gl/canvas.cpp
  colormap.cpp
  image_ops.cpp
  text.cpp
  projection.cpp
  frame_folder.cpp
  panels.cpp
  layouts.cpp
  metric_plot.cpp
)
target_link_libraries(radar4d_render
  PUBLIC radar4d_core radar4d_infer opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs PkgConfig::OSMesa yaml-cpp nlohmann_json::nlohmann_json)
