# A valid scene whose only world mesh is the malformed not_a_mesh.glb beside it.
version: 1
name: scene_not_a_mesh_glb
frames: 1
world:
  - mesh: not_a_mesh.glb
    material: concrete
