# A thermal camera with a 200 degree horizontal field of view is not a pinhole camera.
version: 1
name: thermal_fov_200
frames: 1
sensors:
  thermal:
    width_px: 640
    height_px: 512
    hfov_deg: 200
