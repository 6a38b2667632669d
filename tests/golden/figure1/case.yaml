description: >-
  The end-to-end strip on top of the data goldens: the figure1 layout of frame 2 (camera,
  thermal, radar, mask panels in a row, as the paper's Fig. 1), 320x256 panels.
scene: scene.yaml
frames: 3
frame: 2
seed: 11
output: figure1
panel_width: 320
panel_height: 256
tolerance: {threshold: 0, max_fraction: 0}
