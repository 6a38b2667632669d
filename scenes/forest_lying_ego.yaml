# Forest, the rig drives slowly along the trail: a rescue dummy lies on its back at 14 m
# and a person lies face down at 20 m.
version: 1
name: forest_lying_ego
seed: 404
frames: 40
frame_rate_hz: 10
tags: {environment: forest, motion: ego-motion, visibility: clear, action: lie}

world:
  - mesh: assets/environments/forest.glb
    material: ground

ego:
  trajectory:
    - {t_s: 0.0, position_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    - {t_s: 6.0, position_m: [3, 0, 0], rpy_deg: [0, 0, 0]}

sensors:
  radar:
    preset: hugin-a3
    mount: {position_m: [0.5, 0, 1.5], rpy_deg: [0, 0, 0]}
  thermal:
    width_px: 640
    height_px: 512
    hfov_deg: 45
    mount: {position_m: [0.5, 0.05, 1.45]}
  camera:
    width_px: 640
    height_px: 512
    hfov_deg: 60
    mount: {position_m: [0.5, -0.05, 1.45]}

people:
  - {model: humanoid, kind: dummy, height_m: 1.8, action: lie, position_m: [14, 0.4, 0], heading_deg: 100}
  - {model: humanoid, height_m: 1.7, action: lie_prone, position_m: [20, -0.6, 0], heading_deg: 30}
