# Crowding: one to six people in the mine drift (the first N of six_people_mine.yaml's).
version: 1
base: six_people_mine.yaml
frames: 12
vary:
  - key: people
    take: [1, 2, 3, 4, 5, 6]
    label: people
