"""Writes strip_a.obj, strip_b.obj and strip_c.obj: three long triangles, 120 degrees apart, each lying in front of
the next where their centre lines cross, so that no back-to-front order can draw them."""
import math

L, W, H, OFF = 2.6, 0.6, 0.5, 0.6   # half length, half base width, depth at a crossing, offset


def strip(i):
    phi = math.radians(90 + 120 * i)
    d = (math.cos(phi), math.sin(phi))
    n = (-d[1], d[0])
    return (n[0] * OFF, n[1] * OFF), d, n


def crossing(i, j):
    """Parameter t along strip i's centre line where it meets strip j's."""
    (ci, di, _), (cj, dj, _) = strip(i), strip(j)
    # ci + t di = cj + s dj  ->  solve the 2x2 system by Cramer's rule.
    det = di[0] * (-dj[1]) - di[1] * (-dj[0])
    rx, ry = cj[0] - ci[0], cj[1] - ci[1]
    return (rx * (-dj[1]) - ry * (-dj[0])) / det


for i, name in enumerate('abc'):
    c, d, n = strip(i)
    t_front, t_back = crossing(i, (i + 1) % 3), crossing(i, (i + 2) % 3)
    # Linear in t: +H (near the camera) where it crosses the next strip, -H at the previous one.
    depth = lambda t: -H + 2 * H * (t - t_back) / (t_front - t_back)
    base, apex = (-L, L) if t_front > t_back else (L, -L)    # the apex at the front end
    verts = [(c[0] + d[0] * base + n[0] * s, c[1] + d[1] * base + n[1] * s, depth(base)) for s in (-W, W)]
    verts.append((c[0] + d[0] * apex, c[1] + d[1] * apex, depth(apex)))
    a, b, e = verts
    ccw = (b[0] - a[0]) * (e[1] - a[1]) - (b[1] - a[1]) * (e[0] - a[0]) > 0   # seen from +z
    with open('strip_%s.obj' % name, 'w') as f:
        f.write('# Strip %s of three that overlap cyclically (written by make_strips.py).\n' % name)
        f.write('# It lies in front of strip %s and behind strip %s.\n' % ('abc'[(i + 1) % 3], 'abc'[(i + 2) % 3]))
        for v in verts:
            f.write('v %.6f %.6f %.6f\n' % v)
        f.write('f 1 2 3\n' if ccw else 'f 1 3 2\n')
