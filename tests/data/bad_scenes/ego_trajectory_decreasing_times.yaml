# expect-line: 11
# expect: ego.trajectory[1].t_s: times must increase
version: 1
name: bad_ego_times
frames: 2
world:
  - mesh: assets/primitives/box.obj
ego:
  trajectory:
    - {t_s: 3.0, position_m: [0, 0, 0]}
    - {t_s: 1.0, position_m: [4, 0, 0]}
