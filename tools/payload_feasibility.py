#!/usr/bin/env python3
"""The fraction of random poses of the arm that are statically feasible with a payload.

Poses are uniform in the joint coordinates within the arm file's limits (seeded); a pose is feasible
when every module holds the distal links and the payload at the tool point with tensions within
[t_min, t_max] (cdra.statics.arm_statics, the controllers' own optimiser). Usage:

    payload_feasibility.py [--poses N] [--seed S] [--tmax N] [--payloads KG ...] [--arm FILE] [--json]
"""

from __future__ import annotations

import argparse
import json
import sys

import cdra
from cdra.statics import feasible_fraction


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=2000, help="random poses per payload (default 2000)")
    parser.add_argument("--seed", type=int, default=8, help="random seed (default 8)")
    parser.add_argument("--tmin", type=float, default=None, help="N (default the controller's)")
    parser.add_argument("--tmax", type=float, default=250.0, help="N (default 250, the actuator's rating, §5.2.1)")
    parser.add_argument("--payloads", type=float, nargs="+", default=[0.0, 1.0, 2.0, 5.0], help="kg")
    parser.add_argument("--arm", default=None, help="arm file (default the thesis prototype)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args(argv)
    arm = cdra.Arm.load(args.arm)
    rows = {kg: feasible_fraction(arm, kg, args.poses, args.seed, args.tmin, args.tmax) for kg in args.payloads}
    if args.json:
        print(json.dumps({"poses": args.poses, "seed": args.seed, "t_max": args.tmax, "feasible": rows}))
    else:
        print(f"{args.poses} poses, seed {args.seed}, t_max {args.tmax:g} N")
        empty = rows.get(0.0)
        for kg, f in rows.items():
            relative = f" ({100 * f / empty:.0f} % of the empty arm's)" if empty and kg else ""
            print(f"payload {kg:g} kg: {100 * f:.1f} % feasible{relative}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
