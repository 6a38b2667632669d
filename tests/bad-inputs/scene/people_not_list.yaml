# people must be a list of people, not one mapping.
version: 1
name: people_not_list
frames: 1
people:
  model: humanoid
  action: stand
