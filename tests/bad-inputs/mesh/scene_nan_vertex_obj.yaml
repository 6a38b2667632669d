# A valid scene whose only world mesh is the malformed nan_vertex.obj beside it.
version: 1
name: scene_nan_vertex_obj
frames: 1
world:
  - mesh: nan_vertex.obj
    material: concrete
