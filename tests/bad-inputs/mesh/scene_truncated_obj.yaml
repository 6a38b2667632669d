# A valid scene whose only world mesh is the malformed truncated.obj beside it.
version: 1
name: scene_truncated_obj
frames: 1
world:
  - mesh: truncated.obj
    material: concrete
