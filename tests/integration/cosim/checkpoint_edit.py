#!/usr/bin/env python3
"""Forges one value in a particle solver's service checkpoint (docs/cosim.md, Resume) and makes
both checksums valid again, so that what `pdsim run --resume` meets is a well-formed file with an
absurd value: the checks of the values themselves, not the checksum, must refuse it.

    checkpoint_edit.py FILE cavity VALUE    the first stored particle's cavity index := VALUE
"""
import struct
import sys

HEAD = 24  # magic 8, version 4, crc 4, length 8 (services/files/framed.h)


def crc32c(data):
    table = crc32c.table
    if table is None:
        table = []
        for b in range(256):
            c = b
            for _ in range(8):
                c = (c >> 1) ^ (0x82F63B78 if c & 1 else 0)
            table.append(c)
        crc32c.table = table
    c = 0xFFFFFFFF
    for byte in data:
        c = (c >> 8) ^ table[(c ^ byte) & 0xFF]
    return c ^ 0xFFFFFFFF


crc32c.table = None


def reframe(frame):
    body = frame[HEAD:]
    return frame[:12] + struct.pack("<IQ", crc32c(body), len(body)) + body


def skip_vector(buf, at, element):
    (n,) = struct.unpack_from("<Q", buf, at)
    return at + 8 + n * element


def dem_frame_offset(svc):
    """The particle solver's frame inside a dem-0 service file (cosim/checkpoint_io.h)."""
    at = HEAD
    (n,) = struct.unpack_from("<Q", svc, at)
    at += 8 + n + 8 + 4          # service name, step, window
    at += 8 + 8                  # wrench sample: step, time
    at = skip_vector(svc, at, 48)  # mean (BodyWrench: 6 doubles)
    at = skip_vector(svc, at, 48)  # end
    at = skip_vector(svc, at, 1)   # losses (protobuf bytes)
    at += 8 + 8 + 8              # dem_steps, the particles' energy, DemSide's next step
    assert svc[at:at + 8] == b"PDSIMCKP", "no particle-solver frame where expected: the layout changed"
    return at


def main():
    path, field, value = sys.argv[1], sys.argv[2], int(sys.argv[3])
    assert field == "cavity"
    svc = bytearray(open(path, "rb").read())
    start = dem_frame_offset(svc)
    (length,) = struct.unpack_from("<Q", svc, start + 16)
    dem = bytearray(svc[start:start + HEAD + length])
    at = HEAD
    for _ in range(16):  # header clock step ledger wrench x v w a wdot spring radius mass 1/m 1/I material
        (n,) = struct.unpack_from("<Q", dem, at)
        at += 8 + n
    struct.pack_into("<i", dem, at + 8, value)  # the cavity block's first index
    svc[start:start + len(dem)] = reframe(bytes(dem))
    open(path, "wb").write(reframe(bytes(svc)))


if __name__ == "__main__":
    main()
