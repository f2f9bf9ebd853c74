"""Dense QP solvers for the controller, behind one small interface.

    minimize 1/2 x'Hx + g'x  s.t.  A x = b,  l <= C x <= u,  lb <= x <= ub

The problem's size is fixed when the solver is made and only its numbers
change each tick, so each backend is built once and then updated in place
(warm-started). ``proxqp`` (proxsuite, dense) was measured fastest for our
50- to 70-variable problems (tools/bench_controller.py reports the solve times);
Drake's OSQP and DAQP are kept behind the same interface for comparison.

Every backend sits behind ``EqualityFirst``: a balancing robot's inequalities
(torque limits, pyramid weights >= 0, joint limits) are seldom active, and
then the QP's solution is the equality-constrained minimizer: one linear
solve, cheaper than a QP solve (tools/bench_controller.py reports the share
of ticks it answers).
"""

from __future__ import annotations

import atexit
import weakref
from dataclasses import dataclass

import numpy as np
from scipy.linalg.lapack import dgesv as _dgesv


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
        # A warm start keeps the last multipliers: without the duality gap in
        # its stopping test, a constraint that was active and no longer is
        # can leave the old solution accepted after no iteration at all.
        self._qp.settings.check_duality_gap = True
        self._qp.settings.eps_duality_gap_abs = 1e-4
        self._qp.settings.eps_duality_gap_rel = 0.0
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


class EqualityFirst:
    """Solves the equality-constrained problem first (min 1/2 x'Hx + g'x s.t.
    A x = b, one KKT solve); when that minimizer also satisfies every
    inequality and bound, it is the QP's exact solution (the inequalities
    are inactive, their multipliers zero: the KKT conditions hold), else
    ``inner`` solves the whole problem.

    The KKT system is reduced by the problem's structure: the variables
    after the first ``n_coupled`` have a diagonal, positive Hessian block and
    no cost coupling to the others (the controller's pyramid weights, which
    carry only regularization), so they are eliminated in closed form.

    When that minimizer breaks only lower bounds of the diagonal variables
    (pyramid weights that would pull: the centre of pressure near a foot's
    edge), those are held at their bounds and the reduced problem solved
    again, up to ``active_set_steps`` times: the result is the QP's exact
    solution if it keeps every constraint and the held bounds' multipliers
    are not negative (the KKT conditions for that active set), else
    ``inner`` solves.

    Constraints stay active for long runs of ticks (a foot's edge carrying
    the robot through a step), so after a miss the shortcut waits
    ``retry_after`` ticks before it is tried again.
    """

    def __init__(self, inner, n_coupled: int, tolerance: float = 1e-9, retry_after: int = 8,
                 active_set_steps: int = 2):
        self.name = inner.name
        self._active_set_steps = active_set_steps
        self.inner = inner
        self._k = n_coupled
        self._tolerance = tolerance
        self._retry_after = retry_after
        self._wait = 0
        self._K: np.ndarray | None = None
        self.calls = 0
        self.shortcuts = 0
        """How many solves the equality-constrained minimizer answered."""

    def solve(self, d: QpData) -> np.ndarray:
        self.calls += 1
        if self._wait > 0:
            self._wait -= 1
            return self.inner.solve(d)
        held = None
        for _ in range(1 + self._active_set_steps):
            x, lam = self._equality_minimizer(d, held)
            if x is None:
                break
            if self._feasible(x, d):
                if held is None or self._held_multipliers_hold(x, lam, d, held):
                    self.shortcuts += 1
                    return x
                break
            # Only pyramid weights below their bounds: hold those there and try again.
            low = x[self._k:] < d.lb[self._k:] - self._tolerance
            if not low.any() or not self._feasible(x, d, but_diagonal_lower=True):
                break
            held = low if held is None else held | low
        self._wait = self._retry_after
        return self.inner.solve(d)

    def _held_multipliers_hold(self, x: np.ndarray, lam: np.ndarray, d: QpData, held: np.ndarray) -> bool:
        """The held lower bounds' multipliers, D z + g_z + A_z' lam, are not
        negative: moving a held weight up would not lower the cost."""
        k = self._k
        mu = d.H.diagonal()[k:][held] * x[k:][held] + d.g[k:][held] + d.A[:, k:][:, held].T @ lam
        return bool(mu.min() >= -self._tolerance * max(1.0, np.abs(mu).max()))

    def _equality_minimizer(self, d: QpData, held: np.ndarray | None = None
                            ) -> tuple[np.ndarray | None, np.ndarray | None]:
        """The minimizer subject to A x = b alone, with the diagonal variables
        marked in ``held`` fixed at their lower bounds, and the equalities'
        multipliers; (None, None) where there is none to trust."""
        # (Few numpy calls, method forms: inside the control loop each call's
        # overhead, not its arithmetic, is what costs.)
        k, m = self._k, d.A.shape[0]
        diag = d.H.diagonal()[k:]
        if k < d.H.shape[0] and diag.min() <= 0.0:
            return None, None
        # With x = [y; z], H = blockdiag(H_y, D): z = -(g_z + A_z' lam) / D,
        # which leaves [[H_y, A_y'], [A_y, -A_z D^-1 A_z']] [y; lam] = [-g_y; b + A_z D^-1 g_z].
        A_y, A_z, g_z = d.A[:, :k], d.A[:, k:], d.g[k:]
        if held is not None:  # a held variable's column moves to the right-hand side
            free = ~held
            z_held = d.lb[k:][held]
            b = d.b - A_z[:, held] @ z_held
            A_z, g_z, diag = A_z[:, free], g_z[free], diag[free]
        else:
            b = d.b
        A_zD = A_z / diag
        K = self._K
        if K is None:  # the structure is the caller's problem's, not its numbers': check it once
            tail = d.H[k:, k:]
            if np.any(d.H[:k, k:]) or np.any(d.H[k:, :k]) or np.any(tail - np.diag(np.diagonal(tail))):
                raise ValueError(f"EqualityFirst: the Hessian after the first {k} variables must be "
                                 "diagonal and uncoupled from them (give n_coupled = all variables)")
            K = self._K = np.empty((k + m, k + m))
            self._rhs = np.empty(k + m)
        K[:k, :k] = d.H[:k, :k]
        K[:k, k:] = A_y.T
        K[k:, :k] = A_y
        np.matmul(A_zD, -A_z.T, out=K[k:, k:])
        rhs = self._rhs
        np.negative(d.g[:k], out=rhs[:k])
        np.add(b, A_zD @ g_z, out=rhs[k:])
        _, _, w, info = _dgesv(K, rhs, overwrite_a=True)
        if info != 0:  # singular: A without full row rank; let the solver decide
            return None, None
        x = np.empty(d.H.shape[0])
        x[:k] = w[:k]
        if held is None:
            np.divide(-(g_z + A_z.T @ w[k:]), diag, out=x[k:])
        else:
            x[k:][free] = -(g_z + A_z.T @ w[k:]) / diag
            x[k:][held] = z_held
        return x, w[k:]

    def _feasible(self, x: np.ndarray, d: QpData, but_diagonal_lower: bool = False) -> bool:
        """Within tolerance of every bound and inequality. (A NaN in x fails:
        numpy's min passes it on, and x's own bounds come first. A x = b
        needs no check: LU with pivoting leaves a small residual however
        ill-conditioned the system, and an exactly singular one is caught.)
        ``but_diagonal_lower``: all but the diagonal variables' lower bounds."""
        tol = self._tolerance
        Cx = d.C @ x
        lower = (x[:self._k] - d.lb[:self._k]) if but_diagonal_lower else (x - d.lb)
        return bool(min(lower.min(), (d.ub - x).min(), (Cx - d.l).min(), (d.u - Cx).min()) >= -tol)


SOLVERS = ("proxqp", "osqp", "daqp")


def make_qp_solver(name: str, n: int, n_eq: int, n_in: int, n_coupled: int | None = None,
                   equality_first: bool = True):
    """One of SOLVERS, sized for the controller's problem, behind EqualityFirst
    (``n_coupled``: see there; None, all of them) unless ``equality_first``
    is off (to time the backends themselves)."""
    if name == "proxqp":
        inner = ProxQpSolver(n, n_eq, n_in)
    elif name in ("osqp", "daqp"):
        inner = DrakeQpSolver(n, n_eq, n_in, name)
    else:
        raise ValueError(f"unknown QP solver '{name}'; choose one of {', '.join(SOLVERS)}")
    return EqualityFirst(inner, n if n_coupled is None else n_coupled) if equality_first else inner
