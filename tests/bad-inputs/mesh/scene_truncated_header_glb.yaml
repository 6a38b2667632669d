# A valid scene whose only world mesh is the malformed truncated_header.glb beside it.
version: 1
name: scene_truncated_header_glb
frames: 1
world:
  - mesh: truncated_header.glb
    material: concrete
