#!/usr/bin/env python3
"""Read a postgrasp recording with readers outside the project: Python's `mcap`
and the official Foxglove schemas (`foxglove-schemas-protobuf`, both from PyPI).

    python tools/mcap_check.py RUN.mcap LINK [LINK ...] [--meshes N]

Checks that the first `/robot_geometry` update draws every LINK named (at least
one primitive each, locked to the link's frame), with exactly N entities drawn
from triangle lists when `--meshes N` is given, and that the first `/tf`
message is one tree rooted at `world` (each frame one parent, every frame
reaching `world`). Exits 1 with a message naming what is wrong.
"""

import sys

from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate
from mcap.reader import make_reader


def first(reader, topic, cls):
    for schema, channel, message in reader.iter_messages(topics=[topic]):
        if schema.name != cls.DESCRIPTOR.full_name:
            sys.exit(f"{topic}: schema {schema.name}, not {cls.DESCRIPTOR.full_name}")
        out = cls()
        out.ParseFromString(message.data)
        return out
    sys.exit(f"no message on {topic}")


def main(argv):
    meshes = None
    if "--meshes" in argv:
        i = argv.index("--meshes")
        meshes = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2 :]
    path, links = argv[0], argv[1:]
    with open(path, "rb") as f:
        geometry = first(make_reader(f), "/robot_geometry", SceneUpdate)
    with open(path, "rb") as f:
        tf = first(make_reader(f), "/tf", FrameTransforms)

    drawn = {}
    for e in geometry.entities:
        n = len(e.cubes) + len(e.cylinders) + len(e.spheres) + len(e.triangles) + len(e.models)
        if not e.frame_locked:
            sys.exit(f"/robot_geometry: entity {e.id} is not locked to its frame")
        drawn[e.frame_id] = drawn.get(e.frame_id, 0) + n
    missing = [l for l in links if drawn.get(l, 0) == 0]
    if missing:
        sys.exit(f"/robot_geometry: no primitive for {', '.join(missing)}")
    with_meshes = sum(1 for e in geometry.entities if e.triangles)
    if meshes is not None and with_meshes != meshes:
        sys.exit(f"/robot_geometry: {with_meshes} entities drawn from meshes, expected {meshes}")

    parent = {}
    for t in tf.transforms:
        if t.child_frame_id in parent:
            sys.exit(f"/tf: {t.child_frame_id} has two parents")
        parent[t.child_frame_id] = t.parent_frame_id
    for frame in list(parent) + list(drawn):
        f, steps = frame, 0
        while f != "world":
            if f not in parent or steps > len(parent):
                sys.exit(f"/tf: {frame} does not reach world")
            f, steps = parent[f], steps + 1
    print(
        f"{path}: {len(links)} links drawn ({with_meshes} from meshes), "
        f"/tf one tree of {len(parent)} frames rooted at world"
    )


if __name__ == "__main__":
    main(sys.argv[1:])
