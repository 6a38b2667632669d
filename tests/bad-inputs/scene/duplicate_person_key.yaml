# position_m given twice for one person.
version: 1
name: duplicate_person_key
frames: 1
people:
  - model: humanoid
    action: stand
    position_m: [5, 0, 0]
    position_m: [6, 0, 0]
