"""Tests of the peers harness (pytest peers/tests; about half a minute).

Three tiny QPs are written with the Python writer of the export format:

- ``kkt``: equalities, inequalities (one active, one inactive, one with
  h = +inf) and bounds (one active lower, others inactive or infinite),
  built from a chosen KKT point, so x*, y*, z*, z_box* are known exactly and
  unique (P ≻ 0, active gradients independent, strict complementarity);
- ``infeas``: x1 + x2 ≤ -1 with x ≥ 0, primal infeasible;
- ``infrow``: an inactive h = +inf row beside an active one.

Every installed solver is run on them at every profile through the harness;
the multipliers are checked against the known ones and through the dual
residual ‖Px + q + Aᵀy + Gᵀz + z_box‖∞, which is how qpsolvers' sign
conventions are verified.
"""

import json
import os
import shutil
import subprocess
import sys

import pytest

_HINT = "run sh peers/setup.sh, then peers/.venv/bin/python -m pytest peers/tests"
np = pytest.importorskip("numpy", reason=_HINT)
pytest.importorskip("scipy", reason=_HINT)
pytest.importorskip("qpsolvers", reason=_HINT)

HERE = os.path.dirname(os.path.abspath(__file__))
PEERS = os.path.dirname(HERE)
sys.path.insert(0, PEERS)

from hqpbench_peers import cli  # noqa: E402
from hqpbench_peers.export_format import (  # noqa: E402
    iter_export, load_npz, make_problem, read_manifest, save_npz, write_export,
)
from hqpbench_peers.problem import Prepared  # noqa: E402
from hqpbench_peers.settings import PROFILES, solver_settings  # noqa: E402
from hqpbench_peers.solvers import ADAPTERS, STATUSES, Outcome  # noqa: E402

INF = np.inf

# --- the three problems ----------------------------------------------------
P1 = np.array([[4.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 2.0]])
X1 = np.array([1.0, 0.5, -1.0])
A1 = np.array([[1.0, 1.0, 1.0]])
Y1 = np.array([0.3])
G1 = np.array([[1.0, 0.0, 0.0],    # x1 ≤ 1: active, z = 0.7
               [0.0, 1.0, -1.0],   # x2 - x3 ≤ 5: inactive
               [1.0, 1.0, 0.0]])   # h = +inf: dropped, z = 0
H1 = np.array([1.0, 5.0, INF])
Z1 = np.array([0.7, 0.0, 0.0])
LB1 = np.array([-INF, -2.0, -1.0])  # x3 ≥ -1 active: z_box = -0.4
UB1 = np.array([INF, 2.0, INF])
ZB1 = np.array([0.0, 0.0, -0.4])
Q1 = -(P1 @ X1 + A1.T @ Y1 + G1[:2].T @ Z1[:2] + ZB1)

X3 = np.array([0.5, 1.0])
Z3 = np.array([0.0, 0.5])


def problems():
    return [
        make_problem("kkt", P1, Q1, G1, H1, A1, A1 @ X1, LB1, UB1, family="test"),
        make_problem("infeas", np.eye(2), np.zeros(2), np.array([[1.0, 1.0]]), np.array([-1.0]),
                     lb=np.zeros(2), family="test"),
        make_problem("infrow", np.eye(2), -np.ones(2), np.array([[1.0, 1.0], [1.0, 0.0]]),
                     np.array([INF, 0.5]), family="test",
                     hqp={"id": "test-hqp-0000", "level": 1, "levels": 2}),
    ]


# What each solver says on the infeasible problem (checked below, and listed
# in README.md).  None of them may call it solved with a feasible point.
INFEASIBLE_STATUS = {
    "py-piqp": "primal_infeasible",
    "py-piqp-dense": "primal_infeasible",
    "py-proxqp": "primal_infeasible",
    "py-proxqp-sparse": "primal_infeasible",
    "py-daqp": "primal_infeasible",
    "py-quadprog": "primal_infeasible",
    "py-qpalm": "primal_infeasible",
    "py-highs": "primal_infeasible",
    "py-osqp": "primal_infeasible",
    "py-clarabel": "primal_infeasible",
    "py-scs": "primal_infeasible",
    "py-ecos": "primal_infeasible",
    "py-cvxopt": "numerical_error",   # cvxopt raises "domain error"
    "py-kvxopt": "numerical_error",   # same as cvxopt
    "py-qpmad": "primal_infeasible",
    "py-qtqp": "primal_infeasible",
    "py-sip": "numerical_error",      # SIP stops at its line-search iteration limit
    "py-qpax": "max_iterations",      # qpax detects no infeasibility
    "py-jaxopt-osqp": "max_iterations",
}

# qpax at 1e-9 stops at its iteration limit with the exact point: its
# solver_tol bounds KKT residuals that float64 does not bring below 1e-9 here
# (qpbenchmark issue 122 describes the same).  Such a solver is checked at mid.
NOT_SOLVED_AT_HIGH = {"py-qpax": "max_iterations"}

# Accuracy reached at the high profile on ``kkt``: most solvers reach 1e-7;
# ECOS and CVXOPT/KVXOPT have only a feasibility tolerance in qpbenchmark's
# settings (their gap tolerances keep their defaults), HiGHS's QP duals are
# good to its internal 1e-7.
X_TOL = {"py-cvxopt": 1e-4, "py-kvxopt": 1e-4, "py-ecos": 1e-5, "py-qpax": 1e-4}
DUAL_TOL = {"py-cvxopt": 1e-3, "py-kvxopt": 1e-3, "py-ecos": 1e-3, "py-highs": 1e-5,
            "py-qpax": 1e-3}

INSTALLED = [name for name, a in ADAPTERS.items() if a.unavailable() is None]


def strict_loads(line):
    def reject(token):
        raise ValueError(f"non-JSON constant {token}")
    return json.loads(line, parse_constant=reject)


@pytest.fixture(scope="module")
def export_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("export")
    write_export(str(d), problems())
    return str(d)


@pytest.fixture(scope="module")
def all_lines(export_dir, tmp_path_factory):
    """Run every installed solver at every profile once; parse the output."""
    out = str(tmp_path_factory.mktemp("out") / "solutions.jsonl")
    counts = cli.run(export_dir, list(ADAPTERS), list(PROFILES), out, time_limit=60.0)
    assert counts["solved_now"] == 3 * len(INSTALLED) * len(PROFILES)
    with open(out) as fh:
        raw = fh.read()
    lines = [strict_loads(line) for line in raw.splitlines()]
    return {(r["problem"], r["solver"], r["profile"]): r for r in lines}, raw


def dual_residual(prob, r):
    x, y, z, zb = (np.array(r[k]) for k in ("x", "y", "z", "z_box"))
    return np.abs(prob.P @ x + prob.q + prob.A.T @ y + prob.G.T @ z + zb).max()


# --- the export format -------------------------------------------------------
def test_export_roundtrip(tmp_path):
    for prob in problems():
        path = str(tmp_path / f"{prob.name}.npz")
        save_npz(path, prob)
        with np.load(path, allow_pickle=False) as data:
            assert data["P_indptr"].dtype == np.int64 and data["P_data"].dtype == np.float64
            assert list(data["G_shape"]) == [prob.n_ineq, prob.n]
        back = load_npz(path)
        assert (back.P != prob.P).nnz == 0 and (back.G != prob.G).nnz == 0
        for key in ("q", "h", "b", "lb", "ub"):
            assert np.array_equal(getattr(back, key), getattr(prob, key))


def test_manifest(export_dir):
    entries = read_manifest(export_dir)
    assert [e["name"] for e in entries] == ["kkt", "infeas", "infrow"]
    assert entries[0] == {"name": "kkt", "file": "problems/kkt.npz", "family": "test",
                          "class": "", "hqp": None, "n": 3, "n_eq": 1, "n_ineq": 3}
    assert entries[2]["hqp"] == {"id": "test-hqp-0000", "level": 1, "levels": 2}
    assert [p.name for p in iter_export(export_dir)] == ["kkt", "infeas", "infrow"]


def test_empty_matrices_and_bounds():
    prob = make_problem("free", np.eye(2), np.array([1.0, -1.0]))
    prep = Prepared(prob)
    assert prep.G is None and prep.A is None and prep.lb is None and not prep.has_bounds
    prob = make_problem("onlyinf", np.eye(2), np.ones(2), np.ones((1, 2)), np.array([INF]))
    prep = Prepared(prob)
    assert prep.G is None and list(prep.full_z(None)) == [0.0]


def test_bound_rows_fold_back():
    prep = Prepared(problems()[0])
    E, e = prep.bound_rows()
    # finite bounds only: ub of x2, lb of x2 and x3
    assert E.shape == (3, 3) and list(e) == [2.0, 2.0, 1.0]
    z, zb = prep.split_bound_duals(np.array([0.7, 0.0, 0.25, 0.5, 0.4]))
    assert list(z) == [0.7, 0.0] and list(zb) == [0.0, 0.25 - 0.5, -0.4]


def test_settings_follow_qpbenchmark():
    assert solver_settings("osqp", "high", 5.0) == {"eps_abs": 1e-9, "eps_rel": 0.0,
                                                     "time_limit": 5.0}
    assert solver_settings("piqp", "mid", None) == {
        "eps_abs": 1e-6, "eps_duality_gap_abs": 1e-6, "eps_rel": 0.0,
        "eps_duality_gap_rel": 0.0, "check_duality_gap": True}
    assert solver_settings("daqp", "low", None) == {"dual_tol": 1e-3, "primal_tol": 1e-3}
    assert solver_settings("quadprog", "high", 10.0) == {}
    assert solver_settings("clarabel", "default", 10.0) == {"time_limit": 10.0}


# --- every installed solver --------------------------------------------------
def test_main_solvers_installed():
    for name in ("py-proxqp", "py-piqp", "py-daqp", "py-quadprog", "py-qpalm", "py-highs",
                 "py-osqp", "py-clarabel"):
        assert name in INSTALLED, ADAPTERS[name].unavailable()


@pytest.mark.parametrize("solver", list(ADAPTERS))
def test_known_solution(solver, all_lines):
    if solver not in INSTALLED:
        pytest.skip(ADAPTERS[solver].unavailable())
    lines, _ = all_lines
    prob = problems()[0]
    for profile in PROFILES:
        r = lines[("kkt", solver, profile)]
        if profile == "high" and solver in NOT_SOLVED_AT_HIGH:
            assert r["status"] == NOT_SOLVED_AT_HIGH[solver], r["message"]
            continue
        assert r["status"] == "solved", (profile, r["message"])
        assert r["x"] is not None and r["z"] is not None and r["y"] is not None
    r = lines[("kkt", solver, "mid" if solver in NOT_SOLVED_AT_HIGH else "high")]
    x_tol = X_TOL.get(solver, 1e-7)
    d_tol = DUAL_TOL.get(solver, 1e-6)
    assert np.allclose(r["x"], X1, atol=x_tol), r["x"]
    # qpsolvers' conventions: the known multipliers, signs included
    assert np.allclose(r["y"], Y1, atol=d_tol * 100), r["y"]
    assert np.allclose(r["z"], Z1, atol=d_tol * 100), r["z"]
    assert np.allclose(r["z_box"], ZB1, atol=d_tol * 100), r["z_box"]
    assert r["z"][2] == 0.0  # the dropped +inf row
    assert dual_residual(prob, r) < d_tol


@pytest.mark.parametrize("solver", list(ADAPTERS))
def test_infeasible(solver, all_lines):
    if solver not in INSTALLED:
        pytest.skip(ADAPTERS[solver].unavailable())
    lines, _ = all_lines
    for profile in PROFILES:
        r = lines[("infeas", solver, profile)]
        if r["status"] == "solved":
            x = np.array(r["x"])
            assert not (x.sum() <= -1 + 1e-6 and (x >= -1e-6).all())
        assert r["status"] != "solved", (profile, r["message"])
    assert lines[("infeas", solver, "high")]["status"] == INFEASIBLE_STATUS[solver], \
        lines[("infeas", solver, "high")]["message"]


@pytest.mark.parametrize("solver", list(ADAPTERS))
def test_inactive_infinite_row(solver, all_lines):
    if solver not in INSTALLED:
        pytest.skip(ADAPTERS[solver].unavailable())
    lines, _ = all_lines
    prob = problems()[2]
    r = lines[("infrow", solver, "mid" if solver in NOT_SOLVED_AT_HIGH else "high")]
    assert r["status"] == "solved", r["message"]
    assert np.allclose(r["x"], X3, atol=X_TOL.get(solver, 1e-7))
    assert len(r["z"]) == 2 and r["z"][0] == 0.0
    assert np.allclose(r["z"], Z3, atol=DUAL_TOL.get(solver, 1e-6) * 100)
    assert r["y"] == [] and r["z_box"] == [0.0, 0.0]
    assert dual_residual(prob, r) < DUAL_TOL.get(solver, 1e-6)


def test_lines_well_formed(all_lines):
    lines, raw = all_lines
    assert "NaN" not in raw and "Infinity" not in raw
    sizes = {"kkt": (3, 1, 3), "infeas": (2, 0, 1), "infrow": (2, 0, 2)}
    keys = {"problem", "solver", "profile", "status", "x", "y", "z", "z_box", "iterations",
            "setup_time_s", "solve_time_s", "clock", "backend", "version", "message",
            "wall_time_s", "repeat"}
    assert len(lines) == 3 * len(INSTALLED) * len(PROFILES)
    for (prob, solver, profile), r in lines.items():
        assert set(r) == keys
        assert r["status"] in STATUSES
        assert r["clock"] in ("solver", "wall")
        assert r["backend"] == ADAPTERS[solver].backend
        assert isinstance(r["version"], str) and r["version"]
        # times are null only when nothing ran (a problem that did not load)
        assert isinstance(r["setup_time_s"], float) and r["setup_time_s"] >= 0, r
        assert isinstance(r["solve_time_s"], float) and r["solve_time_s"] >= 0, r
        assert isinstance(r["wall_time_s"], float) and r["wall_time_s"] >= 0, r
        assert r["iterations"] is None or isinstance(r["iterations"], int)
        n, n_eq, n_ineq = sizes[prob]
        for key, size in (("x", n), ("y", n_eq), ("z", n_ineq), ("z_box", n)):
            assert r[key] is None or (len(r[key]) == size
                                      and all(isinstance(v, float) for v in r[key])), (key, r)
        if r["x"] is None:
            assert r["y"] is None and r["z"] is None and r["z_box"] is None
        if r["status"] == "solved":
            assert r["x"] is not None


# --- the run: resume, failures, options -------------------------------------
def test_resume(export_dir, tmp_path):
    out = str(tmp_path / "s.jsonl")
    solvers = [s for s in ("py-piqp", "py-daqp", "py-quadprog") if s in INSTALLED]
    c1 = cli.run(export_dir, solvers, ["high", "mid"], out)
    assert c1["solved_now"] == 3 * len(solvers) * 2
    c2 = cli.run(export_dir, solvers, ["high", "mid"], out)
    assert c2 == {"solved_now": 0, "skipped": c1["solved_now"], "unavailable": 0}
    with open(out) as fh:
        lines = fh.read().splitlines()
    # lose two lines and cut the last one in half, as a kill would
    kept = lines[:-3] + [lines[-1][: len(lines[-1]) // 2]]
    with open(out, "w") as fh:
        fh.write("\n".join(kept))
    c3 = cli.run(export_dir, solvers, ["high", "mid"], out)
    assert c3["solved_now"] == 3
    with open(out) as fh:
        again = [strict_loads(line) for line in fh.read().splitlines()]
    keys = [(r["problem"], r["solver"], r["profile"]) for r in again]
    assert len(keys) == len(set(keys)) == len(lines)
    c4 = cli.run(export_dir, solvers[:1], ["high"], out, fresh=True)
    assert c4["solved_now"] == 3
    with open(out) as fh:
        assert len(fh.read().splitlines()) == 3


def test_cli_subprocess(export_dir, tmp_path):
    out = str(tmp_path / "cli.jsonl")
    cmd = [sys.executable, os.path.join(PEERS, "run_peers.py"), export_dir,
           "--solvers", "piqp,py-osqp", "--profiles", "high,default", "--out", out,
           "--time-limit", "30", "--repeat", "3"]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert "[12/12]" in res.stderr
    assert res.stdout == ""  # solver chatter is kept off stdout
    with open(out) as fh:
        rows = [strict_loads(line) for line in fh]
    assert len(rows) == 12 and all(r["repeat"] == 3 for r in rows)
    assert {r["solver"] for r in rows} == {"py-piqp", "py-osqp"}
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0 and "0 solved now, 12 already" in res.stderr
    bad = subprocess.run(cmd[:3] + ["--solvers", "nosuch", "--out", out],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode != 0 and "unknown solver" in bad.stderr
    bad = subprocess.run(cmd + ["--cell-timeout", "0"], capture_output=True, text=True,
                         timeout=60)
    assert bad.returncode != 0 and "--cell-timeout must be a positive" in bad.stderr
    listing = subprocess.run([sys.executable, os.path.join(PEERS, "run_peers.py"), "--list"],
                             capture_output=True, text=True, timeout=60)
    assert listing.returncode == 0 and "py-clarabel" in listing.stdout


def test_unavailable_solver_is_skipped(export_dir, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(ADAPTERS["py-daqp"], "unavailable", lambda: "py-daqp: not here")
    out = str(tmp_path / "u.jsonl")
    counts = cli.run(export_dir, ["py-daqp", "py-piqp"], ["high"], out)
    assert counts["unavailable"] == 1 and counts["solved_now"] == 3
    assert "skipping py-daqp: not here" in capsys.readouterr().err
    with open(out) as fh:
        assert {strict_loads(line)["solver"] for line in fh} == {"py-piqp"}


def test_solver_failures_are_recorded(tmp_path):
    d = str(tmp_path / "exp")
    bad = make_problem("notpd", np.array([[1.0, 0.0], [0.0, -1.0]]), np.zeros(2),
                       np.array([[1.0, 0.0]]), np.array([1.0]))
    write_export(d, [bad, problems()[2]])
    # a missing archive: the run records it and goes on
    entries = read_manifest(d)
    entries.insert(1, dict(entries[1], name="missing", file="problems/missing.npz"))
    with open(os.path.join(d, "manifest.json"), "w") as fh:
        json.dump({"format": "hqpbench-peers/1", "problems": entries}, fh)
    out = str(tmp_path / "f.jsonl")
    solvers = [s for s in ("py-quadprog", "py-qpmad", "py-piqp") if s in INSTALLED]
    cli.run(d, solvers, ["high"], out)
    with open(out) as fh:
        rows = {(r["problem"], r["solver"]): r for r in map(strict_loads, fh)}
    assert len(rows) == 3 * len(solvers)
    for s in solvers:
        assert rows[("missing", s)]["status"] == "numerical_error"
        assert rows[("missing", s)]["solve_time_s"] is None
        assert "could not load problem" in rows[("missing", s)]["message"]
        assert rows[("infrow", s)]["status"] == "solved"
    if "py-quadprog" in solvers:
        r = rows[("notpd", "py-quadprog")]
        assert r["status"] == "numerical_error" and "positive definite" in r["message"]
        assert r["x"] is None


class _Slow:
    name = "py-slow"
    qpsolvers_name = "none"
    backend = "dense"

    def run(self, prep, opts, time_limit):
        return Outcome(status="solved", x=np.zeros(prep.n), setup_time=0.0, solve_time=2.0,
                       clock="wall")


class _Broken(_Slow):
    name = "py-broken"

    def run(self, prep, opts, time_limit):
        raise RuntimeError("boom")


def test_time_limit_and_exceptions():
    prep = Prepared(problems()[2])
    out = cli.solve_one(_Slow(), prep, "high", 1.0, 1)
    assert out.status == "time_limit" and "solver status was solved" in out.message
    assert cli.solve_one(_Slow(), prep, "high", 10.0, 1).status == "solved"
    out = cli.solve_one(_Broken(), prep, "high", 10.0, 2)
    assert out.status == "numerical_error" and "RuntimeError: boom" in out.message


def test_nan_becomes_null():
    assert cli._arr([1.0, float("nan")]) is None
    assert cli._num(float("inf")) is None and cli._num(2.0) == 2.0
    with pytest.raises(ValueError):
        cli.dumps({"a": float("nan")})


# --- the qpbenchmark test-set module -----------------------------------------
def _qpbenchmark_env(tmp_path):
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    env.setdefault("MPLCONFIGDIR", str(tmp_path / "mpl"))
    return env


@pytest.mark.slow
def test_qpbenchmark_module_runs(tmp_path):
    out = tmp_path / "qpb"
    write_export(str(out), problems())
    module = out / "hqpbench_corpus.py"
    shutil.copy(os.path.join(PEERS, "qpbenchmark_testset.py"), module)
    (out / "results").mkdir()
    csv = out / "results" / "hqpbench_corpus.csv"
    exe = os.path.join(os.path.dirname(sys.executable), "qpbenchmark")
    # all four settings: qpbenchmark 2.7.1's closing report fails (KeyError)
    # when `run --settings` restricted the results to one of them
    cmd = [exe, str(module), "--results-path", str(csv), "run", "--solver", "clarabel",
           "--author", "hqpbench-tests"]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300,
                         stdin=subprocess.DEVNULL, env=_qpbenchmark_env(tmp_path))
    assert res.returncode == 0, res.stderr[-3000:]
    lines = csv.read_text().splitlines()
    assert lines[0] == ("problem,solver,settings,runtime,found,primal_residual,"
                        "dual_residual,duality_gap")
    assert len(lines) == 1 + 3 * 4
    rows = {line.split(",")[0]: line.split(",") for line in lines[1:]
            if line.split(",")[2] == "high_accuracy"}
    assert set(rows) == {"kkt", "infeas", "infrow"}
    assert {line.split(",")[2] for line in lines[1:]} == {
        "default", "high_accuracy", "mid_accuracy", "low_accuracy"}
    assert all(r[1] == "clarabel" for r in rows.values())
    assert rows["kkt"][4] == "True" and float(rows["kkt"][6]) < 1e-8
    assert rows["infrow"][4] == "True"
    assert rows["infeas"][4] == "False"
    assert (out / "results" / "hqpbench_corpus.md").exists()


@pytest.mark.slow
def test_qpbenchmark_module_any_file_name(tmp_path):
    out = tmp_path / "qpb2"
    write_export(str(out), problems())
    module = out / "wbc_set_2.py"  # qpbenchmark will look for class "WbcSet2"
    shutil.copy(os.path.join(PEERS, "qpbenchmark_testset.py"), module)
    res = subprocess.run([sys.executable, str(module), "list_problems"], capture_output=True,
                         text=True, timeout=120, stdin=subprocess.DEVNULL,
                         env=_qpbenchmark_env(tmp_path))
    assert res.returncode == 0, res.stderr[-3000:]
    assert res.stdout.split() == ["kkt", "infeas", "infrow"]


@pytest.mark.slow
def test_qpbenchmark_runs_on_a_corpus_exported_by_hqpbench(tmp_path):
    """hqpbench writes the test set (`corpus export --format qpbenchmark`), qpbenchmark runs
    it, and hqpbench reads qpbenchmark's CSV back into its report (qpbenchmark both ways)."""
    exe = os.environ.get("HQPBENCH_BIN")
    if not exe:
        pytest.skip("HQPBENCH_BIN is not set (./run test sets it to the hqpbench binary)")
    corpus, out, bench = tmp_path / "corpus", tmp_path / "qpb", tmp_path / "bench"

    def hqpbench(*args):
        res = subprocess.run([exe, *map(str, args)], capture_output=True, text=True,
                             timeout=300, stdin=subprocess.DEVNULL)
        assert res.returncode == 0, res.stderr[-3000:]
        return res

    hqpbench("corpus", "generate", "--family", "wbc-qp", "--classes",
             "redundant-contacts,conflicting-tasks", "--count", "1", "--seed", "5",
             "--out", corpus)
    hqpbench("corpus", "export", "--format", "qpbenchmark", "--module", "wbc_set", corpus, out)
    module = out / "wbc_set.py"
    assert module.read_text() == open(os.path.join(PEERS, "qpbenchmark_testset.py")).read()
    names = [e["name"] for e in read_manifest(str(out))]
    assert names == ["wbc-qp-redundant-contacts-0000", "wbc-qp-conflicting-tasks-0000"]
    (out / "results").mkdir()
    csv = out / "results" / "wbc_set.csv"
    qpb = os.path.join(os.path.dirname(sys.executable), "qpbenchmark")
    res = subprocess.run([qpb, str(module), "--results-path", str(csv), "run", "--solver",
                          "clarabel", "--author", "hqpbench-tests"], capture_output=True,
                         text=True, timeout=300, stdin=subprocess.DEVNULL,
                         env=_qpbenchmark_env(tmp_path))
    assert res.returncode == 0, res.stderr[-3000:]
    lines = csv.read_text().splitlines()
    assert len(lines) == 1 + 2 * 4
    found = {(r[0], r[2]): r[4] for r in (line.split(",") for line in lines[1:])}
    assert found[("wbc-qp-redundant-contacts-0000", "mid_accuracy")] == "True"
    # qpbenchmark's CSV (with its report beside it) read back into hqpbench's report.
    hqpbench("bench", "--corpus", corpus, "--solvers", "clarabel", "--tol", "high,mid",
             "--qpbenchmark", csv, "--out", bench)
    report = (bench / "REPORT.md").read_text()
    assert "qpbenchmark results at this profile (`mid_accuracy`)" in report
    assert "| clarabel | 2 |" in report
    assert "separate qpbenchmark run" in report
    assert str(tmp_path) not in report


# --- shapes at the edges: no constraints, bounds only, equalities only -------
P_EDGE = np.array([[2.0, 0.5], [0.5, 1.0]])
Q_EDGE = np.array([-1.0, 1.0])


def edge_problems():
    return [
        make_problem("free", P_EDGE, Q_EDGE),
        make_problem("boxonly", P_EDGE, Q_EDGE, lb=np.array([-INF, 0.0]),
                     ub=np.array([0.2, INF])),
        make_problem("eqonly", P_EDGE, Q_EDGE, A=np.array([[1.0, 1.0]]), b=np.array([1.0])),
    ]


# qpsolvers' QTQP wrapper runs QTQP only when there are inequalities.
EDGE_NOT_SOLVED = {("py-qtqp", "free"), ("py-qtqp", "eqonly")}


@pytest.mark.parametrize("solver", list(ADAPTERS))
def test_edge_shapes(solver, tmp_path):
    if solver not in INSTALLED:
        pytest.skip(ADAPTERS[solver].unavailable())
    d = str(tmp_path / "edge")
    write_export(d, edge_problems())
    out = str(tmp_path / "edge.jsonl")
    profile = "mid" if solver in NOT_SOLVED_AT_HIGH else "high"
    cli.run(d, [solver], [profile], out)
    with open(out) as fh:
        rows = {r["problem"]: r for r in map(strict_loads, fh)}
    for prob in edge_problems():
        r = rows[prob.name]
        if (solver, prob.name) in EDGE_NOT_SOLVED:
            assert r["status"] == "numerical_error", r["message"]
            continue
        assert r["status"] == "solved", (prob.name, r["message"])
        assert dual_residual(prob, r) < DUAL_TOL.get(solver, 1e-6) * 10, (prob.name, r)


# --- the own-API adapters agree with qpsolvers' wrappers ---------------------
OWN_API = {  # adapter -> (qpsolvers name, keyword arguments for solve_problem)
    "py-piqp": ("piqp", {"backend": "sparse"}),
    "py-piqp-dense": ("piqp", {"backend": "dense"}),
    "py-proxqp": ("proxqp", {"backend": "dense"}),
    "py-proxqp-sparse": ("proxqp", {"backend": "sparse"}),
    "py-daqp": ("daqp", {}),
    "py-quadprog": ("quadprog", {}),
    "py-qpalm": ("qpalm", {}),
    "py-highs": ("highs", {}),
    "py-osqp": ("osqp", {}),
    "py-clarabel": ("clarabel", {}),
    "py-scs": ("scs", {}),
    "py-qpmad": ("pyqpmad", {}),
}


@pytest.mark.parametrize("solver", list(OWN_API))
def test_matches_qpsolvers(solver, all_lines):
    if solver not in INSTALLED:
        pytest.skip(ADAPTERS[solver].unavailable())
    import warnings

    import qpsolvers
    import scipy.sparse as spa

    lines, _ = all_lines
    name, extra = OWN_API[solver]
    prep = Prepared(problems()[0])
    dense = ADAPTERS[solver].backend == "dense"
    # C order: qpsolvers 4.13's pyqpmad wrapper factorises an F-ordered P in
    # place (np.asfortranarray does not copy it) and then computes y from the
    # Cholesky factor, so with scipy's toarray() (F order) its y is wrong.
    conv = (lambda M: np.ascontiguousarray(M.toarray())) if dense else spa.csc_matrix
    # the problem as qpbenchmark hands it over: h = +inf rows dropped, ±inf bounds kept
    qp = qpsolvers.Problem(conv(prep.P), prep.q, conv(prep.G), prep.h, conv(prep.A), prep.b,
                           prep.lb_full, prep.ub_full)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sol = qpsolvers.solve_problem(qp, solver=name, **extra,
                                      **solver_settings(name, "high", 60.0))
    assert sol.found
    ours = lines[("kkt", solver, "high")]
    tol = 1e-6
    assert np.allclose(ours["x"], sol.x, atol=tol)
    assert np.allclose(ours["y"], sol.y, atol=tol * 10)
    assert np.allclose(ours["z"][:2], sol.z, atol=tol * 10)
    assert np.allclose(ours["z_box"], sol.z_box, atol=tol * 10)


@pytest.mark.parametrize("solver", [s for s in ADAPTERS if s not in ("py-qpax", "py-jaxopt-osqp")])
def test_inputs_not_modified(solver):
    """The prepared arrays are shared by all solvers and repeats: none may write to them."""
    if solver not in INSTALLED:
        pytest.skip(ADAPTERS[solver].unavailable())
    prep = Prepared(problems()[0])
    keys = ("P", "G", "A")
    for key in keys:
        prep.dense(key)
    dense = {k: prep.dense(k).copy() for k in keys}
    sparse = {k: getattr(prep, k).toarray() for k in keys}
    vecs = {k: getattr(prep, k).copy() for k in ("q", "h", "b", "lb_full", "ub_full")}
    adapter = ADAPTERS[solver]
    for _ in range(2):
        adapter.run(prep, solver_settings(adapter.qpsolvers_name, "high", 10.0), 10.0)
    for k in keys:
        assert np.array_equal(dense[k], prep.dense(k)), k
        assert np.array_equal(sparse[k], getattr(prep, k).toarray()), k
    for k, v in vecs.items():
        assert np.array_equal(v, getattr(prep, k)), k


_CRASHING_RUN = """
import os, sys
import numpy as np
sys.path.insert(0, {peers!r})
from hqpbench_peers import cli
from hqpbench_peers.solvers import Outcome

class Crash:
    name = "py-crash"
    qpsolvers_name = "none"
    backend = "dense"
    def unavailable(self):
        return None
    def version(self):
        return "crash 0"
    def run(self, prep, opts, time_limit):
        if prep.name == "infeas":
            os.abort()
        return Outcome(status="solved", x=np.zeros(prep.n), setup_time=0.0, solve_time=0.0,
                       clock="wall")

cli.ADAPTERS["py-crash"] = Crash()
cli.run({export!r}, ["py-crash"], ["high", "mid"], {out!r},
        previous_signal=None if len(sys.argv) < 2 else int(sys.argv[1]))
"""


def test_a_solver_that_kills_the_process_is_recorded_on_resume(export_dir, tmp_path):
    out = str(tmp_path / "crash.jsonl")
    script = _CRASHING_RUN.format(peers=PEERS, export=str(export_dir), out=out)
    # The first run dies (SIGABRT) on the second problem's first solve; each rerun told the signal
    # records the solve it died on as a failure and goes on, so two such reruns reach the end.
    def once(*args):
        return subprocess.run([sys.executable, "-c", script, *args],
                              capture_output=True).returncode
    # Rerun without the signal (stopped some other way): the solve is tried again, and dies again.
    assert once() == -6 and once() == -6
    codes = [once("6") for _ in range(2)]
    assert codes == [-6, 0], codes
    with open(out) as fh:
        rows = [strict_loads(line) for line in fh.read().splitlines()]
    keys = [(r["problem"], r["profile"]) for r in rows]
    assert len(keys) == len(set(keys)) == 3 * 2
    died = {k: r for k, r in zip(keys, rows) if "died" in r["message"]}
    assert set(died) == {("infeas", "high"), ("infeas", "mid")}
    assert all(r["status"] == "numerical_error" and r["x"] is None for r in died.values())
    assert not os.path.exists(out + ".inflight")


_HANGING_RUN = _CRASHING_RUN.replace("os.abort()", "time.sleep(30)").replace(
    "import os, sys", "import os, sys, time").replace(
    'cli.run({export!r}, ["py-crash"], ["high", "mid"], {out!r},\n'
    '        previous_signal=None if len(sys.argv) < 2 else int(sys.argv[1]))',
    'cli.run({export!r}, ["py-crash"], ["high"], {out!r}, cell_timeout=1.0, '
    'previous_signal={signal})')


def test_a_solve_past_the_cell_timeout_is_killed_and_recorded_as_a_time_limit(export_dir,
                                                                               tmp_path):
    import signal
    out = str(tmp_path / "hang.jsonl")
    first = subprocess.run([sys.executable, "-c", _HANGING_RUN.format(
        peers=PEERS, export=str(export_dir), out=out, signal=None)], capture_output=True)
    assert first.returncode == -signal.SIGALRM, first.returncode
    second = subprocess.run([sys.executable, "-c", _HANGING_RUN.format(
        peers=PEERS, export=str(export_dir), out=out, signal=int(signal.SIGALRM))],
        capture_output=True)
    # The rerun records the hung solve, then hangs on nothing else (one profile): it ends.
    assert second.returncode == 0, second.stderr
    with open(out) as fh:
        rows = {r["problem"]: r for r in map(strict_loads, fh.read().splitlines())}
    assert len(rows) == 3
    assert rows["infeas"]["status"] == "time_limit"
    assert "cell timeout" in rows["infeas"]["message"]
    assert rows["kkt"]["status"] == "solved"


# --- side_by_side.py ----------------------------------------------------------

def test_side_by_side_groups_hqp_levels_and_sums_the_peer_over_them(export_dir, tmp_path):
    """An HQP's level entries are one problem, in level order; the peer's time is the sum of its
    levels' and None as soon as one level is not solved; a build's line is read as solved or not
    for a QP (its `ok`) and for an HQP (its status)."""
    import side_by_side as sbs
    entries = [
        {"name": "h.level1", "hqp": {"id": "h", "level": 1, "levels": 2}},
        {"name": "q"},
        {"name": "h.level0", "hqp": {"id": "h", "level": 0, "levels": 2}},
    ]
    grouped = sbs.problems(entries)
    assert list(grouped) == ["h", "q"]
    assert [e["name"] for e in grouped["h"]] == ["h.level0", "h.level1"]
    by_name = {e["name"]: e for e in read_manifest(export_dir)}
    adapter = ADAPTERS["py-clarabel"]
    if adapter.unavailable():
        pytest.skip("clarabel is not installed")
    one = sbs.peer_time(adapter, export_dir, [by_name["kkt"]], "mid", 1)
    two = sbs.peer_time(adapter, export_dir, [by_name["kkt"], by_name["infrow"]], "mid", 1)
    assert one is not None and one > 0.0
    assert two is not None and two > 0.0
    assert sbs.peer_time(adapter, export_dir, [by_name["kkt"], by_name["infeas"]], "mid", 1) is None
    fake = tmp_path / "corpus_solve"
    lines = {
        "qp-ok": "x active-set-dual solved ok true  it 3 12.5 µs (setup 1.0, solve 11.5)",
        "qp-bad": "x active-set-dual solved ok false it 3 12.5 µs (setup 1.0, solve 11.5)",
        "hqp-ok": "x hqp-ns solved 40.0 µs  a:solved/0it/4µs",
        "hqp-bad": "x hqp-ns max_iterations 40.0 µs  a:max_iterations/9it/4µs",
    }
    fake.write_text("#!/bin/sh\nfor last; do :; done\ncase \"$last\" in\n" + "".join(
        f"  {k}.json) echo '{v}' ;;\n" for k, v in lines.items()) + "esac\n")
    fake.chmod(0o755)
    assert sbs.built_in(str(fake), "s", "mid", 1, "qp-ok.json") == 12.5
    assert sbs.built_in(str(fake), "s", "mid", 1, "qp-bad.json") is None
    assert sbs.built_in(str(fake), "s", "mid", 1, "hqp-ok.json") == 40.0
    assert sbs.built_in(str(fake), "s", "mid", 1, "hqp-bad.json") is None


# --- inconsistency.py -----------------------------------------------------------

def test_inconsistency_measures_a_defect_and_writes_the_consistent_copy(tmp_path, capsys):
    """Two equal rows whose right-hand sides differ by 1e-3 are 1e-3/√2 from consistent; the
    copy holds the projection (both sides 1.0005) and measures zero; other blocks are untouched."""
    import scipy.sparse as sp
    import inconsistency as inc
    a = sp.csc_matrix(np.array([[2.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]))
    qp = {"a": {"nrows": 3, "ncols": 3, "col_ptr": a.indptr.tolist(), "row_idx": a.indices.tolist(),
                "values": a.data.tolist()},
          "b": [4.0, 1.0, 1.001]}
    inst = {"id": "toy-0000", "problem": {"qp": qp},
            "properties": [{"name": "dynamics", "rows": 1, "cols": 2},
                           {"name": "contact-acceleration", "rows": 2, "cols": 2}]}
    (tmp_path / "c" / "instances").mkdir(parents=True)
    with open(tmp_path / "c" / "instances" / "toy-0000.json", "w") as f:
        json.dump({"checksum": "x", "instance": inst}, f)
    assert inc.main([str(tmp_path / "c"), "--write-consistent", str(tmp_path / "d")]) == 0
    line = capsys.readouterr().out.splitlines()[1].split()
    assert line[0] == "toy-0000" and line[1:3] == ["2", "1"]
    assert abs(float(line[3]) - 1e-3 / np.sqrt(2)) < 1e-3 * 1e-2  # printed to 3 digits
    with open(tmp_path / "d" / "instances" / "toy-0000.consistent.json") as f:
        b = json.load(f)["instance"]["problem"]["qp"]["b"]
    assert b[0] == 4.0 and abs(b[1] - 1.0005) < 1e-12 and abs(b[2] - 1.0005) < 1e-12
    assert inc.main([str(tmp_path / "d")]) == 0
    assert float(capsys.readouterr().out.splitlines()[1].split()[3]) < 1e-14
