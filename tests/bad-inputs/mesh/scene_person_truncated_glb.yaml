# A valid scene whose person model is a truncated rigged glTF binary beside it.
version: 1
name: scene_person_truncated_glb
frames: 1
people:
  - model: person_truncated.glb
    action: stand
    position_m: [6, 0, 0]
