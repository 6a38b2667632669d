# expect-line: 10
# expect: people[0].action: 'walk' is not a clip of sydney.md2 (it has: stand, run, attack
version: 1
name: bad_md2_action
frames: 2
people:
  - model: /usr/share/assimp/models/MD2/sydney.md2
    scale: 0.032
    position_m: [10, 0, 0.78]
    action: walk
