"""`cdra tensions` and Module.tensions (docs/cli.md): the controller's minimum-norm tensions
(§5.3.1, 5.1-5.2) checked against what does not share its code: the closed form of §4.3.5(a),
the 1-DOF interval of lambda (4.7), scipy's SLSQP on the full T, the KKT conditions, an LP
verdict, the EDS's defaults read as plain text, and the position cables by enumeration."""

from __future__ import annotations

import configparser
import itertools
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from scipy.linalg import null_space
from scipy.optimize import linprog, minimize

import cdra
from cdra_protocol import od_model
from host_testing import one_error_line, one_json, run_cli

FloatArray = np.ndarray
TIGHT = 1e-6  # N: the agreement the issue asks of an independent solver


def eds_defaults() -> tuple[float, float]:
    """The lower tension level and the command maximum tension, read from the EDS as an INI file
    (not through canopen or the host's reader)."""
    eds = configparser.ConfigParser(strict=False, interpolation=None)
    eds.optionxform = str  # keep the keys' case
    eds.read(od_model.EDS_PATH, encoding="utf-8")

    def default(section: str, name: str) -> float:
        assert eds[section]["ParameterName"] == name, section
        return float(eds[section]["DefaultValue"])

    lower = default("2070sub1", "Lower tension level")
    limit = default("2060sub2", "Maximum tension")
    rating = default("2030sub5", "Maximum tension")
    return lower, min(limit, rating)


def structure(module: cdra.Module, angles: Any) -> FloatArray:
    return np.atleast_2d(module.structure_matrix(angles))


def slsqp_tensions(a: FloatArray, d: FloatArray, t_min: float, t_max: float) -> FloatArray | None:
    """min 1/2 |T|^2 s.t. A T = D, t_min <= T <= t_max by scipy's SLSQP on the full T; None if
    it finds no feasible point."""
    m = a.shape[1]
    res = minimize(
        lambda t: 0.5 * t @ t,
        np.full(m, 0.5 * (t_min + t_max)),
        jac=lambda t: t,
        method="SLSQP",
        bounds=[(t_min, t_max)] * m,
        constraints=[{"type": "eq", "fun": lambda t: a @ t - d, "jac": lambda t: a}],
        options={"ftol": 1e-12, "maxiter": 1000},
    )
    # Status 8 ("positive directional derivative in the line search") is SLSQP stopping at the
    # limit of its own precision, at a point that still has to pass the checks below.
    if res.status not in (0, 8) or np.abs(a @ res.x - d).max() > 1e-6 * (1.0 + np.abs(d).max()):
        return None
    return res.x


def lp_feasible(a: FloatArray, d: FloatArray, t_min: float, t_max: float) -> bool:
    """Whether any tensions within the bounds balance D: an LP (HiGHS) with no objective."""
    lp = linprog(np.zeros(a.shape[1]), A_eq=a, b_eq=d, bounds=[(t_min, t_max)] * a.shape[1], method="highs")
    assert lp.status in (0, 2), lp.message
    return lp.status == 0


def assert_kkt(a: FloatArray, d: FloatArray, t: FloatArray, t_min: float, t_max: float) -> None:
    """T is the minimum-norm point: A T = D, bounds hold, and T = A^T mu + nu with nu_i = 0 on
    free cables, nu_i >= 0 on t_min, nu_i <= 0 on t_max (the gradient of 1/2 |T|^2 is T)."""
    scale = 1.0 + np.abs(d).max()
    np.testing.assert_allclose(a @ t, d, atol=1e-9 * scale)
    assert t.min() >= t_min - 1e-9 and t.max() <= t_max + 1e-9
    on_lower, on_upper = np.isclose(t, t_min, atol=1e-7), np.isclose(t, t_max, atol=1e-7)
    bound = on_lower | on_upper
    basis = np.hstack([a.T, np.eye(len(t))[:, bound]])
    coeffs, *_ = np.linalg.lstsq(basis, t, rcond=None)
    np.testing.assert_allclose(basis @ coeffs, t, atol=1e-7)
    nu = np.zeros(len(t))
    nu[bound] = coeffs[a.shape[0] :]
    assert np.all(nu[on_lower] >= -1e-7) and np.all(nu[on_upper] <= 1e-7), nu


# --- the CLI contract -------------------------------------------------------------


@pytest.mark.parametrize(
    ("module", "angles", "moment", "m"),
    [("shoulder", "0,0.5,0.2", "100,-200,50", 6), ("elbow", "0.7", "300", 2), ("wrist", "0.1,0.4,-0.2", "0,0,0", 6)],
)
def test_json_has_the_four_keys_with_their_types(module: str, angles: str, moment: str, m: int) -> None:
    out = one_json(run_cli("tensions", "--module", module, "--angles", angles, "--moment", moment, "--json"))
    assert {"tensions", "feasible", "position_cables", "conditioning"} <= set(out)
    assert out["feasible"] is True
    assert isinstance(out["tensions"], list) and len(out["tensions"]) == m
    assert all(isinstance(t, float) for t in out["tensions"])
    n = 1 if module == "elbow" else 3
    cables = out["position_cables"]
    assert isinstance(cables, list) and len(cables) == n and all(type(c) is int for c in cables)
    assert cables == sorted(set(cables)) and cables[0] >= 1 and cables[-1] <= m  # 1-based, like the EDS's
    assert isinstance(out["conditioning"], float) and 0.0 < out["conditioning"] <= 1.0


def test_defaults_are_the_controllers_from_the_eds() -> None:
    lower, upper = eds_defaults()
    out = one_json(run_cli("tensions", "--module", "shoulder", "--angles", "0,0.5,0", "--json"))
    assert (out["t_min"], out["t_max"]) == (lower, upper)
    assert min(out["tensions"]) == pytest.approx(lower, abs=1e-9)  # no moment: some cable sits on the level
    explicit = run_cli(
        "tensions",
        "--module",
        "shoulder",
        "--angles",
        "0,0.5,0",
        "--tmin",
        repr(lower),
        "--tmax",
        repr(upper),
        "--json",
    )
    assert one_json(explicit) == out


def test_thesis_one_dof_example_closed_form() -> None:
    """§4.3.5(a) pose I: A = [-82.19, 82.19]. With M_y = 1000 N mm and t_min = 5 N the minimum-norm
    tensions put cable 1 on t_min and A T = D gives cable 2: T = [5, 5 + 1000 / 82.19]."""
    base = np.array([[-100.0, 0.0, -100.0], [100.0, 0.0, -100.0]]).T
    platform = np.array([[-75.0, 0.0, 50.0], [75.0, 0.0, 50.0]]).T
    lim = np.array([-math.pi, 0.0, 0.0])
    example = cdra.Module("example", cdra.core.ModuleGeometry("revolute", base, platform, lim, -lim))
    a = structure(example, [0.0])
    np.testing.assert_allclose(a, [[-82.19, 82.19]], atol=1e-2)  # the thesis cuts 82.199 to 82.19
    r = example.tensions([0.0], [1000.0], t_min=5.0, t_max=200.0)
    assert r.feasible and r.bounds == (-1, 0)
    np.testing.assert_allclose(r.tensions, [5.0, 5.0 + 1000.0 / a[0, 1]], atol=1e-9)
    assert r.tensions[1] == pytest.approx(17.166, abs=1e-3)


def elbow_interval(a: FloatArray, d: float, t_min: float, t_max: float) -> FloatArray | None:
    """The 1-DOF minimum-norm tensions in closed form (4.7): T = A# D + lambda N, N the unit null
    vector; |T|^2 = |A# D|^2 + lambda^2 (A# D is orthogonal to N), so lambda is 0 clamped to the
    interval where every cable is within its bounds; None where that interval is empty."""
    a1, a2 = a[0]
    tp = np.array([a1, a2]) * d / (a1 * a1 + a2 * a2)
    n = np.array([a2, -a1]) / math.hypot(a1, a2)
    lo, hi = -math.inf, math.inf
    for tpi, ni in zip(tp, n, strict=True):
        if abs(ni) < 1e-15:
            if not t_min <= tpi <= t_max:
                return None
            continue
        ends = sorted(((t_min - tpi) / ni, (t_max - tpi) / ni))
        lo, hi = max(lo, ends[0]), min(hi, ends[1])
    if lo > hi:
        return None
    return tp + min(max(0.0, lo), hi) * n


def test_prototype_elbow_matches_its_closed_form(arm: cdra.Arm) -> None:
    elbow = arm.module("elbow")
    lower, upper = eds_defaults()
    rng = np.random.default_rng(11)
    infeasible = on_bound = 0
    for alpha, d in zip(rng.uniform(0.0, 2.4, 60), rng.uniform(-20000.0, 20000.0, 60), strict=True):
        a = structure(elbow, [alpha])
        expected = elbow_interval(a, d, lower, upper)
        r = elbow.tensions([alpha], [d])
        assert r.feasible == (expected is not None), (alpha, d)
        if expected is None:
            infeasible += 1
            assert r.tensions is None
            continue
        on_bound += any(r.bounds)
        np.testing.assert_allclose(r.tensions, expected, atol=1e-9)
    assert infeasible > 5 and on_bound > 20  # both branches were exercised


@pytest.mark.parametrize("bounds", ["eds", "tight"])
@pytest.mark.parametrize("name", ["shoulder", "wrist", "elbow"])
def test_tensions_agree_with_slsqp_and_satisfy_kkt(arm: cdra.Arm, name: str, bounds: str) -> None:
    """At random postures within the limits and random moments; "tight" bounds (5 to 60 N) put
    some of the 3-DOF modules' cables on t_max too."""
    module = arm.module(name)
    spec = arm.spec.modules[name]
    rng = np.random.default_rng(2008)
    lower, upper = eds_defaults() if bounds == "eds" else (5.0, 60.0)
    checked = 0
    worst = 0.0
    on_bounds: set[int] = set()
    for _ in range(60):
        q = rng.uniform(spec.lower[: module.dof], spec.upper[: module.dof])
        d = rng.uniform(-1500.0, 1500.0, module.dof)
        r = module.tensions(q, d, lower, upper) if bounds == "tight" else module.tensions(q, d)
        a = structure(module, q)
        assert r.feasible == lp_feasible(a, d, lower, upper), (q, d)
        if not r.feasible:
            continue
        peer = slsqp_tensions(a, d, lower, upper)
        assert peer is not None, (q, d)
        assert_kkt(a, d, r.tensions, lower, upper)
        worst = max(worst, float(np.abs(r.tensions - peer).max()))
        on_bounds.update(r.bounds)
        checked += 1
    assert checked >= 15
    assert worst < TIGHT, worst
    if bounds == "tight" and module.dof == 3:  # the elbow's minimum-norm pair leans on t_min only
        assert on_bounds == {-1, 0, 1}


def test_position_cables_are_the_best_conditioned_subset(arm: cdra.Arm) -> None:
    """By enumeration: N an orthonormal null basis of A (SVD), N_force its rows of the cables not
    under position control (5.1); the choice maximises N_force's smallest singular value."""
    rng = np.random.default_rng(5)
    for name in ("shoulder", "wrist", "elbow"):
        module, spec = arm.module(name), arm.spec.modules[name]
        for _ in range(10):
            q = rng.uniform(spec.lower[: module.dof], spec.upper[: module.dof])
            a = structure(module, q)
            basis = null_space(a)
            n, m = a.shape

            def conditioning(position: tuple[int, ...], basis: FloatArray = basis, m: int = m) -> float:
                force = [i for i in range(m) if i not in position]
                return float(np.linalg.svd(basis[force], compute_uv=False).min())

            best = max(conditioning(s) for s in itertools.combinations(range(m), n))
            out = one_json(
                run_cli(
                    "tensions",
                    "--module",
                    name,
                    "--angles",
                    ",".join(repr(float(x)) for x in q),
                    "--tmin",
                    "1",
                    "--json",
                )
            )
            assert out["conditioning"] == pytest.approx(best, abs=1e-9)
            chosen = tuple(c - 1 for c in out["position_cables"])
            assert conditioning(chosen) == pytest.approx(best, abs=1e-9)


@pytest.mark.parametrize(("module", "angles", "moment"), [("shoulder", "0,0.5,0", "1e6,0,0"), ("elbow", "0.7", "-1e6")])
def test_a_moment_the_cables_cannot_exert_is_infeasible_not_an_error(module: str, angles: str, moment: str) -> None:
    out = one_json(run_cli("tensions", "--module", module, "--angles", angles, "--moment", moment, "--json"))
    assert out["feasible"] is False
    assert out["tensions"] is None
    assert len(out["position_cables"]) == (1 if module == "elbow" else 3)
    assert 0.0 < out["conditioning"] <= 1.0
    table = run_cli("tensions", "--module", module, "--angles", angles, "--moment", moment)
    assert table.returncode == 0 and "feasible:        no: no tensions within" in table.stdout


def test_the_elbow_takes_my_alone_or_a_moment_about_y() -> None:
    alone = one_json(run_cli("tensions", "--module", "elbow", "--angles", "0.7", "--moment", "800", "--json"))
    about_y = one_json(run_cli("tensions", "--module", "elbow", "--angles", "0.7", "--moment", "0,800,0", "--json"))
    assert alone == about_y and alone["moment"] == [800.0]
    err = one_error_line(run_cli("tensions", "--module", "elbow", "--angles", "0.7", "--moment", "5,800,0"))
    assert "y axis only" in err and "mx = 5" in err
    err = one_error_line(run_cli("tensions", "--module", "elbow", "--angles", "0.7", "--moment", "1,2"))
    assert "moment (elbow" in err and "got 2" in err


def test_a_moment_makes_the_cables_exert_it(arm: cdra.Arm) -> None:
    """A T = D with D from --moment, in the module's base frame, in N mm."""
    out = one_json(
        run_cli("tensions", "--module", "wrist", "--angles", "-0.4,0.5,0", "--moment", "-500,250,90", "--json")
    )
    a = structure(arm.module("wrist"), [-0.4, 0.5, 0.0])
    np.testing.assert_allclose(a @ np.array(out["tensions"]), [-500.0, 250.0, 90.0], atol=1e-9)


def test_human_table() -> None:
    r = run_cli("tensions", "--module", "shoulder", "--angles", "0 0.3 0", "--moment", "0,0,200")
    assert r.returncode == 0 and r.stderr == ""
    lines = r.stdout.splitlines()
    assert lines[0].startswith("module:          shoulder at phi=+0.0000")
    assert "feasible:        yes" in lines
    header = next(i for i, line in enumerate(lines) if line.startswith("cable"))
    assert [line.split()[0] for line in lines[header + 1 :]] == ["1", "2", "3", "4", "5", "6"]
    controls = [line.split()[1] for line in lines[header + 1 :]]
    assert controls.count("position") == 3 and controls.count("tension") == 3


BAD_INPUT: list[tuple[str, list[str], str]] = [
    ("unknown module", ["--module", "knee", "--angles", "0"], "unknown module 'knee'"),
    ("no module", ["--angles", "0"], "--module and --angles are required"),
    ("wrong angle count", ["--module", "shoulder", "--angles", "0,1"], "expected 3 numbers, got 2"),
    ("text angle", ["--module", "elbow", "--angles", "ten"], "angles"),
    ("NaN angle", ["--module", "elbow", "--angles", "nan"], "NaN"),
    ("text moment", ["--module", "elbow", "--angles", "0.5", "--moment", "a lot"], "moment"),
    ("NaN moment", ["--module", "wrist", "--angles", "0,0.5,0", "--moment", "0,nan,0"], "NaN"),
    ("moment count", ["--module", "wrist", "--angles", "0,0.5,0", "--moment", "1,2"], "expected 3 numbers, got 2"),
    ("tmin not a number", ["--module", "elbow", "--angles", "0.5", "--tmin", "x"], "--tmin: expected a number"),
    ("tmax infinite", ["--module", "elbow", "--angles", "0.5", "--tmax", "inf"], "--tmax: expected a finite number"),
    ("negative tmin", ["--module", "elbow", "--angles", "0.5", "--tmin", "-1"], "at least 0 N"),
    ("tmin above tmax", ["--module", "elbow", "--angles", "0.5", "--tmin", "50", "--tmax", "40"], "must be below"),
    ("tmin equal to tmax", ["--module", "elbow", "--angles", "0.5", "--tmin", "40", "--tmax", "40"], "must be below"),
    ("tmax below the default tmin", ["--module", "elbow", "--angles", "0.5", "--tmax", "1"], "(default: the EDS"),
    ("batch plus module", ["--batch", "--module", "elbow"], "--batch reads its requests from stdin"),
]


@pytest.mark.parametrize(("args", "expected"), [c[1:] for c in BAD_INPUT], ids=[c[0] for c in BAD_INPUT])
def test_bad_input_exits_2_with_one_line(args: list[str], expected: str) -> None:
    for extra in ([], ["--json"]):
        assert expected in one_error_line(run_cli("tensions", *args, *extra))


def test_bad_input_in_a_process_of_its_own() -> None:
    r = run_cli("tensions", "--module", "elbow", "--angles", "0.5", "--tmin", "9", "--tmax", "3", fresh_process=True)
    assert "must be below" in one_error_line(r)


def test_a_singular_pose_is_a_one_line_error(prototype_doc: dict[str, Any], tmp_path: Path) -> None:
    """An elbow whose cables both run along z at alpha = 0: A = 0, rank 0 < n = 1."""
    prototype_doc["modules"]["elbow"]["cables"] = [
        {"base": [0, 0, -100], "platform": [0, 0, 50]},
        {"base": [0, 0, -90], "platform": [0, 0, 60]},
    ]
    path = tmp_path / "singular.yaml"
    path.write_text(yaml.safe_dump(prototype_doc))
    for extra in ([], ["--json"]):
        err = one_error_line(run_cli("tensions", "--arm", str(path), "--module", "elbow", "--angles", "0", *extra))
        assert "singular pose" in err
    # Away from alpha = 0 the same cables have moment arms again.
    one_json(run_cli("tensions", "--arm", str(path), "--module", "elbow", "--angles", "0.5", "--tmin", "1", "--json"))


def test_batch_keeps_order_and_reports_bad_lines() -> None:
    lines = [
        {"module": "elbow", "angles": 0.7, "moment": 800},
        {"module": "shoulder", "angles": [0, 0.5, 0], "moment": [1e6, 0, 0]},
        {"module": "knee", "angles": [0]},
        {"module": "wrist", "angles": [0.1, 0.4, -0.2], "t_min": 10, "t_max": 100},
        {"module": "wrist", "angles": [0.1, 0.4, -0.2], "t_min": "low"},
    ]
    r = run_cli("tensions", "--batch", stdin="".join(json.dumps(x) + "\n" for x in lines))
    assert r.returncode == 2 and r.stderr == ""
    out = [json.loads(line) for line in r.stdout.splitlines()]
    assert [("error" in o) for o in out] == [False, False, True, False, True]
    single = one_json(run_cli("tensions", "--module", "elbow", "--angles", "0.7", "--moment", "800", "--json"))
    assert out[0] == single
    assert out[1]["feasible"] is False and out[1]["tensions"] is None
    assert "unknown module" in out[2]["error"] and "t_min" in out[4]["error"]
    assert (out[3]["t_min"], out[3]["t_max"]) == (10.0, 100.0) and min(out[3]["tensions"]) >= 10.0 - 1e-9


def test_values_may_start_with_a_minus() -> None:
    a = one_json(run_cli("tensions", "--module", "wrist", "--angles", "-0.4,0.5,0", "--moment", "-300,0,0", "--json"))
    b = one_json(run_cli("tensions", "--module", "wrist", "--angles=-0.4,0.5,0", "--moment=-300,0,0", "--json"))
    assert a == b


def test_help_names_the_units_and_where_the_defaults_come_from() -> None:
    r = run_cli("tensions", "--help")
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    assert "N mm" in text and "rad" in text and "0x2070 sub 1" in text and "0x2060 sub 2" in text
    assert "tensions" in run_cli("--help").stdout


# --- the stiffness and a stiffness target (0x2070 sub 3, docs/control.md) ---------------------


def eds_cable_stiffness() -> float:
    eds = configparser.ConfigParser(strict=False, interpolation=None)
    eds.optionxform = str
    eds.read(od_model.EDS_PATH, encoding="utf-8")
    assert eds["2030sub6"]["ParameterName"] == "Cable stiffness"
    return float(eds["2030sub6"]["DefaultValue"])


def lambda_min(module: cdra.Module, angles: Any, tensions: Any) -> float:
    """lambda_min of K = A diag((k' + t_i)/l_i) A^T (4.11-4.14, the tension term kept), by numpy."""
    a = structure(module, angles)
    k = (eds_cable_stiffness() + np.asarray(tensions)) / module.lengths(angles)
    return float(np.linalg.eigvalsh(a @ np.diag(k) @ a.T)[0])


def test_the_stiffness_is_lambda_min_of_k_with_the_tension_term() -> None:
    wrist = cdra.Arm.load().module("wrist")
    out = one_json(run_cli("tensions", "--module", "wrist", "--angles", "0.2,0.3,0", "--json"))
    assert out["level"] == out["t_min"] and "stiffness_target" not in out
    assert out["stiffness"] == pytest.approx(lambda_min(wrist, [0.2, 0.3, 0.0], out["tensions"]), rel=1e-9)


def test_a_stiffness_target_raises_the_level_to_the_lowest_that_meets_it() -> None:
    shoulder = cdra.Arm.load().module("shoulder")
    q = [0.1, 0.3, 0.0]
    low = lambda_min(shoulder, q, shoulder.tensions(q).tensions)
    high = lambda_min(shoulder, q, shoulder.tensions(q, t_min=60.0).tensions)
    assert high > low  # the tensions stiffen the cables, if barely with k' = 5e4 N
    target = 0.5 * (low + high)
    args = ["tensions", "--module", "shoulder", "--angles", "0.1,0.3,0", "--stiffness-target", repr(target)]
    out = one_json(run_cli(*args, "--json"))
    assert out["stiffness_met"] is True and out["stiffness_target"] == target
    assert out["stiffness"] >= target
    assert 24.5 < out["level"] < 60.0 and min(out["tensions"]) == pytest.approx(out["level"], abs=1e-6)
    below = shoulder.tensions(q, t_min=out["level"] - 0.1).tensions
    assert lambda_min(shoulder, q, below) < target, "0.1 N lower would not do: the lowest level"
    table = run_cli(*args)
    assert table.returncode == 0 and "met" in table.stdout and "level" in table.stdout


def test_a_target_out_of_reach_gives_the_stiffest_feasible_tensions() -> None:
    out = one_json(
        run_cli("tensions", "--module", "shoulder", "--angles", "0.1,0.3,0", "--stiffness-target", "1e9", "--json")
    )
    assert out["feasible"] and out["stiffness_met"] is False and out["stiffness"] < 1e9
    assert max(out["tensions"]) <= out["t_max"] + 1e-9 and out["level"] > 100.0


@pytest.mark.parametrize(
    ("value", "expected"), [("-5", "must be at least 0"), ("abc", "expected a number"), ("inf", "finite")]
)
def test_a_bad_stiffness_target_is_one_line(value: str, expected: str) -> None:
    err = one_error_line(run_cli("tensions", "--module", "elbow", "--angles", "0.5", "--stiffness-target", value))
    assert expected in err, err
