"""Export a :mod:`mmlab.viz.scene` scene as meshcat viewer commands.

meshcat's viewer (``main.min.js``) takes plain objects through
``viewer.handle_command``: ``set_object`` with a three.js JSON object (format
4.5) and ``set_transform`` / ``set_property``.  Everything lives under the
``/meshcat`` root.  Frames stay as [x, y, z, qw, qx, qy, qz] rows; the page
turns a row into the 4x4 matrix of ``set_transform`` when it shows that frame.
"""
from __future__ import annotations

import re

import numpy as np

ROOT = "/meshcat"


def _matrix_column_major(origin):
    m = np.eye(4)
    m[:3, 3] = origin
    return m.T.reshape(-1).tolist()


def _local_matrix(obj):
    """An object's own transform: a given column-major ``matrix``, or a translation to ``origin``."""
    if "matrix" in obj:
        return [float(v) for v in obj["matrix"]]
    return _matrix_column_major(obj.get("origin", [0.0, 0.0, 0.0]))


def _material(uuid, obj, line=False):
    material = {"uuid": uuid, "type": "LineBasicMaterial" if line else "MeshLambertMaterial",
                "color": int(obj["color"])}
    if obj.get("opacity", 1.0) < 1.0:
        material.update({"transparent": True, "opacity": float(obj["opacity"]), "depthWrite": False})
    return material


def object_command(obj):
    """The ``set_object`` command for one scene object."""
    key = obj["path"].replace("/", "-")
    geometry_id, material_id, object_id = "geometry-" + key, "material-" + key, "object-" + key
    if obj["shape"] == "box":
        lx, ly, lz = (float(v) for v in obj["size"])
        geometry = {"uuid": geometry_id, "type": "BoxGeometry", "width": lx, "height": ly, "depth": lz}
        three_object = {"uuid": object_id, "type": "Mesh", "geometry": geometry_id, "material": material_id,
                        "matrix": _local_matrix(obj)}
        material = _material(material_id, obj)
    elif obj["shape"] == "sphere":
        geometry = {"uuid": geometry_id, "type": "SphereGeometry", "radius": float(obj["radius"]),
                    "widthSegments": 20, "heightSegments": 14}
        three_object = {"uuid": object_id, "type": "Mesh", "geometry": geometry_id, "material": material_id,
                        "matrix": _local_matrix(obj)}
        material = _material(material_id, obj)
    elif obj["shape"] == "line":
        flat = np.asarray(obj["points"], dtype=float).reshape(-1).tolist()
        geometry = {"uuid": geometry_id, "type": "BufferGeometry",
                    "data": {"attributes": {"position": {"itemSize": 3, "type": "Float32Array",
                                                         "array": flat, "normalized": False}}}}
        three_object = {"uuid": object_id, "type": "Line", "geometry": geometry_id, "material": material_id}
        material = _material(material_id, obj, line=True)
    else:
        raise ValueError("scene object {}: unknown shape {!r}".format(obj["path"], obj["shape"]))
    return {"type": "set_object", "path": ROOT + "/" + obj["path"],
            "object": {"metadata": {"version": 4.5, "type": "Object"},
                       "geometries": [geometry], "materials": [material], "object": three_object}}


def _robot_name(prefix):
    """A robot's name in the text: "" (the only robot), "leader", "robot0" -> "robot 0" (the top-down view's)."""
    return re.sub(r"^robot(\d+)$", r"robot \1", prefix)


def describe_nodes(scene):
    """Which moving nodes the 3D view's text alternative reads out, by the scene's node names (:mod:`.scene`).

    {"robots": [{"name", "base": meshcat path, "hand": {"node": meshcat path, "offset": [x, y, z] m in that
    node's frame} or None}], "reference": meshcat path of the reference robot's "ghost" or None, "payload":
    meshcat path of the carried beam or plate or None, "follow": the node "Follow the robot" keeps in the middle
    (the payload of a team, else the first robot's base)}.  A base node is ``base`` or ``<name>_base``; the hand
    is the end effector: frame 3's origin (node ``link3``) of the mobile manipulator, the gripper object's origin
    on ``<name>_link_b`` of a planar one.

    >>> scene = {"objects": [{"path": "leader_link_b/gripper", "origin": [0.4, 0.0, 0.0]}],
    ...          "frames": {"poses": {"leader_base": [], "leader_link_b": [], "beam": []}}}
    >>> d = describe_nodes(scene)
    >>> d["robots"], d["follow"]
    ([{'name': 'leader', 'base': '/meshcat/leader_base', 'hand': {'node': '/meshcat/leader_link_b', \
'offset': [0.4, 0.0, 0.0]}}], '/meshcat/beam')
    """
    nodes = list(scene["frames"]["poses"])
    grippers = {obj["path"].rsplit("/", 1)[0]: obj for obj in scene["objects"]
                if obj["path"].endswith("/gripper")}
    robots = []
    for node in nodes:
        if node != "base" and not node.endswith("_base"):
            continue
        prefix = "" if node == "base" else node[:-len("_base")]
        hand = None
        if prefix == "" and "link3" in nodes:
            hand = {"node": ROOT + "/link3", "offset": [0.0, 0.0, 0.0]}
        elif prefix + "_link_b" in grippers and prefix + "_link_b" in nodes:
            origin = grippers[prefix + "_link_b"].get("origin", [0.0, 0.0, 0.0])
            hand = {"node": ROOT + "/" + prefix + "_link_b", "offset": [float(v) for v in origin]}
        robots.append({"name": _robot_name(prefix), "base": ROOT + "/" + node, "hand": hand})
    payload = ROOT + "/beam" if "beam" in nodes else None
    reference = ROOT + "/reference_robot" if "reference_robot" in nodes else None
    follow = payload or (robots[0]["base"] if robots else None)
    return {"robots": robots, "reference": reference, "payload": payload, "follow": follow}


def scene_to_meshcat(scene):
    """{"setup": [commands], "view": the scene's camera {"target", "position"} [m], "describe":
    :func:`describe_nodes`, "frames": {"t", "paths": {meshcat path: rows}}}.

    The page aims the camera itself (lab/views/meshcat_view.js): it fits the scene's bounds over the whole run,
    seen along the scene's camera direction (from ``view["target"]`` towards ``view["position"]``).  meshcat's
    orbit controls look at their target as a three.js world point, so moving the camera's parent node
    (/Cameras/default) to the target, as a set_transform command would, leaves them looking at the origin.
    """
    frames = scene["frames"]
    return {
        "setup": [object_command(obj) for obj in scene["objects"]],
        "view": {"target": [float(v) for v in scene["camera"]["target"]],
                 "position": [float(v) for v in scene["camera"]["position"]]},
        "describe": describe_nodes(scene),
        "frames": {"t": frames["t"], "label": frames.get("label", "t"), "unit": frames.get("unit", "s"),
                   "paths": {ROOT + "/" + node: rows for node, rows in frames["poses"].items()}},
    }
