# Ego-motion: the rig drives into the mine drift at 0-5 m/s (its trajectory's end point at 6 s
# sets the speed) towards a miner standing at 14 m (who is 8 m away after 12 frames at 5 m/s).
version: 1
base: ego_mine.yaml
frames: 12
vary:
  - key: ego.trajectory[1].position_m[0]
    values: [0, 6, 12, 18, 24, 30]
    shown: [0, 1, 2, 3, 4, 5]
    label: ego_speed_mps
