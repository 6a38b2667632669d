# A valid scene whose only world mesh is the malformed truncated.ply beside it.
version: 1
name: scene_truncated_ply
frames: 1
world:
  - mesh: truncated.ply
    material: concrete
