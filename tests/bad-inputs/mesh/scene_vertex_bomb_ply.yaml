# A valid scene whose only world mesh is the malformed vertex_bomb.ply beside it.
version: 1
name: scene_vertex_bomb_ply
frames: 1
world:
  - mesh: vertex_bomb.ply
    material: concrete
