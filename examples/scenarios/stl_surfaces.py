"""ASCII STL surfaces for the example scenarios' generators (mixer/, hopper/, drum/): facets
with their normals from the vertices' order, rings and bands of a polygonal cylinder or cone
about the z axis, and an atomic write. Python's standard library only."""
import math
import pathlib


def facet(a, b, c):
    """One facet, its normal from the vertices' order (right-handed)."""
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    length = math.sqrt(sum(x * x for x in n)) or 1.0
    lines = ["  facet normal {:.9g} {:.9g} {:.9g}".format(*(x / length for x in n)), "    outer loop"]
    lines += ["      vertex {:.9g} {:.9g} {:.9g}".format(*p) for p in (a, b, c)]
    lines += ["    endloop", "  endfacet"]
    return "\n".join(lines)


def write_stl(path, name, triangles):
    """The triangles as an ASCII STL solid, written beside the target and renamed over it: whole
    or not at all."""
    path = pathlib.Path(path)
    text = "\n".join([f"solid {name}"] + [facet(*t) for t in triangles] + [f"endsolid {name}", ""])
    tmp = path.with_suffix(".stl.tmp")
    tmp.write_text(text)
    tmp.replace(path)


def ring(radius, z, segments):
    """The corners of a regular polygon of `segments` sides about the z axis at height z."""
    return [(radius * math.cos(2 * math.pi * k / segments), radius * math.sin(2 * math.pi * k / segments), z)
            for k in range(segments)]


def band(low, high):
    """The two triangles per side joining two rings of equal length (a prism's or a cone's side)."""
    out = []
    for k in range(len(low)):
        j = (k + 1) % len(low)
        out += [(low[k], low[j], high[j]), (low[k], high[j], high[k])]
    return out
