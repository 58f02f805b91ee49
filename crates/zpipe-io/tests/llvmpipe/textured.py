"""Renders a zpipe scene file with Mesa llvmpipe, textures included, for ../llvmpipe.rs.

The shared reference (../shared/reference/) draws no textures, so the textured scenes here are
rendered by this script: OpenGL 3.3 core through moderngl on a headless EGL context, refusing
any renderer but llvmpipe. It reads the zpipe scene format (README.md, "Scene files") but only
what these scenes need, and refuses every other key or value by name:

  shader "texture" (Blinn-Phong with kd from the texture, GAMES101 A3), or "blinn-phong" at
  frequency "phong" (to check this script against the shared reference); z-buffer visibility;
  point and directional lights; world or games101 lighting; 1 or 4 samples (MSAA); linear or
  sRGB output; OBJ meshes with file or face normals; PNG or JPEG textures with the nearest,
  bilinear and trilinear filters and the repeat, clamp and mirror wraps.

Textures are uploaded as 32-bit float RGB (byte / 255, or sRGB-decoded, as zpipe's
texture_encoding says), so filtering runs on zpipe's texel values, and GL builds the mip chain
(glGenerateMipmap). Colours are rendered into a float target, resolved in float, and rounded
to 8 bits here: round(clamp(c, 0, 1) * 255), after the sRGB curve for output = "srgb".

How trilinear filtering picks its mip levels:
  --lod quad (the default): llvmpipe's own way. Derivatives by finite differences in each 2x2
    pixel quad, one level of detail per quad, and log2 by a piecewise-linear approximation.
  --lod grad: the exact derivatives of the perspective-correct uv at each pixel (from uv/w and
    1/w = gl_FragCoord.w, which are affine in screen space) go to textureGrad, one level per
    pixel (GALLIVM_PERF=no_quad_lod); llvmpipe still takes log2 its way.
  --lod exact: as grad, but the shader computes the specification's level of detail itself,
    log2 of the longer derivative in texels, and passes it to textureLod.
Everything else (mip chain, level selection, bilinear, blending, wrapping) is llvmpipe's.

Usage, with the python of the shared reference's venv (it has moderngl, numpy and pillow):
  ~/.cache/zpipe-reference/venv/bin/python textured.py SCENE.toml OUT.png [--lod quad|grad|exact]
"""
import argparse
import ctypes
import os
import sys
import tomllib
from pathlib import Path

import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ beside the test data
from textured_scene import SceneError, read_scene  # noqa: E402

# The GL enums moderngl does not expose (it knows only REPEAT and CLAMP_TO_EDGE).
GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T = 0x0DE1, 0x2802, 0x2803
GL_WRAP = {"repeat": 0x2901, "clamp": 0x812F, "mirror": 0x8370}
MAX_LIGHTS = 16
# zpipe's MAX_ANISOTROPY.
MAX_ANISOTROPY = 16.0
# How mip levels are chosen (see the docstring), in the order of the shader's lod_mode.
LOD_MODES = ("quad", "grad", "exact")

VERTEX_SHADER = """
#version 330
uniform mat4 clip;
uniform mat4 shading;
uniform mat3 normal_matrix;
in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;
out vec3 position;
out vec3 normal;
out vec2 uv;
void main() {
    gl_Position = clip * vec4(in_position, 1.0);
    position = (shading * vec4(in_position, 1.0)).xyz;
    normal = normal_matrix * in_normal;
    uv = in_uv;
}
"""

FRAGMENT_SHADER = """
#version 330
const int MAX_LIGHTS = %d;
uniform int light_count;
uniform vec3 light_vector[MAX_LIGHTS];     // a point light's position, or -direction
uniform vec3 light_intensity[MAX_LIGHTS];
uniform int light_directional[MAX_LIGHTS];
uniform vec3 viewer;
uniform vec3 ambient;
uniform vec3 ka;
uniform vec3 kd;
uniform vec3 ks;
uniform float shininess;
uniform bool ambient_per_light;
uniform bool textured;
uniform int lod_mode;  // 0: llvmpipe's own, 1: exact derivatives, 2: the exact level of detail
uniform sampler2D diffuse;
in vec3 position;
in vec3 normal;
in vec2 uv;
out vec4 color;

vec3 diffuse_color() {
    if (!textured) return kd;
    if (lod_mode == 0) return texture(diffuse, uv).rgb;
    // s = 1/w and q = uv/w are affine in screen space, so their differences in a quad are
    // their derivatives, and uv = q/s gives d(uv) = (dq - uv ds) / s at this pixel.
    float s = gl_FragCoord.w;
    vec2 q = uv * s;
    vec2 dx = (dFdx(q) - uv * dFdx(s)) / s;
    vec2 dy = (dFdy(q) - uv * dFdy(s)) / s;
    if (lod_mode == 1) return textureGrad(diffuse, uv, dx, dy).rgb;
    // The specification's level of detail: log2 of the longer derivative in texels.
    vec2 size = vec2(textureSize(diffuse, 0));
    return textureLod(diffuse, uv, log2(max(length(dx * size), length(dy * size)))).rgb;
}

void main() {
    vec3 n = normalize(normal);
    vec3 k_d = diffuse_color();
    vec3 a = ka * ambient;
    vec3 c = ambient_per_light ? vec3(0.0) : a;
    vec3 v = normalize(viewer - position);
    for (int i = 0; i < light_count; ++i) {
        vec3 l = light_vector[i];
        vec3 e = light_intensity[i];
        if (light_directional[i] == 0) {
            vec3 r = light_vector[i] - position;
            l = normalize(r);
            e = light_intensity[i] / dot(r, r);
        }
        vec3 h = normalize(v + l);
        if (ambient_per_light) c += a;
        c += k_d * e * max(dot(n, l), 0.0);
        c += ks * e * pow(max(dot(n, h), 0.0), shininess);
    }
    color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
""" % MAX_LIGHTS


def gl_function(name, *argtypes):
    """A GL entry point of the current EGL context, for what moderngl does not wrap."""
    egl = ctypes.CDLL("libEGL.so.1")
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    return ctypes.CFUNCTYPE(None, *argtypes)(egl.eglGetProcAddress(name.encode()))


def context():
    import moderngl

    ctx = moderngl.create_context(standalone=True, backend="egl", require=330)
    renderer = ctx.info["GL_RENDERER"]
    if not renderer.startswith("llvmpipe"):
        raise SceneError("renderer", f"expected Mesa llvmpipe, got {renderer!r}")
    return ctx


def upload(ctx, texture, wrap_call):
    """A float RGB texture with row 0 at v = 0 (the image's bottom row), as zpipe maps it."""
    import moderngl

    texels = np.ascontiguousarray(texture.texels[::-1], dtype="f4")
    height, width = texels.shape[:2]
    tex = ctx.texture((width, height), 3, texels.tobytes(), dtype="f4")
    if texture.filter in ("trilinear", "anisotropic"):
        tex.build_mipmaps()
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        if texture.filter == "anisotropic":
            tex.anisotropy = MAX_ANISOTROPY
    elif texture.filter == "bilinear":
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    else:
        tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
    tex.use(0)
    for axis in (GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T):
        wrap_call(GL_TEXTURE_2D, axis, GL_WRAP[texture.wrap])
    return tex


def column_major(matrix):
    return np.asarray(matrix, dtype="f4").T.tobytes()


def set_lights(program, scene):
    count = len(scene.lights)
    vectors, intensities, directional = np.zeros((MAX_LIGHTS, 3)), np.zeros((MAX_LIGHTS, 3)), np.zeros(MAX_LIGHTS)
    for i, light in enumerate(scene.lights):
        vectors[i] = light.vector
        intensities[i] = light.intensity
        directional[i] = light.directional
    program["light_count"].value = count
    program["light_vector"].write(vectors.astype("f4").tobytes())
    program["light_intensity"].write(intensities.astype("f4").tobytes())
    program["light_directional"].write(directional.astype("i4").tobytes())
    program["viewer"].value = tuple(scene.viewer)
    program["ambient"].value = tuple(scene.ambient)
    program["ambient_per_light"].value = scene.ambient_per_light


def draw(ctx, program, scene, lod):
    wrap_call = gl_function("glTexParameteri", ctypes.c_uint, ctypes.c_uint, ctypes.c_int)
    set_lights(program, scene)
    program["lod_mode"].value = LOD_MODES.index(lod)
    program["diffuse"].value = 0
    keep = []  # the GL objects of every draw, alive until the image is read
    for obj in scene.objects:
        program["clip"].write(column_major(scene.projection @ scene.view @ obj.model))
        shading = obj.model if scene.lighting == "world" else scene.view @ obj.model
        program["shading"].write(column_major(shading))
        program["normal_matrix"].write(column_major(np.linalg.inv(shading[:3, :3]).T))
        m = obj.material
        for key in ("ka", "kd", "ks"):
            program[key].value = tuple(getattr(m, key))
        program["shininess"].value = m.shininess
        program["textured"].value = m.texture is not None
        if m.texture is not None:
            keep.append(upload(ctx, m.texture, wrap_call))
        buffer = ctx.buffer(obj.vertices.astype("f4").tobytes())
        vao = ctx.vertex_array(program, [(buffer, "3f 3f 2f", "in_position", "in_normal", "in_uv")])
        vao.render()
        keep += [buffer, vao]
    return keep


def render(scene, lod):
    import moderngl

    ctx = context()
    size = (scene.width, scene.height)
    # moderngl's 0 is a plain renderbuffer; 1 would ask for a multisampled one.
    samples = scene.samples if scene.samples > 1 else 0
    target = ctx.framebuffer(
        ctx.renderbuffer(size, 4, samples=samples, dtype="f4"),
        ctx.depth_renderbuffer(size, samples=samples),
    )
    target.use()
    ctx.enable(moderngl.DEPTH_TEST)
    if scene.cull != "none":
        ctx.enable(moderngl.CULL_FACE)
        ctx.cull_face = scene.cull
    target.clear(*scene.background, 1.0, depth=1.0)
    program = ctx.program(vertex_shader=VERTEX_SHADER, fragment_shader=FRAGMENT_SHADER)
    drawn = draw(ctx, program, scene, lod)
    resolved = ctx.framebuffer(ctx.renderbuffer(size, 4, dtype="f4"))
    ctx.copy_framebuffer(resolved, target)
    rgba = np.frombuffer(resolved.read(components=4, dtype="f4"), dtype="f4")
    for gl_object in drawn:
        gl_object.release()
    return rgba.reshape(scene.height, scene.width, 4)[::-1, :, :3]


def encode(linear, output):
    c = np.clip(linear.astype(np.float64), 0.0, 1.0)
    if output == "srgb":
        c = np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)
    return np.floor(c * 255.0 + 0.5).astype(np.uint8)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--lod", choices=LOD_MODES, default="quad")
    args = parser.parse_args()
    if args.lod != "quad":
        # Read when llvmpipe starts: one level of detail per pixel, not per 2x2 quad.
        os.environ["GALLIVM_PERF"] = "no_quad_lod"
    try:
        scene = read_scene(args.scene)
        rgb = encode(render(scene, args.lod), scene.output)
    except SceneError as e:
        sys.exit(f"textured.py: error: {args.scene}: {e}")
    except (OSError, tomllib.TOMLDecodeError) as e:
        sys.exit(f"textured.py: error: {args.scene}: {e}")
    from PIL import Image

    partial = args.out.with_name(args.out.name + ".partial")
    Image.fromarray(rgb, "RGB").save(partial, format="PNG")
    partial.replace(args.out)
    print(f"rendered {args.out} ({args.lod} lod)")


if __name__ == "__main__":
    main()
