version: 1
thermal:
  width_px: 320
  height_px: 256
  fx_px: 400
  fy_px: 410.5
  cx_px: 160
  cy_px: 128.25
thermal_from_radar:
  rotation: [[0.0, -1.0, 0.0], [-0.25881904510252074, 0.0, -0.96592582628906831], [0.96592582628906831, 0.0, -0.25881904510252074]]
  translation_m: [-0.05, 0.12, 0.03]
