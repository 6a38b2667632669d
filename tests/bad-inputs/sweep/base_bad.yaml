# A base scene with broken YAML (the map value on line 7 is indented wrongly).
version: 1
name: base_bad
frames: 5
people:
  - model: humanoid
   action: stand
