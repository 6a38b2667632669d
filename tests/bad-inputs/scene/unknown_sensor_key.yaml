# hfov instead of hfov_deg: unknown keys are errors.
version: 1
name: unknown_sensor_key
frames: 1
sensors:
  thermal:
    width_px: 640
    height_px: 512
    hfov: 45
