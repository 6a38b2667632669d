# A valid scene whose only world mesh is the malformed accessor_out_of_range.gltf beside it.
version: 1
name: scene_accessor_out_of_range_gltf
frames: 1
world:
  - mesh: accessor_out_of_range.gltf
    material: concrete
