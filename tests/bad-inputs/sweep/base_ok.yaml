# A valid base scene for the sweep cases (not itself a case).
version: 1
name: base_ok
frames: 5
people:
  - model: humanoid
    action: stand
    position_m: [8, 0, 0]
