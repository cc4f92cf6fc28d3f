"""Registers per thread of every cycle kernel, compiled ahead of time for a GPU architecture by
Warp's own NVRTC (no GPU needed), read from the cubin's EIATTR_REGCOUNT records, with the
occupancy that allows (sm_90: 65,536 registers and 2,048 threads per SM; registers are allocated
per warp in units of 256). A measurement tool for kernel changes between GPU sessions: fewer
registers means more resident warps to hide memory latency, which the occupancy-bound shell
kernel needs (session 5: block 64 ran 8% faster than block 256).

    python benchmarks/kernel_registers.py [--arch 90] [--block 256] [--extra NAME=FILE.py ...]

``--extra`` compiles another source of a kernel module (as bench_kernel_variants.py loads one)
next to the shipped ones, e.g. an older kernels/shell_bt.py from git.
"""
from __future__ import annotations

import argparse
import importlib
import os
import struct
import sys
import tempfile

import warp as wp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from bench_kernel_variants import load_variant  # noqa: E402  (a kernel module from another source)
MODULES = ["solid_hex", "shell_bt", "beam", "discrete", "pressure", "contact", "constraints", "time_step",
           "rigid_body", "nodes", "rigid_wall", "scan"]
EIATTR_REGCOUNT = 0x2F
REGS_PER_SM, THREADS_PER_SM, REG_UNIT = 65536, 2048, 256


def _sections(b: bytes):
    shoff, = struct.unpack_from("<Q", b, 0x28)
    shentsize, shnum, shstrndx = struct.unpack_from("<HHH", b, 0x3A)
    stroff, = struct.unpack_from("<Q", b, shoff + shstrndx * shentsize + 0x18)
    for i in range(shnum):
        h = shoff + i * shentsize
        name = b[stroff + struct.unpack_from("<I", b, h)[0]:].split(b"\0", 1)[0].decode()
        off, size = struct.unpack_from("<QQ", b, h + 0x18)
        yield name, b[off:off + size]


def _attrs(data: bytes):
    # .nv.info records: format byte, attribute byte, then a value by format (4: u16 size + bytes)
    p = 0
    while p + 2 <= len(data):
        fmt, attr = data[p], data[p + 1]
        p += 2
        if fmt == 4:
            n, = struct.unpack_from("<H", data, p)
            yield attr, data[p + 2:p + 2 + n]
            p += 2 + n
        elif fmt == 3:
            p += 2
        elif fmt == 2:
            p += 1


def cubin_registers(path: str) -> dict:
    """Kernel name -> registers per thread, from a cubin (ELF)."""
    b = open(path, "rb").read()
    secs = list(_sections(b))
    shoff, = struct.unpack_from("<Q", b, 0x28)
    # symbol table: index -> name
    symtab = next(d for n, d in secs if n == ".symtab")
    strtab = next(d for n, d in secs if n == ".strtab")
    names = {}
    for k in range(len(symtab) // 24):
        st_name, = struct.unpack_from("<I", symtab, 24 * k)
        names[k] = strtab[st_name:].split(b"\0", 1)[0].decode()
    out = {}
    for n, d in secs:
        if n == ".nv.info":
            for attr, v in _attrs(d):
                if attr == EIATTR_REGCOUNT:
                    sym, regs = struct.unpack_from("<II", v)
                    out[names.get(sym, str(sym))] = regs
    return out


def occupancy(regs: int, block: int) -> float:
    """Resident warps / 64 on one SM for a block size, limited by registers and threads."""
    per_warp = -(-regs * 32 // REG_UNIT) * REG_UNIT
    warps_per_block = -(-block // 32)
    blocks = min(REGS_PER_SM // (per_warp * warps_per_block), THREADS_PER_SM // block)
    return blocks * warps_per_block / (THREADS_PER_SM // 32)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--arch", type=int, default=90)
    ap.add_argument("--block", type=int, default=256)
    ap.add_argument("--modules", default=",".join(MODULES))
    ap.add_argument("--extra", action="append", default=[], metavar="NAME=FILE.py")
    a = ap.parse_args()
    wp.init()
    mods = [(n, importlib.import_module("warpcrash.kernels." + n)) for n in a.modules.split(",") if n]
    for spec in a.extra:
        name, path = spec.split("=", 1)
        mods.append((name, load_variant("extra_" + name, open(path).read())))
    print(f"sm_{a.arch}, block {a.block}: registers per thread and occupancy (resident warps / 64)")
    print(f"{'module':>14} {'kernel':>34} {'regs':>5} {'occupancy':>9}")
    with tempfile.TemporaryDirectory() as d:
        for label, mod in mods:
            paths = wp.compile_aot_module(mod, arch=a.arch, module_dir=os.path.join(d, label), use_ptx=False)
            for path in paths:
                for k, r in sorted(cubin_registers(str(path)).items()):
                    kname = k.split("_cuda_kernel")[0].rsplit("_", 1)[0]
                    print(f"{label:>14} {kname:>34} {r:5d} {occupancy(r, a.block):9.3f}")


if __name__ == "__main__":
    wp.config.quiet = True
    sys.exit(main())
