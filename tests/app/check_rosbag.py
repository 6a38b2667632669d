#!/usr/bin/python3
"""Checks a bag written by `radar4d simulate --rosbag` against the PCD files and frame.json of the
same run, reading it with ROS 1's own Python rosbag (python3-rosbag), as a ROS user would:

    check_rosbag.py BAG SIMULATE_DIR --frames N --start SEC.NSEC

message counts and types per topic; per topic header stamps strictly increasing, equal to the
record times and to start + each frame's time_s; the PointCloud2 fields (names, order, types)
and every value equal to radar.pcd's; the images' encodings and sizes; CameraInfo equal to
frame.json's intrinsics; /tf_static latched with the rig, /tf the ego pose. Prints "ok ..." and
exits 0, or prints what differs and exits 1. Needs python3-rosbag and python3-numpy."""
import argparse
import json
import pathlib
import sys

import numpy as np
import rosbag

FAILURES = []


def check(condition, what):
    if not condition:
        FAILURES.append(what)
    return condition


def read_pcd(path):
    """A PCL-written PCD (binary or ascii) as a NumPy structured array with its field names."""
    raw = path.read_bytes()
    header = {}
    offset = 0
    while True:
        end = raw.index(b"\n", offset)
        line = raw[offset:end].decode()
        offset = end + 1
        if line.startswith("#") or not line.strip():
            continue
        key, *values = line.split()
        header[key] = values
        if key == "DATA":
            break
    kinds = {("F", "4"): "<f4", ("F", "8"): "<f8", ("U", "1"): "u1", ("U", "2"): "<u2", ("U", "4"): "<u4",
             ("I", "1"): "i1", ("I", "2"): "<i2", ("I", "4"): "<i4"}
    dtype = np.dtype([(name, kinds[(t, s)]) for name, t, s in zip(header["FIELDS"], header["TYPE"], header["SIZE"])])
    points = int(header["POINTS"][0])
    if header["DATA"][0] == "binary":
        return np.frombuffer(raw, dtype=dtype, count=points, offset=offset)
    rows = [line.split() for line in raw[offset:].decode().splitlines() if line.strip()]
    return np.array([tuple(float(v) for v in row) for row in rows], dtype=dtype)


POINTFIELD = {1: "i1", 2: "u1", 3: "<i2", 4: "<u2", 5: "<i4", 6: "<u4", 7: "<f4", 8: "<f8"}
EXPECTED_FIELDS = [("x", 7), ("y", 7), ("z", 7), ("range", 7), ("elevation", 7), ("azimuth", 7), ("power", 7),
                   ("doppler", 7), ("rcs", 7), ("label", 4), ("instance", 4)]


def cloud_array(msg):
    dtype = np.dtype({"names": [f.name for f in msg.fields], "formats": [POINTFIELD[f.datatype] for f in msg.fields],
                      "offsets": [f.offset for f in msg.fields], "itemsize": msg.point_step})
    return np.frombuffer(bytes(msg.data), dtype=dtype, count=msg.width * msg.height)


def ns(stamp):
    return stamp.secs * 1_000_000_000 + stamp.nsecs


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("bag")
    parser.add_argument("simulate_dir", type=pathlib.Path)
    parser.add_argument("--frames", type=int, required=True)
    parser.add_argument("--start", required=True, help="SEC.NSEC, nine digits")
    args = parser.parse_args()
    sec, nsec = args.start.split(".")
    start_ns = int(sec) * 1_000_000_000 + int(nsec)
    n = args.frames
    frames = [json.loads((args.simulate_dir / "frames" / f"{i:06d}" / "frame.json").read_text()) for i in range(n)]
    expected_stamps = [start_ns + round(f["time_s"] * 1e9) for f in frames]

    bag = rosbag.Bag(args.bag)
    info = bag.get_type_and_topic_info()
    expected_topics = {
        "/radar/points": ("sensor_msgs/PointCloud2", n),
        "/thermal/image_raw": ("sensor_msgs/Image", n),
        "/thermal/labels": ("sensor_msgs/Image", n),
        "/thermal/camera_info": ("sensor_msgs/CameraInfo", n),
        "/camera/image_raw": ("sensor_msgs/Image", n),
        "/camera/camera_info": ("sensor_msgs/CameraInfo", n),
        "/tf": ("tf2_msgs/TFMessage", n),
        "/tf_static": ("tf2_msgs/TFMessage", 1),
    }
    got = {t: (v.msg_type, v.message_count) for t, v in info.topics.items()}
    check(got == expected_topics, f"topics {got} != {expected_topics}")

    stamps = {t: [] for t in expected_topics}
    messages = {t: [] for t in expected_topics}
    for topic, msg, t in bag.read_messages():
        if topic == "/tf" or topic == "/tf_static":
            header_stamps = {ns(tr.header.stamp) for tr in msg.transforms}
            check(header_stamps == {t.to_nsec()}, f"{topic}: transform stamps {header_stamps} != record time {t.to_nsec()}")
        else:
            check(ns(msg.header.stamp) == t.to_nsec(), f"{topic}: header stamp {msg.header.stamp} != record time {t}")
        stamps[topic].append(t.to_nsec())
        messages[topic].append(msg)
    for topic, s in stamps.items():
        check(all(b > a for a, b in zip(s, s[1:])), f"{topic}: stamps not strictly increasing: {s}")
        if topic != "/tf_static":
            check(s == expected_stamps, f"{topic}: stamps {s} != start + time_s {expected_stamps}")
    check(stamps["/tf_static"] == [start_ns], f"/tf_static stamp {stamps['/tf_static']} != {start_ns}")

    # /tf_static is latched, as tf2_ros' static broadcaster publishes it.
    # (The connection headers are bytes in python3-rosbag.)
    latching = {c.topic: c.header.get("latching") for c in bag._connections.values()}
    check(latching.get("/tf_static") in ("1", b"1"), f"/tf_static latching = {latching.get('/tf_static')!r}")
    check(latching.get("/radar/points") in ("0", b"0"), f"/radar/points latching = {latching.get('/radar/points')!r}")

    # The radar clouds: our fields in the Sensrad driver's order, values equal to radar.pcd's.
    points_total = 0
    for i, msg in enumerate(messages["/radar/points"]):
        fields = [(f.name, f.datatype) for f in msg.fields]
        check(fields == EXPECTED_FIELDS, f"frame {i}: fields {fields}")
        check(all(f.count == 1 for f in msg.fields), f"frame {i}: field counts")
        check(msg.header.frame_id == "radar", f"frame {i}: cloud frame_id {msg.header.frame_id!r}")
        check(msg.height == 1 and msg.point_step == 40 and msg.row_step == 40 * msg.width and not msg.is_bigendian,
              f"frame {i}: cloud shape {msg.height}x{msg.width} step {msg.point_step}/{msg.row_step}")
        cloud = cloud_array(msg)
        pcd = read_pcd(args.simulate_dir / "frames" / f"{i:06d}" / "radar.pcd")
        check(len(cloud) == len(pcd) == frames[i]["radar"]["points"], f"frame {i}: {len(cloud)} points, PCD {len(pcd)}")
        for name, _ in EXPECTED_FIELDS:
            if len(cloud) == len(pcd):
                same = np.array_equal(cloud[name].view(cloud[name].dtype.newbyteorder("=")), pcd[name])
                check(same, f"frame {i}: field {name} differs from radar.pcd")
        points_total += len(cloud)

    # Images and camera info.
    for topic, encoding, frame_id, calib in (("/thermal/image_raw", "mono16", "thermal_optical_frame", "thermal"),
                                              ("/thermal/labels", "mono16", "thermal_optical_frame", "thermal"),
                                              ("/camera/image_raw", "rgb8", "camera_optical_frame", "camera")):
        k = frames[0]["calibration"][calib]["intrinsics"]
        channels = 3 if encoding == "rgb8" else 1
        depth = 2 if encoding == "mono16" else 1
        for i, msg in enumerate(messages[topic]):
            check(msg.encoding == encoding and msg.header.frame_id == frame_id, f"{topic} {i}: {msg.encoding} {msg.header.frame_id}")
            check((msg.width, msg.height) == (k["width_px"], k["height_px"]), f"{topic} {i}: {msg.width}x{msg.height}")
            check(msg.step == msg.width * channels * depth and len(msg.data) == msg.step * msg.height,
                  f"{topic} {i}: step {msg.step}, {len(msg.data)} bytes")
    for i, msg in enumerate(messages["/thermal/image_raw"]):
        kelvin = np.frombuffer(bytes(msg.data), dtype="<u2") * 0.01
        check(150 < kelvin.min() and kelvin.max() < 400, f"thermal {i}: {kelvin.min()}..{kelvin.max()} K")
    for topic, calib, frame_id in (("/thermal/camera_info", "thermal", "thermal_optical_frame"),
                                   ("/camera/camera_info", "camera", "camera_optical_frame")):
        k = frames[0]["calibration"][calib]["intrinsics"]
        for msg in messages[topic]:
            check(msg.header.frame_id == frame_id, f"{topic}: frame_id {msg.header.frame_id}")
            check(list(msg.K) == [k["fx_px"], 0, k["cx_px"], 0, k["fy_px"], k["cy_px"], 0, 0, 1], f"{topic}: K {msg.K}")
            check((msg.width, msg.height) == (k["width_px"], k["height_px"]), f"{topic}: size")

    # The rig on /tf_static and the ego pose on /tf, as frame.json has them.
    rig = {(tr.header.frame_id, tr.child_frame_id): tr.transform for tr in messages["/tf_static"][0].transforms}
    check(set(rig) == {("base_link", "radar"), ("base_link", "thermal_link"), ("thermal_link", "thermal_optical_frame"),
                       ("base_link", "camera_link"), ("camera_link", "camera_optical_frame")}, f"rig {sorted(rig)}")
    radar = rig.get(("base_link", "radar"))
    if radar:
        position = [radar.translation.x, radar.translation.y, radar.translation.z]
        check(np.allclose(position, frames[0]["calibration"]["body_from_radar"]["position_m"], atol=1e-12),
              f"base_link→radar {position}")
    for i, msg in enumerate(messages["/tf"]):
        (tr,) = msg.transforms
        check((tr.header.frame_id, tr.child_frame_id) == ("odom", "base_link"), f"/tf {i}: {tr.header.frame_id}→{tr.child_frame_id}")
        t = tr.transform.translation
        q = tr.transform.rotation
        pose = frames[i]["ego"]["world_from_body"]
        check(np.allclose([t.x, t.y, t.z], pose["position_m"], atol=1e-9), f"/tf {i}: position {t}")
        same_rotation = np.allclose([q.x, q.y, q.z, q.w], pose["quaternion_xyzw"], atol=1e-9) or \
            np.allclose([-q.x, -q.y, -q.z, -q.w], pose["quaternion_xyzw"], atol=1e-9)
        check(same_rotation, f"/tf {i}: rotation {q}")

    if FAILURES:
        print("\n".join(FAILURES[:40]))
        return 1
    print(f"ok {n} frames, {points_total} points, {sum(v.message_count for v in info.topics.values())} messages")
    return 0


if __name__ == "__main__":
    sys.exit(main())
