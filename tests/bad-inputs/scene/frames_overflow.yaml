# frames does not fit any integer type.
version: 1
frames: 99999999999999999999999
