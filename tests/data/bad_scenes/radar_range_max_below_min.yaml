# expect-line: 13
# expect: sensors.radar.range_max_m: must exceed range_min_m
version: 1
name: bad_radar_range
frames: 2
world:
  - mesh: assets/primitives/box.obj
sensors:
  radar:
    preset: hugin-a3
    mount: {position_m: [0, 0, 1.6]}
    range_min_m: 10
    range_max_m: 5
