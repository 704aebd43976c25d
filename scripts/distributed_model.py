#!/usr/bin/env python3
"""The speed-up model of docs/distributed.md: a distributed render's time at N nodes from the
phases of a measured single-node render and the message sizes of a measured 2-process render.

  T(N) = launch + parse + bvh + write                        (replicated or rank 0 only)
       + work / N                                           (the split phases)
       + collectives * (N - 1) * latency                    (ring allgathers)
       + (N - 1) / N * (shared + pixels) / bandwidth        (each node receives the others' part)

usage: scripts/distributed_model.py ONE.json TWO.json [--launch S]
ONE.json: `lmm render --stats-json` of the job on one node without mpirun;
TWO.json: the same job under `mpirun -np 2` (its "distributed" section gives the bytes).
"""
import argparse
import json

NETWORKS = [  # name, bandwidth (bytes/s), latency (s)
    ("10 GbE", 1.25e9, 20e-6),
    ("100 Gb/s InfiniBand", 12.5e9, 2e-6),
]
NODES = [1, 2, 4, 8, 16, 32, 64]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("one")
    parser.add_argument("two")
    parser.add_argument("--launch", type=float, default=0.6,
                        help="seconds mpirun and MPI_Init add (measured: mpirun -np 1 - plain)")
    args = parser.parse_args()
    one = json.load(open(args.one))
    two = json.load(open(args.two))
    phases = one["phases"]
    serial = phases["parse_s"] + phases["bvh_build_s"] + phases["write_s"]
    work = phases["total_s"] - serial
    d = two["distributed"]
    r0, r1 = d["rank_0"], d["rank_1"]
    # Rank 0 sends only its share of the allgathers; rank 1 sends its share and its pixels.
    shared = 2.0 * r0["bytes_sent"]
    pixels = 2.0 * max(0.0, r1["bytes_sent"] - r0["bytes_sent"])
    collectives = r0["messages"]
    print(f"one node: {phases['total_s']:.2f} s = replicated {serial:.2f} s "
          f"(parse {phases['parse_s']:.2f}, BVH {phases['bvh_build_s']:.2f}, "
          f"write {phases['write_s']:.2f}) + split {work:.2f} s; launch {args.launch:.2f} s")
    print(f"shared by allgathers {shared / 1e6:.0f} MB, pixels to rank 0 {pixels / 1e6:.0f} MB, "
          f"{collectives} collective calls\n")
    print("| nodes | " + " | ".join(f"{n} time | {n} speed-up" for n, _, _ in NETWORKS) + " |")
    print("|---|" + "---|---|" * len(NETWORKS))
    for nodes in NODES:
        cells = []
        for _, bandwidth, latency in NETWORKS:
            if nodes == 1:
                t = phases["total_s"]
            else:
                moved = (nodes - 1) / nodes * (shared + pixels) / bandwidth
                t = (args.launch + serial + work / nodes + collectives * (nodes - 1) * latency +
                     moved)
            cells += [f"{t:.2f} s", f"{phases['total_s'] / t:.2f}"]
        print(f"| {nodes} | " + " | ".join(cells) + " |")
    limit = phases["total_s"] / (args.launch + serial + (shared + pixels) / NETWORKS[0][1])
    print(f"\nthe limit at many nodes on {NETWORKS[0][0]}: {limit:.1f}x")


if __name__ == "__main__":
    main()
