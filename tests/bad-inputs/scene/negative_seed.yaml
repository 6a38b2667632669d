# seed must be an unsigned integer.
version: 1
seed: -1
