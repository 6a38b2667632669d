#!/usr/bin/python3
"""Derives a malformed bag from a good one written by `radar4d simulate --rosbag` (a setup step
of the bag cases in ../cases.json; the good bag is the `rosbag` fixture, too big to commit):

    derive_bad_bag.py MODE GOOD.bag OUT.bag

MODE no_xyz: the radar clouds' x, y, z fields renamed u, v, w (a cloud without x/y/z);
MODE thermal_yuv: the thermal images' encoding set to yuv422 (an encoding that is not read).
Written with ROS 1's own Python rosbag (python3-rosbag), message classes from the bag itself."""
import sys

import rosbag


def main():
    mode, good, out = sys.argv[1:4]
    with rosbag.Bag(good) as src, rosbag.Bag(out, "w") as dst:
        for topic, msg, t in src.read_messages():
            if mode == "no_xyz" and topic == "/radar/points":
                for field in msg.fields:
                    field.name = {"x": "u", "y": "v", "z": "w"}.get(field.name, field.name)
            elif mode == "thermal_yuv" and topic == "/thermal/image_raw":
                msg.encoding = "yuv422"
            elif mode not in ("no_xyz", "thermal_yuv"):
                sys.exit(f"unknown mode {mode}")
            dst.write(topic, msg, t)
    return 0


if __name__ == "__main__":
    sys.exit(main())
