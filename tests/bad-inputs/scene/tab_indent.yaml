# A tab character indents the world list (YAML forbids tabs for indentation).
version: 1
name: tab_indent
frames: 1
world:
	- mesh: assets/primitives/box.obj
