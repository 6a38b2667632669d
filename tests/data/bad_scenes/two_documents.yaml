# expect-line: 8
# expect: holds one YAML document
version: 1
name: two_docs
world:
  - mesh: assets/primitives/box.obj
---
version: 1
