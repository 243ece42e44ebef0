#!/usr/bin/env python3
"""Max and mean nodal difference of the point-data 'displacement' of two VTU files written
by brainshift (VTK XML, base64 appended zlib-compressed blocks, UInt32 headers).
Usage: compare_vtu_displacement.py A.vtu B.vtu  (e.g. two runs' mesh_intraop.vtu, same mesh)
Prints the max and mean of |u_A - u_B| over the nodes and the node where it is largest."""
import base64, re, struct, sys, zlib, math

def array(path, name='displacement'):
    raw = open(path, 'rb').read()
    head = raw[:raw.index(b'<AppendedData')].decode('latin-1')
    m = re.search(r'Name="' + name + r'" NumberOfComponents="3" format="appended"[^>]*offset="\s*(\d+)', head)
    if not m or 'vtkZLibDataCompressor' not in head or 'header_type="UInt32"' not in head:
        sys.exit(f'{path}: no zlib-compressed appended displacement array')
    tag = raw.index(b'<AppendedData')
    if b'encoding="base64"' not in raw[tag:tag + 60]: sys.exit(f'{path}: expected base64 appended data')
    start = raw.index(b'_', tag) + 1 + int(m.group(1))
    # base64: the header (nblocks, block size, last size, compressed sizes) is encoded on its
    # own, then the compressed blocks together
    first = base64.b64decode(raw[start:start + 8])
    nblocks = struct.unpack_from('<I', first)[0]
    hlen = 4 * ((4 * (3 + nblocks) + 2) // 3)
    header = base64.b64decode(raw[start:start + hlen])
    sizes = struct.unpack_from(f'<{nblocks}I', header, 12)
    blen = 4 * ((sum(sizes) + 2) // 3)
    blob = base64.b64decode(raw[start + hlen:start + hlen + blen])
    pos, data = 0, b''
    for s in sizes:
        data += zlib.decompress(blob[pos:pos + s]); pos += s
    return struct.unpack(f'<{len(data) // 8}d', data)

a, b = array(sys.argv[1]), array(sys.argv[2])
if len(a) != len(b): sys.exit('different node counts: %d vs %d' % (len(a) // 3, len(b) // 3))
d = [math.dist(a[k:k + 3], b[k:k + 3]) for k in range(0, len(a), 3)]
print('%d nodes: max |u_A - u_B| %.4f mm, mean %.5f mm, max |u_A| %.3f mm' %
      (len(d), max(d), sum(d) / len(d), max(math.hypot(*a[k:k + 3]) for k in range(0, len(a), 3))))
w = max(range(len(d)), key=d.__getitem__)
X = array(sys.argv[1], 'Points')
print('worst node %d at (%.1f, %.1f, %.1f) mm: u_A (%.4f, %.4f, %.4f), u_B (%.4f, %.4f, %.4f)' %
      ((w,) + X[3 * w:3 * w + 3] + a[3 * w:3 * w + 3] + b[3 * w:3 * w + 3]))
