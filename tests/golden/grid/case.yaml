description: >-
  The grid layout (the paper's Fig. 5): columns are frames 0 and 2 of two scenes (a person
  walking past a machine, a person standing before a wall), rows are the modalities, each
  column captioned from the scene tags; small panels to keep the image small.
scenes: [scene.yaml, scene_stand.yaml]
frames: [0, 2]
output: grid
panel_width: 160
panel_height: 128
tolerance: {threshold: 0, max_fraction: 0}
