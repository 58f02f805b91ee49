"""Writes the small glTF test files of this folder (run: python3 make.py).

quad.gltf / quad.glb: one quad (two triangles, normals, UVs) under a parent node translated by
(0, 0, -1) whose child is scaled by 2 and rotated 90 degrees about z; a red material; a camera
at (0, 0, 5) looking down -z; a directional, a point and a spot light.
"""
import base64, json, math, struct

positions = [(-0.5, -0.5, 0), (0.5, -0.5, 0), (0.5, 0.5, 0), (-0.5, 0.5, 0)]
normals = [(0, 0, 1)] * 4
uvs = [(0, 1), (1, 1), (1, 0), (0, 0)]
indices = [0, 1, 2, 0, 2, 3]

def pack(fmt, rows):
    return b"".join(struct.pack(fmt, *r) for r in rows)

blobs = [pack("<3f", positions), pack("<3f", normals), pack("<2f", uvs), struct.pack("<6H", *indices)]
data, views, offset = b"", [], 0
for blob in blobs:
    views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(blob)})
    data += blob
    while len(data) % 4:
        data += b"\0"
s = math.sqrt(0.5)
doc = {
    "asset": {"version": "2.0"},
    "extensionsUsed": ["KHR_lights_punctual"],
    "extensions": {"KHR_lights_punctual": {"lights": [
        {"type": "directional", "color": [1, 0.5, 0.25], "intensity": 2},
        {"type": "point", "color": [1, 1, 1], "intensity": 30},
        {"type": "spot", "intensity": 5, "spot": {"outerConeAngle": 0.5}},
    ]}},
    "scene": 0,
    "scenes": [{"nodes": [0, 2, 3, 4, 5]}],
    "nodes": [
        {"translation": [0, 0, -1], "children": [1]},
        {"mesh": 0, "scale": [2, 2, 2], "rotation": [0, 0, s, s]},
        {"camera": 0, "translation": [0, 0, 5]},
        # Pointing down: -z rotated by -90 degrees about x.
        {"rotation": [-s, 0, 0, s], "extensions": {"KHR_lights_punctual": {"light": 0}}},
        {"translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 1}}},
        {"translation": [0, 3, 0], "extensions": {"KHR_lights_punctual": {"light": 2}}},
    ],
    "cameras": [{"type": "perspective", "perspective": {"yfov": math.radians(60), "znear": 0.5, "zfar": 50, "aspectRatio": 1.5}}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 0, 0, 1], "roughnessFactor": 0.5}}],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.5, -0.5, 0], "max": [0.5, 0.5, 0]},
        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
        {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"},
    ],
    "bufferViews": views,
    "buffers": [{"byteLength": len(data), "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
}
with open("quad.gltf", "w") as f:
    json.dump(doc, f, indent=1)

def glb(doc, data):
    doc = json.loads(json.dumps(doc))
    doc["buffers"] = [{"byteLength": len(data)}]
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(data), 0x004E4942) + data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body

with open("quad.glb", "wb") as f:
    f.write(glb(doc, data))

# Bad input, for the command's corpus.
bad = "../../../../zpipe-cli/tests/bad/"
whole = glb(doc, data)
with open(bad + "gltf_truncated.glb", "wb") as f:
    f.write(whole[: len(whole) - 40])
missing = json.loads(json.dumps(doc))
missing["buffers"] = [{"byteLength": len(data), "uri": "missing.bin"}]
with open(bad + "gltf_missing_buffer.gltf", "w") as f:
    json.dump(missing, f)
points = json.loads(json.dumps(doc))
points["meshes"][0]["primitives"][0]["mode"] = 0
del points["extensions"], points["extensionsUsed"]
for node in points["nodes"]:
    node.pop("extensions", None)
with open(bad + "gltf_points_only.gltf", "w") as f:
    json.dump(points, f)
short = json.loads(json.dumps(doc))
short["accessors"][0]["count"] = 40
with open(bad + "gltf_accessor_too_long.gltf", "w") as f:
    json.dump(short, f)
with open(bad + "gltf_not_json.gltf", "w") as f:
    f.write('{"asset": {"version": "2.0"}, "nodes": [')
