"""`make bench`: cdra against peer libraries, on the same inputs, in one run.

Three operations, each timed through cdra's Python API ("ours"), through a
peer, and in C++ alone (bench/cdra_bench.cc, "cpp"):

- arm IK: ``Arm.ik`` (which also optimises theta_os2 and checks limits and
  tension closure) against roboticstoolbox-python's ``ikine_LM`` on the
  equivalent 7R chain (ZYZ, Y, ZYZ) built from the arm file;
- module FK: the shoulder's closed form (``Module.fk``) against a
  least-squares FK (scipy ``least_squares``) on the same lengths;
- tension closure: ``cdra.tension_closed`` against a feasibility LP
  (scipy ``linprog``, HiGHS) on the same structure matrices.

Inputs are random feasible poses made through the API from a fixed seed.
Times are seconds per call, the median over repeated passes over all inputs.
Prints a table and writes one JSON object per line:
{"name", "ours_s", "peer_s", "ratio" (= peer_s / ours_s), "cpp_s", "goal", ...}.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from roboticstoolbox import ET, ETS
from scipy.optimize import least_squares, linprog

import cdra
from cdra_arm.arm_file import Transform

FloatArray = np.ndarray


@dataclass(frozen=True)
class Inputs:
    poses: list[FloatArray]  # feasible tool poses T_OF, 4x4, mm
    fk_lengths: list[FloatArray]  # shoulder cable lengths at those postures, mm
    fk_truth: list[FloatArray]  # the shoulder rotations they came from
    structure_matrices: list[FloatArray]  # shoulder A at random postures within the limits


@dataclass(frozen=True)
class Result:
    name: str
    ours_s: float
    peer_s: float
    cpp_s: float
    goal: float
    count: int
    ours_positive: int  # feasible / solved / closed, as ours counts them
    peer_positive: int
    cpp_positive: int
    note: str

    @property
    def ratio(self) -> float:
        return self.peer_s / self.ours_s

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "ours_s": self.ours_s,
            "peer_s": self.peer_s,
            "ratio": self.ratio,
            "cpp_s": self.cpp_s,
            "goal": self.goal,
            "count": self.count,
            "ours_positive": self.ours_positive,
            "peer_positive": self.peer_positive,
            "cpp_positive": self.cpp_positive,
            "note": self.note,
        }


def per_call(run: Callable[[], int], calls: int, repeats: int) -> tuple[float, int]:
    """Seconds per call (median over `repeats` passes) and the pass's count of positives."""
    times = []
    positive = 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        positive = int(run())
        times.append((time.perf_counter() - t0) / calls)
    return statistics.median(times), positive


def random_joints(arm: cdra.Arm, rng: np.random.Generator) -> dict[str, FloatArray]:
    """Joint coordinates drawn uniformly within each module's limits."""
    joints = {}
    for name, module in arm.spec.modules.items():
        lo, hi = np.array(module.lower[: module.dof]), np.array(module.upper[: module.dof])
        joints[name] = rng.uniform(lo, hi)
    return joints


def make_inputs(arm: cdra.Arm, count: int, seed: int) -> Inputs:
    """`count` feasible tool poses (rejection sampling through the API) and module inputs."""
    rng = np.random.default_rng(seed)
    poses, fk_lengths, fk_truth, matrices = [], [], [], []
    shoulder = arm.module("shoulder")
    while len(poses) < count:
        joints = random_joints(arm, rng)
        matrices.append(shoulder.structure_matrix(joints["shoulder"]))
        pose = arm.tool_pose(joints)
        sol = arm.ik(pose)
        if sol.feasible:
            poses.append(pose)
            fk_lengths.append(sol.lengths["shoulder"])
            fk_truth.append(sol.rotations["shoulder"])
    return Inputs(poses, fk_lengths, fk_truth, matrices[:count])


def write_cpp_inputs(inputs: Inputs, path: Path) -> None:
    """The same inputs for cdra_bench (format in bench/cdra_bench.cc)."""
    shoulder_index = cdra.MODULE_NAMES.index("shoulder")
    lines = ["ik " + " ".join(repr(float(x)) for x in pose.reshape(-1)) for pose in inputs.poses]
    lines += [
        f"fk {shoulder_index} {len(lengths)} " + " ".join(repr(float(x)) for x in lengths)
        for lengths in inputs.fk_lengths
    ]
    lines += [
        f"closure {a.shape[0]} {a.shape[1]} " + " ".join(repr(float(x)) for x in a.reshape(-1))
        for a in inputs.structure_matrices
    ]
    path.write_text("\n".join(lines) + "\n")


def run_cpp(binary: Path, inputs_path: Path, repeats: int) -> dict[str, dict[str, Any]]:
    out = subprocess.run([str(binary), str(inputs_path), str(repeats)], check=True, capture_output=True, text=True)
    return {row["name"]: row for row in map(json.loads, out.stdout.splitlines())}


# --- arm IK -----------------------------------------------------------------


def translation_ets(t: Transform) -> list[ET]:
    """A fixed translation as elementary transforms; the peer chain has no fixed rotations."""
    if not np.allclose(t.rotation, np.eye(3)):
        raise SystemExit("bench: the peer 7R chain supports translation-only mounts; this arm file rotates one")
    return [axis(value) for axis, value in zip((ET.tx, ET.ty, ET.tz), t.translation, strict=True) if value != 0.0]


def peer_chain(arm: cdra.Arm) -> ETS:
    """The equivalent 7R chain: Rz Ry Rz per spherical module (R = Rz(phi) Ry(theta) Rz(sigma - phi),
    3.23, is ZYZ Euler), Ry for the elbow (3.11), mounts and tool from the arm file (mm). For the
    prototype: tz(72) Rz Ry Rz tz(300) Ry tz(200) Rz Ry Rz tz(75)."""
    ets: list[ET] = []
    for name in cdra.MODULE_NAMES:
        m = arm.spec.modules[name]
        ets += translation_ets(m.mount)
        ets += [ET.Rz(), ET.Ry(), ET.Rz()] if m.joint == "spherical" else [ET.Ry()]
    ets += translation_ets(arm.spec.tool)
    # One flat left-to-right product of fresh factors numbers the joints q0..q6 in chain order.
    chain = ETS()
    for et in ets:
        chain *= et
    return chain


def bench_ik(arm: cdra.Arm, inputs: Inputs, cpp: dict[str, Any], repeats: int) -> Result:
    chain = peer_chain(arm)
    poses = inputs.poses

    def ours() -> int:
        return sum(arm.ik(pose).feasible for pose in poses)

    def peer() -> int:
        # The peer's own defaults (random restarts, seeded), without joint limits: the 7R chain's
        # Euler-angle boxes are not the arm's limits, and leaving them out only helps the peer.
        return sum(bool(chain.ikine_LM(pose, joint_limits=False, seed=0).success) for pose in poses)

    ours_s, ours_n = per_call(ours, len(poses), repeats)
    peer_s, peer_n = per_call(peer, len(poses), max(1, repeats // 3))
    worst = max(
        float(np.linalg.norm(chain.fkine(chain.ikine_LM(p, joint_limits=False, seed=0).q).A[:3, 3] - p[:3, 3]))
        for p in poses
    )
    note = f"peer solved {peer_n}/{len(poses)}, worst position error {worst:.1e} mm"
    return Result("arm_ik", ours_s, peer_s, cpp["cpp_s"], 10.0, len(poses), ours_n, peer_n, cpp["positive"], note)


# --- module FK --------------------------------------------------------------


def rodrigues(w: FloatArray) -> FloatArray:
    angle = float(np.linalg.norm(w))
    if angle < 1e-12:
        return np.eye(3)
    k = w / angle
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * kx + (1.0 - math.cos(angle)) * kx @ kx


def peer_module_fk(base: FloatArray, platform: FloatArray, lengths: FloatArray) -> FloatArray:
    """Least-squares FK from the home pose: the rotation vector w minimising sum (|R(w) p_i - b_i| - l_i)^2."""

    def residual(w: FloatArray) -> FloatArray:
        return np.linalg.norm(rodrigues(w) @ platform - base, axis=0) - lengths

    return rodrigues(least_squares(residual, np.zeros(3)).x)


def bench_fk(arm: cdra.Arm, inputs: Inputs, cpp: dict[str, Any], repeats: int) -> Result:
    shoulder = arm.module("shoulder")
    spec = arm.spec.modules["shoulder"]
    base, platform = np.array(spec.base).T, np.array(spec.platform).T
    lengths = inputs.fk_lengths

    def ours() -> int:
        return sum(shoulder.fk(ls).residual_mm < 1e-6 for ls in lengths)

    def peer() -> int:
        return sum(
            np.linalg.norm(peer_module_fk(base, platform, ls) - truth) < 1e-6
            for ls, truth in zip(lengths, inputs.fk_truth, strict=True)
        )

    ours_s, ours_n = per_call(ours, len(lengths), repeats)
    peer_s, peer_n = per_call(peer, len(lengths), max(1, repeats // 3))
    note = f"peer found the true pose {peer_n}/{len(lengths)} from home"
    return Result("module_fk", ours_s, peer_s, cpp["cpp_s"], 100.0, len(lengths), ours_n, peer_n, cpp["positive"], note)


# --- tension closure --------------------------------------------------------


def peer_closed(a: FloatArray) -> bool:
    """Tension closure as an LP: rank A = n and some t >= 1 (any t > 0, scaled) has A t = 0 (4.3-4.4)."""
    n, m = a.shape
    if np.linalg.matrix_rank(a) < n:
        return False
    lp = linprog(np.zeros(m), A_eq=a, b_eq=np.zeros(n), bounds=[(1.0, None)] * m, method="highs")
    return lp.status == 0


def bench_closure(inputs: Inputs, cpp: dict[str, Any], repeats: int) -> Result:
    matrices = inputs.structure_matrices

    def ours() -> int:
        return sum(cdra.tension_closed(a) for a in matrices)

    def peer() -> int:
        return sum(peer_closed(a) for a in matrices)

    ours_s, ours_n = per_call(ours, len(matrices), repeats)
    peer_s, peer_n = per_call(peer, len(matrices), max(1, repeats // 3))
    note = f"verdicts: ours {ours_n} closed, LP {peer_n} closed of {len(matrices)}"
    return Result(
        "tension_closure", ours_s, peer_s, cpp["cpp_s"], 100.0, len(matrices), ours_n, peer_n, cpp["positive"], note
    )


# --- report -----------------------------------------------------------------


def seconds(s: float) -> str:
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6)):
        if s >= scale:
            return f"{s / scale:.3g} {unit}"
    return f"{s / 1e-9:.3g} ns"


def table(results: Sequence[Result]) -> str:
    head = f"{'operation':<16} {'ours (Python)':>14} {'ours (C++)':>12} {'peer':>12} {'ratio':>8} {'goal':>7}"
    rows = [head, "-" * len(head)]
    for r in results:
        mark = "" if r.ratio >= r.goal else "  (below goal)"
        rows.append(
            f"{r.name:<16} {seconds(r.ours_s):>14} {seconds(r.cpp_s):>12} {seconds(r.peer_s):>12} "
            f"{r.ratio:>7.1f}x {r.goal:>6.0f}x{mark}"
        )
    rows += [f"  {r.name}: {r.note}" for r in results]
    return "\n".join(rows)


def agreement_errors(results: Sequence[Result]) -> list[str]:
    """Ours through Python and in C++ ran the same code on the same inputs: their answers must agree."""
    return [
        f"{r.name}: Python API counted {r.ours_positive}, C++ {r.cpp_positive} of {r.count}"
        for r in results
        if r.ours_positive != r.cpp_positive
    ]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpp", type=Path, required=True, help="the cdra_bench executable")
    parser.add_argument("--out", type=Path, required=True, help="where to write the JSON lines")
    parser.add_argument("--count", type=int, default=50, help="inputs per operation")
    parser.add_argument("--repeats", type=int, default=9, help="passes over the inputs (peers: a third)")
    parser.add_argument("--seed", type=int, default=20080101)
    args = parser.parse_args(argv)

    arm = cdra.Arm.load()
    inputs = make_inputs(arm, args.count, args.seed)
    inputs_path = args.out.with_name("bench_inputs.txt")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_cpp_inputs(inputs, inputs_path)
    cpp = run_cpp(args.cpp, inputs_path, 3 * args.repeats)

    results = [
        bench_ik(arm, inputs, cpp["arm_ik"], args.repeats),
        bench_fk(arm, inputs, cpp["module_fk"], args.repeats),
        bench_closure(inputs, cpp["tension_closure"], args.repeats),
    ]
    args.out.write_text("".join(json.dumps(r.to_json()) + "\n" for r in results))
    sys.stdout.write(table(results) + f"\nwrote {args.out}\n")
    errors = agreement_errors(results)
    for e in errors:
        sys.stderr.write(f"bench: {e}\n")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
