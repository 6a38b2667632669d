# Ego-motion: the rig drives into the car wash at 0-5 m/s (its trajectory's end point at 6 s
# sets the speed) while a worker walks across the bay at 14 m.
version: 1
base: ../carwash_walk_ego.yaml
frames: 12
vary:
  - key: ego.trajectory[1].position_m[0]
    values: [0, 6, 12, 18, 24, 30]
    shown: [0, 1, 2, 3, 4, 5]
    label: ego_speed_mps
