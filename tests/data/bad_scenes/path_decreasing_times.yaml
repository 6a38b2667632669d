# expect-line: 13
# expect: people[0].path[2].t_s: times must increase
version: 1
name: bad_path_times
frames: 2
world:
  - mesh: assets/primitives/box.obj
people:
  - model: humanoid
    path:
      - {t_s: 0, position_m: [10, -2, 0]}
      - {t_s: 2, position_m: [10, 0, 0]}
      - {t_s: 1, position_m: [10, 2, 0]}
