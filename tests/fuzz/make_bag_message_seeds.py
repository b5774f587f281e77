#!/usr/bin/python3
"""Seeds of tests/fuzz/bag_message: each message of the seed bag (bag/corpus/small_indexed.bag,
written by fuzz_make_seeds with the project's BagWriter) as the harness reads it: one byte for
the topic's kind (BagTopicKind: 0 radar, 1 odometry, 2 tf, 3 map), then the serialized message.
Also the same bag rewritten with bz2-compressed chunks (bag/corpus/small_bz2.bag), a layout
`rosbag record --bz2` writes and BagReader reads. Read and written with Debian's python3-rosbag
(raw). Run by `scripts/fuzz --seeds`.

    /usr/bin/python3 tests/fuzz/make_bag_message_seeds.py TESTS_FUZZ_DIR
"""
import os
import sys

import rosbag

KINDS = {"/omniradar_node/radar_raw": 0, "/odom": 1, "/tf": 2, "/map": 3}


def main():
    root = sys.argv[1]
    out = os.path.join(root, "bag_message", "corpus")
    os.makedirs(out, exist_ok=True)
    seen = set()
    with rosbag.Bag(os.path.join(root, "bag", "corpus", "small_indexed.bag")) as bag:
        for topic, raw, _ in bag.read_messages(raw=True):
            kind = KINDS[topic]
            if kind in seen:
                continue
            seen.add(kind)
            with open(os.path.join(out, "kind%d_%s" % (kind, topic.strip("/").replace("/", "_"))), "wb") as f:
                f.write(bytes([kind]) + raw[1])
    with rosbag.Bag(os.path.join(root, "bag", "corpus", "small_indexed.bag")) as bag, \
            rosbag.Bag(os.path.join(root, "bag", "corpus", "small_bz2.bag"), "w", compression="bz2") as out_bag:
        for topic, raw, t in bag.read_messages(raw=True):
            out_bag.write(topic, raw, t, raw=True)
    if len(seen) != 4:
        sys.exit("make_bag_message_seeds: the seed bag lacks a topic")


main()
