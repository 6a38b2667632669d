# expect-line: 10
# expect: sensors.radar.preset: unknown preset 'hugin-b9'
version: 1
name: bad_radar_preset
frames: 2
world:
  - mesh: assets/primitives/box.obj
sensors:
  radar:
    preset: hugin-b9
