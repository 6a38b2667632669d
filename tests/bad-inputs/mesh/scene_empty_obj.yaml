# A valid scene whose only world mesh is the malformed empty.obj beside it.
version: 1
name: scene_empty_obj
frames: 1
world:
  - mesh: empty.obj
    material: concrete
