# The base scene of the sweep fuzz target (fuzz_sweep.cpp writes it beside every input): small,
# valid, with every part a sweep key path reaches in the seeds (people, particles, ego).
version: 1
name: fuzz_base
seed: 3
frames: 4
frame_rate_hz: 10
tags: {environment: mine, motion: ego-motion, visibility: dust, action: stand}

world:
  - mesh: assets/environments/mine.glb
    material: rock

ego:
  trajectory:
    - {t_s: 0.0, position_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    - {t_s: 4.0, position_m: [2, 0, 0], rpy_deg: [0, 0, 0]}

sensors:
  radar:
    preset: hugin-a3
    mount: {position_m: [0.5, 0, 1.5], rpy_deg: [0, 0, 0]}

particles:
  - {type: dust, box_m: {min: [3, -6, 0], max: [12, 6, 4]}, density: 1.0}

people:
  - {model: humanoid, height_m: 1.75, action: stand, position_m: [10, -0.3, 0], heading_deg: 180}
  - {model: humanoid, height_m: 1.6, action: walk, position_m: [14, 1.0, 0], heading_deg: 90}
