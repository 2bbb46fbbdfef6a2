"""Export a :mod:`mmlab.viz.scene` scene as meshcat viewer commands.

meshcat's viewer (``main.min.js``) takes plain objects through
``viewer.handle_command``: ``set_object`` with a three.js JSON object (format
4.5) and ``set_transform`` / ``set_property``.  Everything lives under the
``/meshcat`` root.  Frames stay as [x, y, z, qw, qx, qy, qz] rows; the page
turns a row into the 4x4 matrix of ``set_transform`` when it shows that frame.
"""
from __future__ import annotations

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


def camera_commands(camera):
    """Commands that aim meshcat's default camera: orbit about ``target`` from ``position``.

    meshcat's camera sits at /Cameras/default/rotated/<object>, a node turned
    +90 deg about x (three.js is y-up); its orbit centre is the origin of
    /Cameras/default.  A world offset (dx, dy, dz) is (dx, dz, -dy) there.
    """
    target = np.asarray(camera["target"], dtype=float)
    offset = np.asarray(camera["position"], dtype=float) - target
    return [
        {"type": "set_transform", "path": "/Cameras/default", "matrix": _matrix_column_major(target)},
        {"type": "set_property", "path": "/Cameras/default/rotated/<object>", "property": "position",
         "value": [float(offset[0]), float(offset[2]), float(-offset[1])]},
    ]


def scene_to_meshcat(scene):
    """{"setup": [commands], "camera": [commands], "frames": {"t", "paths": {meshcat path: rows}}}."""
    frames = scene["frames"]
    return {
        "setup": [object_command(obj) for obj in scene["objects"]],
        "camera": camera_commands(scene["camera"]),
        "frames": {"t": frames["t"], "label": frames.get("label", "t"), "unit": frames.get("unit", "s"),
                   "paths": {ROOT + "/" + node: rows for node, rows in frames["poses"].items()}},
    }
