"""The zpipe scene format as textured.py reads it: the scene TOML, its OBJ meshes and its
textures, checked and turned into float64 matrices and float32 vertex and texel arrays.

Defaults are zpipe's (README.md, "Scene files"). A key this module does not read, or a value it
does not support, is an error that names it, so an image is never rendered from a scene that
zpipe would draw differently.
"""
import math
import tomllib
from dataclasses import dataclass

import numpy as np

TOP_KEYS = ("image", "camera", "render", "light", "object")
IMAGE_KEYS = ("width", "height", "samples", "background")
CAMERA_KEYS = ("eye", "target", "up", "fov_y", "near", "far")
RENDER_KEYS = ("visibility", "shader", "frequency", "cull", "lighting", "ambient", "ambient_per_light", "output",
               "antialias")
LIGHT_KEYS = ("type", "position", "direction", "intensity")
OBJECT_KEYS = ("mesh", "scale", "rotate", "translate", "normals", "material")
MATERIAL_KEYS = ("ka", "kd", "ks", "shininess", "texture", "filter", "wrap", "texture_encoding")
MAX_LIGHTS = 16
MAX_SIZE = 16384
# GAMES101 assignment 3's two lights, zpipe's default when a scene has no `light` key.
GAMES101_LIGHTS = (((20.0, 20.0, 20.0), (500.0,) * 3), ((-20.0, 20.0, 0.0), (500.0,) * 3))


class SceneError(Exception):
    def __init__(self, where, message):
        super().__init__(f"{where}: {message}")


@dataclass
class Light:
    vector: np.ndarray  # a point light's position, or the direction towards a directional light
    intensity: np.ndarray
    directional: bool


@dataclass
class Texture:
    texels: np.ndarray  # height x width x 3 float32, row 0 at the top of the image
    filter: str
    wrap: str


@dataclass
class Material:
    ka: np.ndarray
    kd: np.ndarray
    ks: np.ndarray
    shininess: float
    texture: Texture | None


@dataclass
class Object:
    model: np.ndarray  # 4 x 4 float64
    vertices: np.ndarray  # 3 rows per triangle: position, normal, uv
    material: Material


@dataclass
class Scene:
    width: int
    height: int
    samples: int
    background: tuple
    view: np.ndarray
    projection: np.ndarray
    viewer: np.ndarray
    cull: str
    lighting: str
    ambient: np.ndarray
    ambient_per_light: bool
    output: str
    lights: list
    objects: list


def kind(value):
    return {bool: "a boolean", int: "an integer", float: "a number", str: "a string", list: "an array",
            dict: "a table"}.get(type(value), type(value).__name__)


def number(where, value, low=-math.inf, high=math.inf, low_open=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SceneError(where, f"expected a finite number, got {kind(value)} {value!r}")
    if value < low or value > high or (low_open and value == low):
        raise SceneError(where, f"{value} is out of range")
    return float(value)


def integer(where, value, allowed):
    if isinstance(value, bool) or not isinstance(value, int) or value not in allowed:
        if isinstance(allowed, range):
            expected = f"an integer in {allowed.start}..={allowed.stop - 1}"
        else:
            expected = " or ".join(map(str, allowed))
        raise SceneError(where, f"expected {expected}, got {value!r}")
    return value


def vec3(where, value, low=-math.inf, high=math.inf):
    if not isinstance(value, list) or len(value) != 3:
        raise SceneError(where, f"expected an array of 3 numbers, got {value!r}")
    return np.array([number(f"{where}[{i}]", v, low, high) for i, v in enumerate(value)])


def choice(where, value, supported):
    if value not in supported:
        raise SceneError(where, f"textured.py supports {', '.join(map(repr, supported))}, got {value!r}")
    return value


def boolean(where, value):
    if not isinstance(value, bool):
        raise SceneError(where, f"expected a boolean, got {kind(value)}")
    return value


def string(where, value):
    if not isinstance(value, str) or not value:
        raise SceneError(where, f"expected a non-empty string, got {value!r}")
    return value


class Table:
    """A TOML table whose keys are all among `supported`."""

    def __init__(self, where, value, supported):
        if not isinstance(value, dict):
            raise SceneError(where, f"expected a table, got {kind(value)}")
        for key in value:
            if key not in supported:
                raise SceneError(self.path(where, key), f"not supported by textured.py (it reads {', '.join(supported)})")
        self.where, self.value = where, value

    @staticmethod
    def path(where, key):
        return key if where == "top level" else f"{where}.{key}"

    def read(self, key, default, reader, *args):
        return reader(self.path(self.where, key), self.value[key], *args) if key in self.value else default

    def table(self, key, supported):
        where = f"[{key}]" if self.where == "top level" else self.path(self.where, key)
        return Table(where, self.value.get(key, {}), supported)


def look_at(eye, target, up):
    f = target - eye
    if np.linalg.norm(f) == 0 or np.linalg.norm(np.cross(f, up)) == 0:
        raise SceneError("[camera]", "eye equals target, or up is zero or parallel to the view direction")
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    view = np.identity(4)
    view[0, :3], view[1, :3], view[2, :3] = s, u, -f
    view[:3, 3] = -view[:3, :3] @ eye
    return view


def perspective(fov_y, aspect, near, far):
    f = 1.0 / math.tan(math.radians(fov_y) / 2)
    return np.array([[f / aspect, 0, 0, 0], [0, f, 0, 0],
                     [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)], [0, 0, -1, 0]])


def rotation(axis, degrees):
    """Rodrigues as k kᵀ + cos a (I − k kᵀ) + sin a [k]×, exact for axis-aligned axes."""
    k = axis / np.linalg.norm(axis)
    a = math.radians(degrees)
    kk = np.outer(k, k)
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return kk + math.cos(a) * (np.identity(3) - kk) + math.sin(a) * cross


def model_matrix(t):
    scale = t.read("scale", 1.0, lambda w, v: vec3(w, v) if isinstance(v, list) else number(w, v))
    if np.any(np.asarray(scale) == 0):
        raise SceneError(t.path(t.where, "scale"), "no component may be 0")
    rotate = t.table("rotate", ("axis", "degrees"))
    axis = rotate.read("axis", np.array([0.0, 1.0, 0.0]), vec3)
    if np.linalg.norm(axis) == 0:
        raise SceneError(rotate.path(rotate.where, "axis"), "must not be zero")
    m = np.identity(4)
    m[:3, :3] = rotation(axis, rotate.read("degrees", 0.0, number)) @ np.diag(np.broadcast_to(scale, 3))
    m[:3, 3] = t.read("translate", np.zeros(3), vec3)
    return m


def read_obj(where, path):
    """Triangles of an OBJ file: for each corner its (position, uv or None, normal or None)."""
    lists = {"v": [], "vt": [], "vn": []}
    triangles = []
    try:
        text = path.read_text()
    except OSError as e:
        raise SceneError(where, f"cannot read {path}: {e.strerror or e}") from None
    for number_, line in enumerate(text.splitlines(), 1):
        words = line.split()
        where = f"{path}:{number_}"
        if not words or words[0].startswith("#") or words[0] in ("o", "g", "s"):
            continue
        if words[0] in lists:
            size = 2 if words[0] == "vt" else 3
            lists[words[0]].append([obj_number(where, w) for w in words[1:1 + size]])
        elif words[0] == "f" and len(words) >= 4:
            corners = [corner(where, w, lists) for w in words[1:]]
            triangles += [(corners[0], corners[i], corners[i + 1]) for i in range(1, len(corners) - 1)]
        else:
            raise SceneError(where, f"{line.strip()!r}: textured.py reads only v, vt, vn and f statements")
    return triangles


def obj_number(where, word):
    try:
        return number(where, float(word))
    except ValueError:
        raise SceneError(where, f"bad number {word!r}") from None


def corner(where, word, lists):
    refs = word.split("/") + [""] * 2
    values = []
    for name, ref in zip(("v", "vt", "vn"), refs):
        if not ref:
            values.append(None)
            continue
        try:
            i, items = int(ref), lists[name]
        except ValueError:
            raise SceneError(where, f"bad index {ref!r} in {word!r}") from None
        index = i - 1 if i > 0 else len(items) + i
        if not 0 <= index < len(items):
            raise SceneError(where, f"{name} index {i} is out of range")
        values.append(items[index])
    if values[0] is None:
        raise SceneError(where, f"face corner {word!r} has no position")
    return values


def vertex_rows(where, triangles, normals, textured):
    """Three rows of 8 floats (position, normal, uv) per triangle with non-zero area."""
    has_file_normals = all(c[2] is not None for t in triangles for c in t)
    if normals == "file" and not has_file_normals:
        raise SceneError(where, "normals = \"file\" but a face of the mesh has no vn")
    use_file = normals == "file" or (normals == "auto" and has_file_normals)
    rows = []
    for t in triangles:
        p = [np.array(c[0], dtype=np.float32).astype(np.float64) for c in t]
        face = np.cross(p[1] - p[0], p[2] - p[0])
        if not face.any():
            continue  # zpipe skips zero-area triangles
        for c, position in zip(t, p):
            if textured and c[1] is None:
                raise SceneError(where, "the mesh has a face without texture coordinates (vt)")
            normal = c[2] if use_file else face
            rows.append([*position, *normal, *(c[1] or (0.0, 0.0))])
    if not rows:
        raise SceneError(where, "the mesh has no triangles")
    return np.array(rows, dtype=np.float32)


def read_texture(where, path, encoding, filter_, wrap):
    from PIL import Image

    try:
        with Image.open(path) as image:
            if image.format not in ("PNG", "JPEG"):
                raise SceneError(where, f"{path} is {image.format}, not PNG or JPEG")
            if image.mode not in ("RGB", "RGBA", "L", "LA", "P"):
                raise SceneError(where, f"{path}: {image.mode} images are not supported by textured.py")
            values = np.asarray(image.convert("RGB"), dtype=np.float32) / np.float32(255)
    except OSError as e:  # missing, unreadable, not an image, corrupt
        raise SceneError(where, f"cannot read {path}: {e.strerror or e}") from None
    if encoding == "srgb":
        values = np.where(values <= 0.04045, values / 12.92, ((values + 0.055) / 1.055) ** 2.4)
    return Texture(values.astype(np.float32), filter_, wrap)


def material(m, shader, base_dir):
    texture = m.read("texture", None, string)
    filter_ = m.read("filter", "trilinear", choice, ("nearest", "bilinear", "trilinear", "anisotropic"))
    wrap = m.read("wrap", "repeat", choice, ("repeat", "clamp", "mirror"))
    encoding = m.read("texture_encoding", "linear", choice, ("linear", "srgb"))
    if shader == "texture" and texture is None:
        raise SceneError(m.path(m.where, "texture"), "missing (shader \"texture\" maps it)")
    if texture is not None and texture.startswith("builtin:"):
        raise SceneError(m.path(m.where, "texture"), "textured.py reads files only; give the image's path")
    # Only the texture shader maps it (zpipe still checks it, so a scene may give it anyway).
    used = None
    if texture is not None and shader == "texture":
        used = read_texture(m.path(m.where, "texture"), base_dir / texture, encoding, filter_, wrap)
    return Material(
        ka=m.read("ka", np.full(3, 0.005), vec3, 0.0),
        kd=m.read("kd", np.array([148.0, 121.0, 92.0]) / 255.0, vec3, 0.0),
        ks=m.read("ks", np.full(3, 0.7937), vec3, 0.0),
        shininess=m.read("shininess", 150.0, number, 0.0, math.inf, True),
        texture=used,
    )


def objects(top, shader, base_dir):
    tables = top.value.get("object", [])
    if not isinstance(tables, list) or not tables:
        raise SceneError("[[object]]", "a scene needs at least one [[object]]")
    result = []
    for i, value in enumerate(tables, 1):
        t = Table(f"[[object]] #{i}", value, OBJECT_KEYS)
        mesh = t.read("mesh", None, string)
        if mesh is None or mesh.startswith("builtin:"):
            raise SceneError(t.path(t.where, "mesh"), "textured.py needs the path of an OBJ file")
        normals = t.read("normals", "auto", choice, ("auto", "file", "face"))
        m = material(t.table("material", MATERIAL_KEYS), shader, base_dir)
        where = t.path(t.where, "mesh")
        rows = vertex_rows(where, read_obj(where, base_dir / mesh), normals, m.texture is not None)
        result.append(Object(model_matrix(t), rows, m))
    return result


def lights(top):
    if "light" not in top.value:
        return [Light(np.array(p), np.array(i), False) for p, i in GAMES101_LIGHTS]
    tables = top.value["light"]
    if not isinstance(tables, list) or len(tables) > MAX_LIGHTS:
        raise SceneError("[[light]]", f"expected at most {MAX_LIGHTS} [[light]] tables")
    result = []
    for i, value in enumerate(tables, 1):
        t = Table(f"[[light]] #{i}", value, LIGHT_KEYS)
        directional = t.read("type", "point", choice, ("point", "directional")) == "directional"
        wrong = "position" if directional else "direction"
        if wrong in t.value:
            raise SceneError(t.path(t.where, wrong), f"a {'directional' if directional else 'point'} light has none")
        if directional:
            direction = t.read("direction", np.array([0.0, -1.0, 0.0]), vec3)
            if np.linalg.norm(direction) == 0:
                raise SceneError(t.path(t.where, "direction"), "must not be zero")
            vector, default = -direction / np.linalg.norm(direction), np.ones(3)
        else:
            vector, default = t.read("position", np.array(GAMES101_LIGHTS[0][0]), vec3), np.full(3, 500.0)
        result.append(Light(vector, t.read("intensity", default, vec3, 0.0), directional))
    return result


def read_scene(path):
    base_dir = path.parent
    top = Table("top level", tomllib.loads(path.read_text()), TOP_KEYS)
    image, camera, render = top.table("image", IMAGE_KEYS), top.table("camera", CAMERA_KEYS), top.table(
        "render", RENDER_KEYS)
    width = image.read("width", 700, integer, range(1, MAX_SIZE + 1))
    height = image.read("height", 700, integer, range(1, MAX_SIZE + 1))
    eye = camera.read("eye", np.array([0.0, 0.0, 10.0]), vec3)
    near = camera.read("near", 0.1, number, 0.0, math.inf, True)
    far = camera.read("far", 50.0, number, near, math.inf, True)
    fov_y = camera.read("fov_y", 45.0, number, 0.0, 180.0, True)
    if fov_y == 180.0:
        raise SceneError("[camera].fov_y", "must be below 180")
    render.read("visibility", "z-buffer", choice, ("z-buffer",))
    render.read("antialias", "msaa", choice, ("msaa",))
    shader = render.read("shader", "blinn-phong", choice, ("texture", "blinn-phong"))
    # Texture shaders are always per pixel; zpipe does not use `frequency` for them.
    render.read("frequency", "phong", choice, ("phong",) if shader == "blinn-phong" else ("flat", "gouraud", "phong"))
    return Scene(
        width=width,
        height=height,
        samples=image.read("samples", 1, integer, (1, 4)),
        background=tuple(image.read("background", np.zeros(3), vec3, 0.0, 1.0)),
        view=look_at(eye, camera.read("target", np.zeros(3), vec3), camera.read("up", np.array([0.0, 1.0, 0.0]), vec3)),
        projection=perspective(fov_y, width / height, near, far),
        viewer=eye,
        cull=render.read("cull", "none", choice, ("none", "back", "front")),
        lighting=render.read("lighting", "world", choice, ("world", "games101")),
        ambient=render.read("ambient", np.full(3, 10.0), vec3, 0.0),
        ambient_per_light=render.read("ambient_per_light", False, boolean),
        output=render.read("output", "linear", choice, ("linear", "srgb")),
        lights=lights(top),
        objects=objects(top, shader, base_dir),
    )
