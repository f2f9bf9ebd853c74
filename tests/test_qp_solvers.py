"""The controller's QP solvers: the equality-constrained shortcut is exact
when no inequality is active, or only lower bounds of the diagonal
variables (held there, an active-set step), and hands over to the QP
solver otherwise."""

import numpy as np
import pytest

from drake_director.control.qp_solvers import QpData, QpSolveError, make_qp_solver

N_COUPLED, N_DIAG, N_EQ, N_IN = 6, 4, 3, 5


def problem(seed: int = 0, **changes) -> QpData:
    """A QP shaped like the controller's: a dense block, then variables with
    a diagonal Hessian block (regularization only), loose bounds and limits."""
    rng = np.random.default_rng(seed)
    n = N_COUPLED + N_DIAG
    J = rng.normal(size=(N_COUPLED + 2, N_COUPLED))
    H = np.zeros((n, n))
    H[:N_COUPLED, :N_COUPLED] = J.T @ J + 0.1 * np.eye(N_COUPLED)
    H[N_COUPLED:, N_COUPLED:] = np.diag(rng.uniform(0.5, 2.0, N_DIAG))
    d = QpData(
        H=H, g=rng.normal(size=n), A=rng.normal(size=(N_EQ, n)), b=rng.normal(size=N_EQ),
        C=rng.normal(size=(N_IN, n)), l=np.full(N_IN, -1e3), u=np.full(N_IN, 1e3),
        lb=np.full(n, -1e3), ub=np.full(n, np.inf),
    )
    for key, value in changes.items():
        setattr(d, key, value)
    return d


def equality_minimizer(d: QpData) -> np.ndarray:
    n, m = d.H.shape[0], d.A.shape[0]
    K = np.block([[d.H, d.A.T], [d.A, np.zeros((m, m))]])
    return np.linalg.solve(K, np.concatenate([-d.g, d.b]))[:n]


def solver():
    return make_qp_solver("proxqp", N_COUPLED + N_DIAG, N_EQ, N_IN, n_coupled=N_COUPLED)


def test_with_no_inequality_active_the_equality_minimizer_is_the_answer():
    s = solver()
    d = problem()
    x = s.solve(d)
    assert s.shortcuts == 1
    np.testing.assert_allclose(x, equality_minimizer(d), atol=1e-9)
    np.testing.assert_allclose(d.A @ x, d.b, atol=1e-9)
    # The QP solver alone finds the same point (to its tolerance).
    np.testing.assert_allclose(s.inner.solve(d), x, atol=1e-3)


def test_a_diagonal_variable_below_its_lower_bound_is_held_there_exactly():
    d = problem(1)
    x_eq = equality_minimizer(d)
    d.lb = d.lb.copy()
    d.lb[-1] = x_eq[-1] + 0.5  # the last diagonal variable must not go below its free optimum + 0.5
    s = solver()
    x = s.solve(d)
    assert s.shortcuts == 1 and s.calls == 1
    assert x[-1] == d.lb[-1]
    np.testing.assert_allclose(d.A @ x, d.b, atol=1e-9)
    np.testing.assert_allclose(x, s.inner.solve(d), atol=1e-3)  # the QP solver's answer
    cost = lambda y: 0.5 * y @ d.H @ y + d.g @ y  # noqa: E731
    assert cost(x) > cost(x_eq)


@pytest.mark.parametrize("active", ["upper bound", "inequality"])
def test_an_active_constraint_hands_the_problem_to_the_qp_solver(active):
    d = problem(1)
    x_eq = equality_minimizer(d)
    if active == "upper bound":  # the last diagonal variable must stay 0.5 below its free optimum
        d.ub = d.ub.copy()
        d.ub[-1] = x_eq[-1] - 0.5
    else:
        d.u = d.u.copy()
        d.u[0] = (d.C @ x_eq)[0] - 0.5
    s = solver()
    x = s.solve(d)
    assert s.shortcuts == 0 and s.calls == 1
    np.testing.assert_allclose(d.A @ x, d.b, atol=1e-3)
    if active == "upper bound":
        assert x[-1] == pytest.approx(d.ub[-1], abs=1e-3)
    else:
        assert (d.C @ x)[0] == pytest.approx(d.u[0], abs=1e-3)
    # The constraint costs something: the free minimizer, which breaks it, is cheaper.
    cost = lambda y: 0.5 * y @ d.H @ y + d.g @ y  # noqa: E731
    assert cost(x) > cost(x_eq)


def test_the_reduced_system_matches_the_full_one():
    d = problem(2)
    reduced, full = solver(), make_qp_solver("proxqp", N_COUPLED + N_DIAG, N_EQ, N_IN)
    np.testing.assert_allclose(reduced.solve(d), full.solve(d), atol=1e-10)
    assert reduced.shortcuts == full.shortcuts == 1


def test_dependent_equalities_fall_back_rather_than_guess():
    d = problem(3)
    d.A = np.vstack([d.A[:2], d.A[0]])  # the third row repeats the first
    d.b = np.concatenate([d.b[:2], d.b[:1]])
    s = solver()
    x = s.solve(d)
    assert s.shortcuts == 0
    np.testing.assert_allclose(d.A @ x, d.b, atol=1e-3)


def test_after_a_miss_the_shortcut_waits_before_it_is_tried_again():
    free = problem(4)
    bound = problem(4)
    bound.ub = bound.ub.copy()
    bound.ub[-1] = equality_minimizer(free)[-1] - 0.5
    s = make_qp_solver("proxqp", N_COUPLED + N_DIAG, N_EQ, N_IN, n_coupled=N_COUPLED)
    s.solve(bound)  # a miss
    for _ in range(8):  # the default wait: the QP solver answers, and answers right
        np.testing.assert_allclose(s.solve(free), equality_minimizer(free), atol=1e-3)
    assert s.shortcuts == 0
    np.testing.assert_allclose(s.solve(free), equality_minimizer(free), atol=1e-9)
    assert s.shortcuts == 1 and s.calls == 10


def test_a_nan_in_the_problem_is_never_passed_off_as_a_solution():
    d = problem(5)
    d.g = d.g.copy()
    d.g[-1] = np.nan
    s = solver()
    with pytest.raises(QpSolveError):  # the shortcut declines; the QP solver reports the failure
        s.solve(d)
    assert s.calls == 1 and s.shortcuts == 0


def test_a_hessian_without_the_promised_structure_is_refused():
    d = problem(6)
    d.H = d.H.copy()
    d.H[0, -1] = d.H[-1, 0] = 0.3  # couples a "diagonal" variable to the dense block
    with pytest.raises(ValueError, match="n_coupled"):
        solver().solve(d)
    # Told the truth (every variable coupled), it solves it exactly.
    full = make_qp_solver("proxqp", N_COUPLED + N_DIAG, N_EQ, N_IN)
    np.testing.assert_allclose(full.solve(d), equality_minimizer(d), atol=1e-9)
    assert full.shortcuts == 1


def test_held_weights_give_the_qp_solution_or_hand_over():
    """Pyramid-like weights (lower bound 0) in random problems: whenever the
    shortcut answers, holding some weights at zero, its answer is the QP's
    solution; when holding them would not be optimal it hands over."""
    held_answers = handed_over = 0
    for seed in range(200):
        d = problem(100 + seed)
        d.lb = np.concatenate([np.full(N_COUPLED, -1e3), np.zeros(N_DIAG)])
        free = equality_minimizer(d)
        if free[N_COUPLED:].min() >= 0.0:
            continue  # nothing to hold
        s = solver()
        x = s.solve(d)
        reference = make_qp_solver("proxqp", N_COUPLED + N_DIAG, N_EQ, N_IN, equality_first=False)
        np.testing.assert_allclose(x, reference.solve(d), atol=2e-3)
        if s.shortcuts:
            held_answers += 1
            assert np.all(x[N_COUPLED:] >= 0.0) and np.any(x[N_COUPLED:] == 0.0)
            np.testing.assert_allclose(d.A @ x, d.b, atol=1e-9)
        else:
            handed_over += 1
    assert held_answers > 20 and handed_over > 0, (held_answers, handed_over)
