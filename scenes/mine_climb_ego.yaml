# Mine drift, the rig creeps forward at 0.5 m/s: a miner climbs a ladder on a rock
# ledge at 12 m, a dummy stands at 9 m.
version: 1
name: mine_climb_ego
seed: 105
frames: 40
frame_rate_hz: 10
tags: {environment: mine, motion: ego-motion, visibility: clear, action: climb}

world:
  - mesh: assets/environments/mine.glb
    material: rock
  - mesh: assets/primitives/box.obj        # rock ledge the ladder leans on
    material: rock
    transform: {position_m: [12, 2.2, 0], scale: [3, 0.6, 2.5]}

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
  - model: humanoid
    height_m: 1.75
    action: climb
    phase_s: 0.0
    heading_deg: 90
    path:
      - {t_s: 0, position_m: [12, 1.6, 0]}
      - {t_s: 6, position_m: [12, 1.6, 1.2]}
  - {model: humanoid, kind: dummy, height_m: 1.8, action: stand, position_m: [9, -1.0, 0], heading_deg: 180}
