# A valid scene whose only world mesh is the malformed truncated_bin.glb beside it.
version: 1
name: scene_truncated_bin_glb
frames: 1
world:
  - mesh: truncated_bin.glb
    material: concrete
