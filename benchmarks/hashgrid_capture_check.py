"""Does a CUDA graph that builds two wp.HashGrids replay both correctly? Each grid answers a ball
query around its own points, counted against brute force: plain launches, then the same work
captured and replayed. Session 9 found, reading Warp 1.19's native/hashgrid.cpp, that
hash_grid_update_device copies its descriptor from one static host variable with
cudaMemcpyAsync, which a graph replays from that variable: every grid of the graph would get the
last one's descriptor. warpcrash's broad phase no longer uses wp.HashGrid for that reason
(kernels/contact.py, SegmentGrid); this script is the 5-second check on a GPU.

    python benchmarks/hashgrid_capture_check.py [--device cuda:0]
"""
from __future__ import annotations

import argparse

import numpy as np
import warp as wp


@wp.kernel
def count_within(grid: wp.uint64, p: wp.vec3, r: float, pts: wp.array(dtype=wp.vec3), out: wp.array(dtype=int),
                 k: int):
    # points of pts within r of p, as the grid finds them (an index beyond pts counts 1000)
    q = wp.hash_grid_query(grid, p, r)
    i = int(0)
    c = int(0)
    while wp.hash_grid_query_next(q, i):
        if i < pts.shape[0]:
            if wp.length(pts[i] - p) <= r:
                c += 1
        else:
            c += 1000
    out[k] = c


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--device", default="cuda:0")
    a = ap.parse_args()
    wp.config.quiet = True
    dev = wp.get_device(a.device)
    rng = np.random.default_rng(0)
    pa = rng.uniform(0.0, 10.0, (500, 3)).astype(np.float32)
    pb = rng.uniform(0.0, 100.0, (5000, 3)).astype(np.float32)
    A, B = wp.array(pa, dtype=wp.vec3, device=dev), wp.array(pb, dtype=wp.vec3, device=dev)
    ga, gb = wp.HashGrid(16, 16, 16, device=dev), wp.HashGrid(32, 32, 32, device=dev)
    ga.reserve(len(pa))
    gb.reserve(len(pb))
    out = wp.zeros(2, dtype=int, device=dev)

    def work():
        ga.build(A, 2.0)
        gb.build(B, 10.0)
        wp.launch(count_within, 1, inputs=[ga.id, wp.vec3(5.0, 5.0, 5.0), 2.0, A, out, 0], device=dev)
        wp.launch(count_within, 1, inputs=[gb.id, wp.vec3(50.0, 50.0, 50.0), 10.0, B, out, 1], device=dev)

    brute = [int((np.linalg.norm(pa - 5.0, axis=1) <= 2.0).sum()), int((np.linalg.norm(pb - 50.0, axis=1) <= 10.0).sum())]
    work()
    plain = out.numpy().tolist()
    with wp.ScopedCapture(device=dev) as cap:
        work()
    out.zero_()
    wp.capture_launch(cap.graph)
    replayed = out.numpy().tolist()
    print(f"device {dev}: brute force {brute}, plain {plain}, captured and replayed {replayed}")
    print("replay", "agrees" if replayed == brute else "DIFFERS: wp.HashGrid builds are not safe to capture together")


if __name__ == "__main__":
    main()
