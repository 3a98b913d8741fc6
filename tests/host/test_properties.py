"""Property tests of the bound C++ core: tension closure against a linear-
programming oracle, kinematic round trips, and derivatives against finite
differences (issue 2, point 5)."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

import cdra
from cdra import core
from cdra.arm import DEFAULT_IK_SAMPLES
from cdra_arm import arm_file

Array = npt.NDArray[np.float64]
MARGIN = 1e-3  # draws closer than this to a verdict change are not tested
PROPERTY_SETTINGS = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])


# --- the oracle --------------------------------------------------------------


def max_min_tension(a: Array) -> float:
    """s* = max s subject to A t = 0, t_i >= s, sum(t) <= 1 (HiGHS)."""
    n, m = a.shape
    c = np.zeros(m + 1)
    c[-1] = -1.0  # maximise s
    a_eq = np.hstack([a, np.zeros((n, 1))])
    a_ub = np.vstack([np.hstack([-np.eye(m), np.ones((m, 1))]), np.append(np.ones(m), 0.0)])
    b_ub = np.append(np.zeros(m), 1.0)
    res = linprog(c, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=np.zeros(n), bounds=[(None, None)] * (m + 1))
    assert res.status == 0, res.message
    return -res.fun


def lp_tension_closed(a: Array) -> bool:
    """The oracle: closed iff rank(A) = n and s* > 0 (a strictly positive null vector)."""
    return bool(np.linalg.matrix_rank(a) == a.shape[0] and max_min_tension(a) > 1e-9)


def separation_margin(u: Array) -> float:
    """delta* = max delta subject to v . u_i >= delta for all columns, |v_j| <= 1:
    positive iff a hyperplane has every column strictly on one side."""
    n, m = u.shape
    c = np.zeros(n + 1)
    c[-1] = -1.0
    a_ub = np.hstack([-u.T, np.ones((m, 1))])
    res = linprog(c, A_ub=a_ub, b_ub=np.zeros(m), bounds=[(-1.0, 1.0)] * n + [(None, None)])
    assert res.status == 0, res.message
    return -res.fun


def robust(a: Array) -> bool:
    """Whether the verdict of A survives any perturbation of relative size MARGIN.

    Closure does not change when columns are scaled by positive factors or
    zero columns are dropped, so the margins are measured on the unit non-zero
    columns: closed robustly if s* and the n-th singular value exceed MARGIN,
    not closed robustly if the columns are strictly separable by MARGIN.
    """
    norms = np.linalg.norm(a, axis=0)
    scale = norms.max()
    if scale == 0.0 or np.any((norms > 0) & (norms < MARGIN * scale)):
        return False  # all zero, or a column that is nearly but not exactly zero
    u = a[:, norms > 0] / norms[norms > 0]
    if u.shape[1] < a.shape[0]:
        return True  # fewer useful columns than n: never closed
    sigma = np.linalg.svd(u, compute_uv=False)
    closed_margin = min(max_min_tension(u), sigma[a.shape[0] - 1])
    return closed_margin > MARGIN or separation_margin(u) > MARGIN


def core_closed(a: Array) -> bool:
    return core.tension_closure(np.ascontiguousarray(a)) == core.ClosureVerdict.CLOSED


# --- strategies --------------------------------------------------------------


@st.composite
def structure_matrices(draw: st.DrawFn) -> Array:
    """Random n x m structure matrices, n in {1, 3}, m = n+1..8, with column
    magnitudes over three decades, a bias that makes non-closed draws common,
    and the degenerate columns the §4.3.3 prechecks handle (zero, parallel,
    antiparallel)."""
    n = draw(st.sampled_from([1, 3]))
    m = draw(st.integers(n + 1, 8))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    a = rng.normal(size=(n, m))
    if draw(st.booleans()):
        # Balanced by construction: A t = 0 for a positive t, so usually closed.
        t = rng.uniform(0.1, 1.0, size=m)
        a[:, -1] = -(a[:, :-1] @ t[:-1]) / t[-1]
    a /= np.linalg.norm(a, axis=0)
    d = rng.normal(size=n)
    a = a + draw(st.one_of(st.just(0.0), st.floats(0.0, 1.5))) * (d / np.linalg.norm(d))[:, None]
    a *= 10.0 ** rng.uniform(0.0, 3.0, size=m)
    for kind in draw(st.lists(st.sampled_from(["zero", "parallel", "antiparallel"]), max_size=min(2, m - 1))):
        j, k = rng.choice(m, size=2, replace=False)
        factor = 10.0 ** rng.uniform(-1.0, 1.0)
        a[:, j] = {"zero": 0.0, "parallel": factor, "antiparallel": -factor}[kind] * a[:, k]
        event(kind)
    return a


def random_rotation(rng: np.random.Generator) -> Array:
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def ball_points(rng: np.random.Generator, m: int, r_min: float, r_max: float, planar: bool) -> Array:
    p = rng.normal(size=(3, m))
    if planar:
        p[1] = 0.0  # a revolute module acts in the x-z plane (§3.2)
    return p / np.linalg.norm(p, axis=0) * rng.uniform(r_min, r_max, size=m)


@st.composite
def module_postures(draw: st.DrawFn) -> tuple[core.ModuleGeometry, Array]:
    """A random module (base points 60-150 mm, platform points 30-90 mm from
    the joint centre) at a random orientation."""
    joint = draw(st.sampled_from(["revolute", "spherical"]))
    n = 1 if joint == "revolute" else 3
    m = draw(st.integers(n + 1, 8))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    revolute = joint == "revolute"
    base = ball_points(rng, m, 60.0, 150.0, revolute)
    platform = ball_points(rng, m, 30.0, 90.0, revolute)
    g = core.ModuleGeometry(joint, base, platform, np.full(3, -math.pi), np.full(3, math.pi))
    r = core.module_rotation(g, np.array([rng.uniform(-math.pi, math.pi)])) if revolute else random_rotation(rng)
    return g, r


@st.composite
def prototype_postures(draw: st.DrawFn) -> tuple[str, Array]:
    """A module of the prototype at joint coordinates over (and beyond) its range."""
    name = draw(st.sampled_from(cdra.MODULE_NAMES))
    angle = st.floats(-math.pi, math.pi)
    q = [draw(angle)] if name == "elbow" else [draw(angle), draw(st.floats(0.0, 2.5)), draw(angle)]
    return name, np.array(q)


# --- tension closure against the LP oracle -----------------------------------


@PROPERTY_SETTINGS
@given(structure_matrices())
def test_closure_matches_lp_on_random_structure_matrices(a: Array) -> None:
    assume(robust(a))
    expected = lp_tension_closed(a)
    event(f"n={a.shape[0]} closed={expected}")
    assert core_closed(a) == expected, core.verdict_text(core.tension_closure(a))


@PROPERTY_SETTINGS
@given(module_postures())
def test_closure_matches_lp_on_random_module_geometries(posture: tuple[core.ModuleGeometry, Array]) -> None:
    g, r = posture
    a = core.structure_matrix(g, r)
    assume(robust(a))
    expected = lp_tension_closed(a)
    event(f"{g.joint} closed={expected}")
    assert core_closed(a) == expected


@PROPERTY_SETTINGS
@given(prototype_postures())
def test_closure_matches_lp_on_the_prototype(arm: cdra.Arm, posture: tuple[str, Array]) -> None:
    name, q = posture
    report = arm.closure(name, q)
    assume(robust(report.structure_matrix))
    expected = lp_tension_closed(report.structure_matrix)
    event(f"{name} closed={expected}")
    assert report.tension_closure == expected


@settings(max_examples=100, deadline=None)
@given(st.integers(4, 8), st.integers(0, 2**32 - 1))
def test_coplanar_columns_are_never_closed(m: int, seed: int) -> None:
    """rank(A) < n (4.4): columns in a plane, even if they positively span it."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(3, m))
    a[2] = 0.0
    assert not lp_tension_closed(a)
    assert not core_closed(a)
    assert not core_closed(random_rotation(rng) @ a)  # the plane need not be a coordinate plane


def test_oracle_draws_cover_both_verdicts() -> None:
    """The strategies above exercise closed and non-closed cases alike."""
    rng = np.random.default_rng(7)
    verdicts = []
    for _ in range(200):
        n = int(rng.choice([1, 3]))
        m = int(rng.integers(n + 1, 9))
        a = rng.normal(size=(n, m)) + rng.uniform(0, 2) * rng.normal(size=(n, 1))
        if robust(a):
            verdicts.append(lp_tension_closed(a))
            assert core_closed(a) == verdicts[-1]
    assert 0.2 < np.mean(verdicts) < 0.8


# --- kinematics ----------------------------------------------------------------


@st.composite
def arm_joints(draw: st.DrawFn, margin: float = 0.0) -> dict[str, Array]:
    """Joint coordinates within the prototype's limits, shrunk by `margin` of each range."""
    spec = arm_file.load()
    out = {}
    for name in cdra.MODULE_NAMES:
        m = spec.modules[name]
        ranges = list(zip(m.lower, m.upper, strict=True))[: m.dof]
        out[name] = np.array([draw(st.floats(a + margin * (b - a), b - margin * (b - a))) for a, b in ranges])
    return out


def feasible_joints(arm: cdra.Arm, joints: dict[str, Array]) -> bool:
    return all(arm.closure(n, joints[n]).tension_closure for n in cdra.MODULE_NAMES)


@settings(max_examples=150, deadline=None)
@given(arm_joints())
def test_ik_fk_round_trip_on_random_configurations(arm: cdra.Arm, joints: dict[str, Array]) -> None:
    """FK(IK(pose)) = pose (1e-9 mm) for every reachable pose, feasible or not."""
    pose = arm.tool_pose(joints)
    ik = arm.ik(pose)
    fk = arm.fk(ik.lengths)
    np.testing.assert_allclose(fk.pose[:3, 3], pose[:3, 3], atol=1e-9)  # mm
    np.testing.assert_allclose(fk.pose[:3, :3], pose[:3, :3], atol=1e-12)
    assert fk.residual_mm < 1e-9
    for name in cdra.MODULE_NAMES:
        np.testing.assert_allclose(fk.rotations[name], ik.rotations[name], atol=1e-12)


def widest_feasible_arc(arm: cdra.Arm, pose: Array, n: int = 720) -> float:
    """The longest arc of theta_os2 (rad) on which the IK's posture is feasible, from
    n equally spaced angles (a lower bound: the arc between the outer feasible samples)."""
    feasible = np.array([arm.ik(pose, theta_os2=2 * math.pi * k / n).feasible for k in range(n)])
    if feasible.all():
        return 2 * math.pi
    run, best = 0, 0
    for f in np.concatenate([feasible, feasible]):  # twice round: arcs through 0
        run = run + 1 if f else 0
        best = max(best, run)
    return 2 * math.pi * max(best - 1, 0) / n


@settings(max_examples=100, deadline=None)
@given(arm_joints())
def test_ik_finds_a_feasible_posture_on_any_arc_wider_than_its_grid(arm: cdra.Arm, joints: dict[str, Array]) -> None:
    """arm_ik.h samples theta_os2 every 2 pi / 72 before refining, so it must find a
    feasible posture whenever the feasible angles include an arc longer than that."""
    assume(feasible_joints(arm, joints))
    pose = arm.tool_pose(joints)
    assume(widest_feasible_arc(arm, pose) > 2 * math.pi / DEFAULT_IK_SAMPLES)
    ik = arm.ik(pose)
    assert ik.feasible, ik.reasons


@pytest.mark.parametrize(
    "joints",
    [
        # shoulder tilt 0.3 deg below its 140 deg limit: feasible for theta_os2 in [5.780, 5.806]
        ([3.0, 2.4375, 1.5625], [1.0], [0.0, 0.0, 0.0]),
        # well inside the limits: feasible for theta_os2 in [1.072, 1.116]
        ([0.0, 0.75, 1.03125], [1.0], [0.0, 0.5, 1.03125]),
    ],
)
def test_ik_finds_a_narrow_feasible_arc(arm: cdra.Arm, joints: tuple[list[float], ...]) -> None:
    """Arcs narrower than the 5 deg grid are found by the 1 deg second look (arm_ik.h)."""
    q = {name: np.array(v) for name, v in zip(cdra.MODULE_NAMES, joints, strict=True)}
    assert feasible_joints(arm, q)
    assert arm.ik(arm.tool_pose(q)).feasible


@settings(max_examples=150, deadline=None)
@given(arm_joints())
def test_ik_with_a_given_theta_os2_reproduces_the_pose(arm: cdra.Arm, joints: dict[str, Array]) -> None:
    pose = arm.tool_pose(joints)
    for theta in (0.0, 1.0, 4.0):
        ik = arm.ik(pose, theta_os2=theta)
        np.testing.assert_allclose(arm.tool_pose(ik.joints), pose, atol=1e-9)
        # the wrist joint centre does not move with theta_os2 (3.41)
        assert ik.theta_os2 == theta


@settings(max_examples=200, deadline=None)
@given(prototype_postures())
def test_module_fk_round_trip(arm: cdra.Arm, posture: tuple[str, Array]) -> None:
    name, q = posture
    module = arm.modules[name]
    r = module.rotation(q)
    assume(module.closure(q).tension_closure)
    fk = module.fk(module.lengths(q))
    assert fk.residual_mm < 1e-9
    np.testing.assert_allclose(fk.rotation, r, atol=1e-9)


@settings(max_examples=200, deadline=None)
@given(st.floats(-3.1, 3.1), st.floats(0.01, math.pi - 0.01), st.floats(-3.1, 3.1))
def test_tilt_torsion_both_ways(phi: float, theta: float, sigma: float) -> None:
    q = np.array([phi, theta, sigma])
    r = core.tilt_torsion_rotation(q)
    np.testing.assert_allclose(core.tilt_torsion_angles(r), q, atol=1e-9)
    np.testing.assert_allclose(core.tilt_torsion_e(q) @ core.tilt_torsion_s(q), np.eye(3), atol=1e-9)


@settings(max_examples=100, deadline=None)
@given(module_postures(), st.integers(0, 2**32 - 1))
def test_jacobian_against_finite_differences(posture: tuple[core.ModuleGeometry, Array], seed: int) -> None:
    """L_dot = J_// omega (3.20): omega in base axes, rotation R -> exp(omega^ t) R."""
    g, r = posture
    rng = np.random.default_rng(seed)
    omega = rng.normal(size=3)
    if g.joint == "revolute":
        omega[[0, 2]] = 0.0
    h = 1e-6
    fd = (core.cable_lengths(g, core.exp_so3(h * omega) @ r) - core.cable_lengths(g, core.exp_so3(-h * omega) @ r)) / (
        2 * h
    )
    j = core.jacobian(g, r)
    dof_omega = omega[[1]] if g.joint == "revolute" else omega
    np.testing.assert_allclose(j @ dof_omega, fd, atol=1e-6)
    np.testing.assert_allclose(core.structure_matrix(g, r), -j.T)  # (4.2)


@settings(max_examples=100, deadline=None)
@given(module_postures())
def test_null_space_and_sci(posture: tuple[core.ModuleGeometry, Array]) -> None:
    g, r = posture
    a = core.structure_matrix(g, r)
    assume(np.linalg.svd(a, compute_uv=False)[-1] > 1e-6 * np.abs(a).max())
    ns = core.null_space(a)
    assert ns.shape == (g.cables, g.cables - g.dof)
    np.testing.assert_allclose(a @ ns, 0.0, atol=1e-9 * np.abs(a).max())
    np.testing.assert_allclose(np.linalg.norm(ns, axis=0), 1.0)
    assert np.linalg.matrix_rank(ns) == g.cables - g.dof
    sci = core.stiffness_condition_index(core.stiffness(a, core.cable_lengths(g, r), 2.5))
    assert 0.0 <= sci <= 1.0


def test_tension_closed_helper_accepts_a_1xm_list() -> None:
    # §4.3.5(a): A = [-82.19, 82.19] is closed, [-10.85, -44.72] is not.
    assert cdra.tension_closed([-82.19, 82.19])
    assert not cdra.tension_closed([-10.85, -44.72])
    np.testing.assert_allclose(core.null_space(np.array([[-82.19, 82.19]])), [[math.sqrt(0.5)], [math.sqrt(0.5)]])


@pytest.mark.parametrize("name", cdra.MODULE_NAMES)
def test_bad_shapes_raise_value_error(arm: cdra.Arm, name: str) -> None:
    module = arm.modules[name]
    with pytest.raises(ValueError, match="expected"):
        module.lengths(np.zeros(module.dof + 1))
    with pytest.raises(ValueError, match="structure matrix"):
        core.tension_closure(np.zeros((2, 4)))
