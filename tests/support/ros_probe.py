#!/usr/bin/python3
"""A ROS 1 client for the node tests (tests/e2e/test_ros_node.cpp), on Debian's rospy.

    ros_probe.py md5s OCTOMAP_MSGS_DIR
        prints {"octomap_msgs/Octomap": md5, ...} as genmsg computes them from the shipped files
    ros_probe.py capture OUT_PREFIX [--settle S] [--newer-than T] [--timeout T]
        waits for a ~status sent after T (UNIX seconds) + 1.5 s whose frames_processed has not
        changed for S seconds (default 2) and whose map_version is the published one, then reads
        the latched map topics and writes OUT_PREFIX.json (frames, occupied grid cells, cloud points, status),
        OUT_PREFIX_topic.bin (octomap_binary's data from the topic) and OUT_PREFIX_service.bin (the
        same from the octomap_binary service, octomap_msgs/GetOctomap)
    ros_probe.py detections OUT.json [--timeout T]
        subscribes /octo_server/detections, prints "detections: connected" once the node's publisher
        is connected, and on SIGINT / SIGTERM (or after T s) writes OUT.json: messages, frames, the
        fields, and every point [x, y, z, intensity]
    ros_probe.py drive [--speed V]
        publishes /odom (odom -> base_footprint) at 50 Hz stamped with the host clock: a robot driving
        along x at V m/s (default 0.2) from x = 0, until SIGINT / SIGTERM
    ros_probe.py clear_bbx MINX MINY MINZ MAXX MAXY MAXZ
        calls /octo_server/clear_bbx (octomap_msgs/BoundingBoxQuery); prints the call's UNIX time

octomap_msgs is not in Debian: its classes are made with genpy from the project's .msg/.srv files
(octo_server/ros/octomap_msgs), and their MD5s are checked against the node's.
"""

import json
import os
import signal
import struct
import sys
import time

import genmsg
import genmsg.msg_loader
import genpy.dynamic
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Header

HERE = os.path.dirname(os.path.abspath(__file__))
MSGS = os.path.join(HERE, "..", "..", "octo_server", "ros", "octomap_msgs")
SEARCH = {
    "octomap_msgs": [os.path.join(MSGS, "msg")],
    "std_msgs": ["/usr/share/std_msgs/msg"],
    "geometry_msgs": ["/usr/share/geometry_msgs/msg"],
}


def load(kind, name):
    ctx = genmsg.MsgContext.create_default()
    path = os.path.join(MSGS, kind, name + "." + kind)
    full = "octomap_msgs/" + name
    if kind == "msg":
        spec = genmsg.msg_loader.load_msg_from_file(ctx, path, full)
    else:
        spec = genmsg.msg_loader.load_srv_from_file(ctx, path, full)
    genmsg.msg_loader.load_depends(ctx, spec, SEARCH)
    return ctx, spec


def md5s():
    out = {}
    ctx, spec = load("msg", "Octomap")
    out["octomap_msgs/Octomap"] = genmsg.compute_md5(ctx, spec)
    for name in ("GetOctomap", "BoundingBoxQuery"):
        ctx, spec = load("srv", name)
        out["octomap_msgs/" + name] = genmsg.compute_md5(ctx, spec)
    return out


def full_text(ctx, spec):
    return genmsg.compute_full_text(ctx, spec)


def octomap_class():
    ctx, spec = load("msg", "Octomap")
    return genpy.dynamic.generate_dynamic("octomap_msgs/Octomap", full_text(ctx, spec))["octomap_msgs/Octomap"]


def service_class(name):
    """A rospy service class for octomap_msgs/NAME, its request and response made by genpy."""
    ctx, spec = load("srv", name)
    req = genpy.dynamic.generate_dynamic("octomap_msgs/%sRequest" % name, full_text(ctx, spec.request))
    res = genpy.dynamic.generate_dynamic("octomap_msgs/%sResponse" % name, full_text(ctx, spec.response))
    md5 = genmsg.compute_md5(ctx, spec)
    req_cls = req["octomap_msgs/%sRequest" % name]
    res_cls = res["octomap_msgs/%sResponse" % name]
    req_cls._md5sum = md5  # rospy sends the service's MD5 with the request class
    res_cls._md5sum = md5

    class Srv(object):
        _type = "octomap_msgs/" + name
        _md5sum = md5
        _request_class = req_cls
        _response_class = res_cls

    return Srv


def cloud_points(msg):
    names = [f.name for f in msg.fields]
    assert names[:4] == ["x", "y", "z", "intensity"], names
    pts = []
    for i in range(msg.width * msg.height):
        pts.append(list(struct.unpack_from("<ffff", msg.data, i * msg.point_step)))
    return pts


def grid_cells(msg):
    info = msg.info
    occupied = []
    free = 0
    for iy in range(info.height):
        for ix in range(info.width):
            v = msg.data[iy * info.width + ix]
            if v == 100:
                occupied.append([info.origin.position.x + (ix + 0.5) * info.resolution,
                                 info.origin.position.y + (iy + 0.5) * info.resolution])
            elif v == 0:
                free += 1
    return occupied, free


def capture(prefix, settle_s, newer_than, timeout_s):
    rospy.init_node("octo_probe", anonymous=True, disable_signals=True)
    Octomap = octomap_class()
    status = {"values": None, "changed": time.time(), "processed": None, "at": 0.0}

    def on_status(msg):
        values = {kv.key: kv.value for kv in msg.status[0].values}
        if values.get("frames_processed") != status["processed"]:
            status["processed"] = values.get("frames_processed")
            status["changed"] = time.time()
        status["values"] = values
        status["message"] = msg.status[0].message
        status["at"] = time.time()

    rospy.Subscriber("/octo_server/status", DiagnosticArray, on_status)
    end = time.time() + timeout_s

    def settled():
        v = status["values"]
        return (v is not None and status["at"] > newer_than + 1.5 and time.time() - status["changed"] >= settle_s
                and v.get("map_version") == v.get("published_version"))

    while not settled():
        if time.time() > end:
            sys.exit("ros_probe: timed out waiting for a settled ~status: %s" % status["values"])
        time.sleep(0.1)
    # The map no longer changes and its version is published: the latched topics hold it.
    latest = {}

    def keep(name):
        def cb(msg):
            latest[name] = msg
        return cb

    rospy.Subscriber("/projected_map", OccupancyGrid, keep("grid"))
    rospy.Subscriber("/octomap_point_cloud_centers", PointCloud2, keep("cloud"))
    rospy.Subscriber("/octomap_binary", Octomap, keep("binary"))
    while any(k not in latest for k in ("grid", "cloud", "binary")):
        if time.time() > end:
            sys.exit("ros_probe: timed out waiting for the latched map topics: got %s" % sorted(latest))
        time.sleep(0.1)
    grid, cloud, binary = (latest[k] for k in ("grid", "cloud", "binary"))
    occupied, free = grid_cells(grid)
    srv = rospy.ServiceProxy("/octomap_binary", service_class("GetOctomap"))
    srv.wait_for_service(timeout=30)
    answer = srv()
    out = {
        "grid_frame": grid.header.frame_id,
        "cloud_frame": cloud.header.frame_id,
        "binary_frame": binary.header.frame_id,
        "binary_id": binary.id,
        "binary_resolution": binary.resolution,
        "binary_is_binary": binary.binary,
        "service_frame": answer.map.header.frame_id,
        "grid_resolution": grid.info.resolution,
        "grid_width": grid.info.width,
        "grid_height": grid.info.height,
        "grid_occupied": occupied,
        "grid_free": free,
        "cloud": cloud_points(cloud),
        "status": status["values"],
        "status_message": status.get("message", ""),
    }
    with open(prefix + ".json", "w") as f:
        json.dump(out, f)
    with open(prefix + "_topic.bin", "wb") as f:
        f.write(as_bytes(binary.data))
    with open(prefix + "_service.bin", "wb") as f:
        f.write(as_bytes(answer.map.data))


def as_bytes(data):
    """int8[] as genpy gives it (a list of ints or bytes) as raw bytes."""
    if isinstance(data, (bytes, bytearray)):
        return bytes(data)
    return struct.pack("<%db" % len(data), *data)


def clear_bbx(values):
    rospy.init_node("octo_probe", anonymous=True, disable_signals=True)
    Srv = service_class("BoundingBoxQuery")
    proxy = rospy.ServiceProxy("/octo_server/clear_bbx", Srv)
    proxy.wait_for_service(timeout=30)
    req = Srv._request_class()
    req.min.x, req.min.y, req.min.z, req.max.x, req.max.y, req.max.z = values
    t = time.time()
    proxy(req)
    print("%.6f" % t)


def detections(out_path, timeout_s):
    rospy.init_node("octo_probe", anonymous=True, disable_signals=True)
    got = {"messages": 0, "frames": [], "fields": [], "points": [], "stamps": []}
    stop = {"now": False}

    def on_cloud(msg):
        got["messages"] += 1
        if msg.header.frame_id not in got["frames"]:
            got["frames"].append(msg.header.frame_id)
        names = [f.name for f in msg.fields]
        if names not in got["fields"]:
            got["fields"].append(names)
        got["stamps"].append(msg.header.stamp.to_sec())
        got["points"].extend(cloud_points(msg))

    def on_signal(signum, frame):
        stop["now"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    sub = rospy.Subscriber("/octo_server/detections", PointCloud2, on_cloud, queue_size=10000)
    end = time.time() + timeout_s
    while sub.get_num_connections() == 0 and not stop["now"] and time.time() < end:
        time.sleep(0.05)
    print("detections: connected", flush=True)
    while not stop["now"] and time.time() < end:
        time.sleep(0.05)
    sub.unregister()
    with open(out_path + ".tmp", "w") as f:
        json.dump(got, f)
    os.replace(out_path + ".tmp", out_path)


def drive(speed):
    from nav_msgs.msg import Odometry
    rospy.init_node("octo_probe_drive", anonymous=True, disable_signals=True)
    stop = {"now": False}

    def on_signal(signum, frame):
        stop["now"] = True

    signal.signal(signal.SIGINT, on_signal)
    signal.signal(signal.SIGTERM, on_signal)
    pub = rospy.Publisher("/odom", Odometry, queue_size=100)
    t0 = time.time()
    n = 0
    print("drive: publishing /odom", flush=True)
    while not stop["now"]:
        m = Odometry()
        now = rospy.Time.now()
        m.header.stamp = now
        m.header.frame_id = "odom"
        m.child_frame_id = "base_footprint"
        m.pose.pose.position.x = speed * (now.to_sec() - t0)
        m.pose.pose.orientation.w = 1.0
        m.twist.twist.linear.x = speed
        pub.publish(m)
        n += 1
        time.sleep(0.02)
    print("drive: %d messages" % n, flush=True)


def main(argv):
    if len(argv) >= 2 and argv[1] == "md5s":
        print(json.dumps(md5s()))
    elif len(argv) >= 3 and argv[1] == "capture":
        opts = {"--settle": 2.0, "--newer-than": 0.0, "--timeout": 300.0}
        rest = argv[3:]
        for i in range(0, len(rest), 2):
            opts[rest[i]] = float(rest[i + 1])
        capture(argv[2], opts["--settle"], opts["--newer-than"], opts["--timeout"])
    elif len(argv) >= 3 and argv[1] == "detections":
        timeout = float(argv[4]) if len(argv) >= 5 and argv[3] == "--timeout" else 600.0
        detections(argv[2], timeout)
    elif len(argv) >= 2 and argv[1] == "drive":
        drive(float(argv[3]) if len(argv) >= 4 and argv[2] == "--speed" else 0.2)
    elif len(argv) == 8 and argv[1] == "clear_bbx":
        clear_bbx([float(v) for v in argv[2:8]])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
