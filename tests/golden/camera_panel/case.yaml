description: >-
  The colour camera panel (render/ PanelRenderer::camera_panel) of frame 2: the lit yard,
  the machine and the walking person, 320x256.
scene: scene.yaml
frames: 3
frame: 2
seed: 11
output: camera_panel
panel_width: 320
panel_height: 256
tolerance: {threshold: 0, max_fraction: 0}
