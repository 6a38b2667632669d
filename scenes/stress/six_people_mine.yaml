# Base scene of people_count.yaml: six people in the clear mine drift, 8-19 m from the rig.
version: 1
name: six_people_mine
seed: 107
frames: 40
frame_rate_hz: 10
tags: {environment: mine, motion: stationary, visibility: clear, action: group}
world:
  - mesh: assets/environments/mine.glb
    material: rock
ego:
  trajectory:
    - {t_s: 0.0, position_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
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
  - {model: humanoid, height_m: 1.75, action: stand, position_m: [10, -0.3, 0], heading_deg: 180}
  - {model: humanoid, height_m: 1.68, action: walk, position_m: [13, 1.2, 0], heading_deg: 200}
  - {model: humanoid, height_m: 1.82, action: crouch, position_m: [8, 1.5, 0], heading_deg: 150}
  - {model: humanoid, height_m: 1.72, action: stand, position_m: [16, -1.2, 0], heading_deg: 170}
  - {model: humanoid, height_m: 1.78, action: lie, position_m: [12, -1.5, 0], heading_deg: 90}
  - {model: humanoid, height_m: 1.70, action: stand, position_m: [19, 0.6, 0], heading_deg: 190}
