# Regenerates the committed meshes under assets/: build, then run `radar4d_make_assets assets/`.
add_executable(radar4d_make_assets make_assets.cpp)
