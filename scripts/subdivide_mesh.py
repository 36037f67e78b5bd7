#!/usr/bin/python3
"""Midpoint subdivision of an OFF mesh, k times (each triangle into 4), written as binary PLY:
the large inputs of the memory and speed measurements (docs/guides/reliability.md).
   scripts/subdivide_mesh.py ../shared/meshes/horse.off 3 /tmp/horse-6m.ply   # 6.2 M triangles
Debian's python3 and numpy."""
import sys

import numpy as np


def read_off(path):
    words = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].split()
            words.extend(line)
    assert words[0].endswith("OFF"), "expected an OFF file"
    nv, nf = int(words[1]), int(words[2])
    v = np.array(words[4:4 + 3 * nv], dtype=np.float32).reshape(nv, 3)
    rest = words[4 + 3 * nv:]
    faces, i = [], 0
    for _ in range(nf):
        n = int(rest[i])
        idx = [int(x) for x in rest[i + 1:i + 1 + n]]
        faces += [(idx[0], idx[k], idx[k + 1]) for k in range(1, n - 1)]
        i += 1 + n
    return v, np.array(faces, dtype=np.int64)


def subdivide(v, f):
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    key = np.sort(e, axis=1)
    uniq, inverse = np.unique(key, axis=0, return_inverse=True)
    mid = (v[uniq[:, 0]] + v[uniq[:, 1]]) * np.float32(0.5)
    m = inverse.reshape(3, -1).T + len(v)  # ab, bc, ca
    a, b, c = f[:, 0], f[:, 1], f[:, 2]
    ab, bc, ca = m[:, 0], m[:, 1], m[:, 2]
    nf = np.concatenate([np.stack([a, ab, ca], 1), np.stack([ab, b, bc], 1), np.stack([ca, bc, c], 1),
                         np.stack([ab, bc, ca], 1)])
    return np.concatenate([v, mid]), nf


def main():
    src, k, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    v, f = read_off(src)
    for _ in range(k):
        v, f = subdivide(v, f)
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(v)}\nproperty float x\n"
              f"property float y\nproperty float z\nelement face {len(f)}\n"
              "property list uchar int vertex_indices\nend_header\n").encode()
    faces = np.zeros(len(f), dtype=[("n", "u1"), ("i", "<i4", 3)])
    faces["n"], faces["i"] = 3, f
    with open(out, "wb") as o:
        o.write(header)
        o.write(v.astype("<f4").tobytes())
        o.write(faces.tobytes())
    print(f"{out}: {len(v)} vertices, {len(f)} triangles")


if __name__ == "__main__":
    main()
