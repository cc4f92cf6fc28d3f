"""Exclusive prefix sums of int arrays that allocate nothing (so that they may run inside a
conditional graph node's body, where CUDA admits no memory node: Warp's array_scan and
radix_sort_pairs allocate their CUB temporaries at each call, as graph allocations when captured).

Three launches over SCAN_CHUNK-int blocks: each block's total (a tile sum), one block's exclusive
scan of the totals, each block's own scan from its offset (the last two one kernel, int_block_scan:
tile scans of SCAN_BLOCK ints with a carry). Integer sums: the result does not depend on the order
of anything.
"""
import warp as wp

wp.set_module_options({"enable_backward": False})

SCAN_BLOCK = 256  # threads per block
SCAN_CHUNK = 4 * SCAN_BLOCK  # ints per block


@wp.kernel
def int_block_totals(a: wp.array(dtype=int), n: int, totals: wp.array(dtype=int)):
    """totals[b] = sum of a over [b SCAN_CHUNK, (b + 1) SCAN_CHUNK) (launch_tiled, SCAN_BLOCK threads)."""
    b, lane = wp.tid()
    acc = int(0)
    i = b * SCAN_CHUNK + lane
    end = wp.min((b + 1) * SCAN_CHUNK, n)
    while i < end:
        acc += a[i]
        i += wp.block_dim()
    acc = wp.tile_sum(wp.tile(acc))[0]
    if lane == 0:
        totals[b] = acc


@wp.func
def block_exclusive_scan(v: int):
    # this lane's exclusive prefix of v over the block's lanes, and the block's total (the last
    # lane's inclusive prefix), from one tile scan
    inc = wp.tile_scan_inclusive(wp.tile(v))
    return wp.untile(inc) - v, inc[wp.block_dim() - 1]


@wp.kernel
def int_block_scan(a: wp.array(dtype=int), n: int, chunk: int, offsets: wp.array(dtype=int), out: wp.array(dtype=int),
                   out2: wp.array(dtype=int)):
    """out[i] = out2[i] = offsets[b] + sum of a[b chunk:i] over block b's [b chunk, (b + 1) chunk),
    SCAN_BLOCK ints at a time with a carry: with offsets the sums of the blocks before, the
    exclusive prefix sums of a. out2 may be a itself (each lane reads a[i] before it writes i)."""
    b, lane = wp.tid()
    carry = offsets[b]
    base = b * chunk
    end = wp.min(base + chunk, n)
    while base < end:
        i = base + lane
        v = int(0)
        if i < end:
            v = a[i]
        ex, tot = block_exclusive_scan(v)
        if i < end:
            out[i] = carry + ex
            out2[i] = carry + ex
        carry += tot
        base += wp.block_dim()


class IntScan:
    """An exclusive scan of n ints with its block totals preallocated (no allocation per call)."""

    def __init__(self, n: int, device):
        self.n = int(n)
        self.blocks = max((self.n + SCAN_CHUNK - 1) // SCAN_CHUNK, 1)
        self.totals = wp.zeros(self.blocks, dtype=int, device=device)
        self.offsets = wp.zeros(self.blocks, dtype=int, device=device)
        self.zero = wp.zeros(1, dtype=int, device=device)
        self.device = device

    def __call__(self, a, out, out2=None) -> None:
        """out (and out2 where given) = the exclusive prefix sums of a[:n]."""
        dev = self.device
        wp.launch_tiled(int_block_totals, dim=[self.blocks], inputs=[a, self.n], outputs=[self.totals],
                        block_dim=SCAN_BLOCK, device=dev)
        # the blocks' offsets: the totals scanned by one block, then each block's own scan from its offset
        wp.launch_tiled(int_block_scan, dim=[1], inputs=[self.totals, self.blocks, self.blocks, self.zero],
                        outputs=[self.offsets, self.offsets], block_dim=SCAN_BLOCK, device=dev)
        wp.launch_tiled(int_block_scan, dim=[self.blocks], inputs=[a, self.n, SCAN_CHUNK, self.offsets],
                        outputs=[out, out if out2 is None else out2], block_dim=SCAN_BLOCK, device=dev)
