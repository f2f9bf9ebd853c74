"""Dense QP solvers for the controller, behind one small interface.

    minimize 1/2 x'Hx + g'x  s.t.  A x = b,  l <= C x <= u,  lb <= x <= ub

The problem's size is fixed when the solver is made and only its numbers
change each tick, so each backend is built once and then updated in place
(warm-started). ``proxqp`` (proxsuite, dense) was measured fastest for our
50- to 70-variable problems (tools/bench_controller.py reports the solve times);
Drake's OSQP and DAQP are kept behind the same interface for comparison.
"""

from __future__ import annotations

import atexit
import weakref
from dataclasses import dataclass

import numpy as np



def _release(ref: "weakref.ref[ProxQpSolver]") -> None:
    # Drake keeps Python systems alive until interpreter teardown, after
    # proxsuite's own; release the solver first so nothing is torn down late.
    solver = ref()
    if solver is not None:
        solver._qp = None


@dataclass
class QpData:
    H: np.ndarray
    g: np.ndarray
    A: np.ndarray
    b: np.ndarray
    C: np.ndarray
    l: np.ndarray  # noqa: E741
    u: np.ndarray
    lb: np.ndarray
    ub: np.ndarray


class QpSolveError(RuntimeError):
    """The QP had no acceptable solution this tick."""


class ProxQpSolver:
    name = "proxqp"

    def __init__(self, n: int, n_eq: int, n_in: int):
        import proxsuite

        self._qp = proxsuite.proxqp.dense.QP(n, n_eq, n_in, True)
        self._qp.settings.eps_abs = 1e-4  # N m and m/s^2: far below what the robot feels
        self._qp.settings.eps_rel = 0.0
        self._qp.settings.max_iter = 200
        self._qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        self._solved = proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
        self._initialized = False
        atexit.register(_release, weakref.ref(self))

    def solve(self, d: QpData) -> np.ndarray:
        if not self._initialized:
            self._qp.init(d.H, d.g, d.A, d.b, d.C, d.l, d.u, d.lb, d.ub)
            self._initialized = True
        else:
            self._qp.update(d.H, d.g, d.A, d.b, d.C, d.l, d.u, d.lb, d.ub)
        self._qp.solve()
        if self._qp.results.info.status != self._solved:
            raise QpSolveError(f"proxqp: {self._qp.results.info.status.name}")
        return self._qp.results.x


class DrakeQpSolver:
    """Drake's MathematicalProgram, built once, with UpdateCoefficients."""

    def __init__(self, n: int, n_eq: int, n_in: int, solver: str = "osqp"):
        from pydrake.solvers import DaqpSolver, MathematicalProgram, OsqpSolver, SolverOptions

        self.name = solver
        prog = MathematicalProgram()
        self._x = prog.NewContinuousVariables(n, "x")
        self._cost = prog.AddQuadraticCost(np.eye(n), np.zeros(n), self._x, is_convex=True)
        self._eq = prog.AddLinearEqualityConstraint(np.zeros((n_eq, n)), np.zeros(n_eq), self._x)
        self._in = prog.AddLinearConstraint(np.zeros((n_in, n)), -np.ones(n_in), np.ones(n_in), self._x)
        self._box = prog.AddBoundingBoxConstraint(-np.ones(n), np.ones(n), self._x)
        self._prog = prog
        self._solver = OsqpSolver() if solver == "osqp" else DaqpSolver()
        self._options = SolverOptions()
        if solver == "osqp":
            self._options.SetOption(OsqpSolver.id(), "eps_abs", 1e-6)
            self._options.SetOption(OsqpSolver.id(), "eps_rel", 1e-6)
        self._guess = np.zeros(n)

    def solve(self, d: QpData) -> np.ndarray:
        big = 1e20
        self._cost.evaluator().UpdateCoefficients(d.H, d.g)
        self._eq.evaluator().UpdateCoefficients(d.A, d.b)
        self._in.evaluator().UpdateCoefficients(d.C, d.l, d.u)
        self._box.evaluator().UpdateLowerBound(np.maximum(d.lb, -big))
        self._box.evaluator().UpdateUpperBound(np.minimum(d.ub, big))
        result = self._solver.Solve(self._prog, self._guess, self._options)
        if not result.is_success():
            raise QpSolveError(f"{self.name}: {result.get_solution_result()}")
        self._guess = result.GetSolution(self._x)
        return self._guess


SOLVERS = ("proxqp", "osqp", "daqp")


def make_qp_solver(name: str, n: int, n_eq: int, n_in: int):
    """One of SOLVERS, sized for the controller's problem."""
    if name == "proxqp":
        return ProxQpSolver(n, n_eq, n_in)
    if name in ("osqp", "daqp"):
        return DrakeQpSolver(n, n_eq, n_in, name)
    raise ValueError(f"unknown QP solver '{name}'; choose one of {', '.join(SOLVERS)}")
