# A valid scene whose only world mesh is the malformed index_out_of_range.obj beside it.
version: 1
name: scene_index_out_of_range_obj
frames: 1
world:
  - mesh: index_out_of_range.obj
    material: concrete
