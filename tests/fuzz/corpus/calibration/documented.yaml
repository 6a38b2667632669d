version: 1
thermal:
  width_px: 640
  height_px: 512
  fx_px: 772.55
  fy_px: 772.55
  cx_px: 319.5
  cy_px: 255.5
thermal_from_radar:
  rotation: [[0, -1, 0], [0, 0, -1], [1, 0, 0]]
  translation_m: [0.0, 0.1, 0.0]
