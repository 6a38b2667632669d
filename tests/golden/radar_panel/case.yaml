description: >-
  The radar panel of frame 2: the radar points projected into the camera view as discs
  coloured by power over a fixed dB range, with the colour bar, 320x256.
scene: scene.yaml
frames: 3
frame: 2
seed: 11
output: radar_panel
panel_width: 320
panel_height: 256
tolerance: {threshold: 0, max_fraction: 0}
