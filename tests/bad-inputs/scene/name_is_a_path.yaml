# name names folders: a path in it must be refused.
version: 1
name: ../../escape
frames: 1
