# The ego trajectory is a mapping, not a list of poses.
version: 1
name: ego_not_list
frames: 1
ego:
  trajectory: {t_s: 0, position_m: [0, 0, 0]}
