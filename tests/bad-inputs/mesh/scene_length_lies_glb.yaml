# A valid scene whose only world mesh is the malformed length_lies.glb beside it.
version: 1
name: scene_length_lies_glb
frames: 1
world:
  - mesh: length_lies.glb
    material: concrete
