# render/: the GL context and canvas (exact pixels), colormaps, projection, frame folders,
# panels and layouts; and the `radar4d render` command. The golden harness has its own folder
# (golden/, added by tests/CMakeLists.txt).
radar4d_add_test(test_render_gl SOURCES gl/test_gl_context.cpp gl/test_canvas.cpp LIBS radar4d_render opencv_core)
radar4d_add_test(test_render SOURCES test_colormap.cpp test_projection.cpp test_frame_folder.cpp test_panels.cpp
  LIBS radar4d_render radar4d_infer opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
radar4d_add_test(test_render_cli SOURCES test_render_cli.cpp LIBS radar4d_infer opencv_core opencv_imgcodecs)
add_dependencies(test_render_cli radar4d)
