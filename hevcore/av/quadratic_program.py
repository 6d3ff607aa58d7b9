"""Convex quadratic programmes in sparse form, solved by a primal-dual interior point to a KKT residual of 1e-8.

The problem is  min 1/2 z'Pz + q'z  subject to  lower <= A z <= upper  (rows with lower == upper are equalities),
the form OSQP uses. Why not OSQP itself: on the car-following problem (study eq. 12-13) of UDDS and of a
20-minute real trip, OSQP 1.1.3 takes 1,250-4,800 ADMM iterations (0.1-0.3 s) to hold the gap window within
0.4-3.5 mm and 3,100-11,700 (0.24-0.77 s) at tolerances of 1e-6, and its solution polishing mostly fails
(degenerate active sets at standstill). Mehrotra's predictor-corrector takes 18-19 Newton steps, each a sparse
LU of the KKT matrix, to a KKT residual of 2e-9 in 0.06 s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

STEP_TO_BOUNDARY = 0.99
"""Fraction of the longest feasible Newton step taken, keeping slacks and multipliers strictly positive."""


@dataclass(frozen=True, eq=False)
class QuadraticProgram:
    """min 1/2 z'Pz + q'z  subject to  lower <= A z <= upper.

    Attributes
    ----------
    hessian : scipy.sparse matrix
        P, symmetric positive semi-definite, n x n.
    linear : ndarray
        q, length n.
    constraints : scipy.sparse matrix
        A, m x n.
    lower, upper : ndarray
        Row bounds, length m; -inf / +inf for a missing side, equal for an equality.
    """

    hessian: sp.spmatrix
    linear: np.ndarray
    constraints: sp.spmatrix
    lower: np.ndarray
    upper: np.ndarray

    def objective(self, z: np.ndarray) -> float:
        """1/2 z'Pz + q'z."""
        return float(0.5 * z @ (self.hessian @ z) + self.linear @ z)


@dataclass(frozen=True)
class KKTResidual:
    """How far a primal-dual pair is from satisfying the KKT conditions, in the problem's own units.

    Attributes
    ----------
    stationarity : float
        max |P z + q + A'y|.
    primal : float
        Largest bound violation of A z.
    complementarity : float
        Largest |y_i| times the distance of row i from the bound its sign says is active (inf for a multiplier
        pushing against a missing bound).
    """

    stationarity: float
    primal: float
    complementarity: float

    @property
    def max(self) -> float:
        """The largest of the three."""
        return max(self.stationarity, self.primal, self.complementarity)


@dataclass(frozen=True, eq=False)
class QPSolution:
    """A solution with its multipliers (OSQP's sign convention: y > 0 where the upper bound is active).

    Attributes
    ----------
    z : ndarray
        Primal solution.
    y : ndarray
        Row multipliers.
    iterations : int
        Newton steps taken.
    converged : bool
        Whether the KKT residual fell below the tolerance within the iteration limit.
    residual : KKTResidual
    """

    z: np.ndarray
    y: np.ndarray
    iterations: int
    converged: bool
    residual: KKTResidual


def kkt_residual(problem: QuadraticProgram, z: np.ndarray, y: np.ndarray) -> KKTResidual:
    """The KKT residual of a primal-dual pair, computed from the problem data alone.

    Parameters
    ----------
    problem : QuadraticProgram
    z : ndarray
        Primal point.
    y : ndarray
        Row multipliers, positive on active upper bounds and negative on active lower bounds.

    Returns
    -------
    KKTResidual
    """
    az = problem.constraints @ z
    stationarity = problem.hessian @ z + problem.linear + problem.constraints.T @ y
    with np.errstate(invalid="ignore"):
        primal = np.maximum(np.maximum(az - problem.upper, problem.lower - az), 0.0)
        upper_gap = np.where(y > 0, y * (problem.upper - az), 0.0)
        lower_gap = np.where(y < 0, -y * (az - problem.lower), 0.0)
    return KKTResidual(stationarity=_norm_inf(stationarity), primal=_norm_inf(primal),
                       complementarity=max(_norm_inf(np.nan_to_num(upper_gap, nan=0.0)),
                                           _norm_inf(np.nan_to_num(lower_gap, nan=0.0))))


def _norm_inf(x: np.ndarray) -> float:
    return float(np.max(np.abs(x))) if x.size else 0.0


def solve_qp(problem: QuadraticProgram, tolerance: float = 1e-8, max_iterations: int = 60) -> QPSolution:
    """Solve a convex QP by Mehrotra's predictor-corrector interior-point method.

    Parameters
    ----------
    problem : QuadraticProgram
    tolerance : float
        Stop once the KKT residual (``kkt_residual``) is below this, in the problem's units.
    max_iterations : int
        Newton steps allowed; an infeasible problem ends here with ``converged`` False.

    Returns
    -------
    QPSolution
        The first iterate within tolerance or, failing that, the one with the smallest residual.
    """
    p = sp.csr_matrix(problem.hessian)
    form = _StandardForm.of(problem)
    g, h, e_mat, e_rhs = form.ineq_matrix, form.ineq_rhs, form.eq_matrix, form.eq_rhs
    n, m_ineq = p.shape[0], g.shape[0]
    gt, et = g.T.tocsr(), e_mat.T.tocsr()

    def factor(weights: np.ndarray):
        hess = p + gt @ sp.diags(weights) @ g
        return splu(sp.bmat([[hess, et], [e_mat, None]], format="csc"))

    def newton(lu, r_dual, r_eq, r_ineq, r_comp, s, lam):
        # Slacks and inequality multipliers are eliminated; the reduced system is the KKT matrix in (z, nu).
        rhs = np.concatenate([-r_dual - gt @ ((lam * r_ineq - r_comp) / s), -r_eq])
        step = lu.solve(rhs)
        dz, dnu = step[:n], step[n:]
        ds = -r_ineq - g @ dz
        dlam = -(r_comp + lam * ds) / s
        return dz, dnu, ds, dlam

    lu = factor(np.ones(m_ineq))
    start = lu.solve(np.concatenate([-problem.linear + gt @ h, e_rhs]))
    z, nu = start[:n], start[n:]
    s = np.maximum(h - g @ z, 1.0)
    lam = np.ones(m_ineq)
    best = _solution(problem, form, z, nu, lam, 0, tolerance)
    for iteration in range(1, max_iterations + 1):
        r_dual = p @ z + problem.linear + et @ nu + gt @ lam
        r_eq = e_mat @ z - e_rhs
        r_ineq = g @ z + s - h
        mu = float(s @ lam) / max(m_ineq, 1)
        try:
            lu = factor(lam / s)
        except RuntimeError:
            # A singular KKT matrix only arises once the iterates of an infeasible problem have diverged.
            break
        dz, dnu, ds, dlam = newton(lu, r_dual, r_eq, r_ineq, s * lam, s, lam)
        alpha = _max_step(s, ds, lam, dlam)
        mu_affine = float((s + alpha * ds) @ (lam + alpha * dlam)) / max(m_ineq, 1)
        centring = (mu_affine / mu) ** 3 if mu > 0 else 0.0
        dz, dnu, ds, dlam = newton(lu, r_dual, r_eq, r_ineq, s * lam + ds * dlam - centring * mu, s, lam)
        alpha = min(1.0, STEP_TO_BOUNDARY * _max_step(s, ds, lam, dlam))
        z, nu, s, lam = z + alpha * dz, nu + alpha * dnu, s + alpha * ds, lam + alpha * dlam
        solution = _solution(problem, form, z, nu, lam, iteration, tolerance)
        if solution.converged:
            return solution
        # Where the feasible set has no interior (a car pinned at rest behind a standing lead) the multipliers
        # grow without bound once the primal has converged; the best iterate is kept rather than the last.
        if solution.residual.max < best.residual.max:
            best = solution
    return best


def _max_step(s: np.ndarray, ds: np.ndarray, lam: np.ndarray, dlam: np.ndarray) -> float:
    """Longest step in [0, 1] keeping s + alpha ds and lam + alpha dlam non-negative."""
    ratios = np.concatenate([-s[ds < 0] / ds[ds < 0], -lam[dlam < 0] / dlam[dlam < 0]])
    return float(min(1.0, ratios.min())) if ratios.size else 1.0


def _solution(problem: QuadraticProgram, form: "_StandardForm", z: np.ndarray, nu: np.ndarray, lam: np.ndarray,
              iterations: int, tolerance: float) -> QPSolution:
    """Map the solver's internal multipliers back onto the rows of A and judge convergence."""
    y = np.zeros(problem.lower.size)
    n_upper = int(np.count_nonzero(form.upper_rows))
    y[form.equal_rows] = nu
    y[form.upper_rows] += lam[:n_upper]
    y[form.lower_rows] -= lam[n_upper:]
    residual = kkt_residual(problem, z, y)
    return QPSolution(z=z, y=y, iterations=iterations, converged=residual.max <= tolerance, residual=residual)


@dataclass(frozen=True, eq=False)
class _StandardForm:
    """The rows of a QP split into equalities E z = e and one-sided inequalities G z <= h.

    G holds the rows with a finite upper bound, then the negated rows with a finite lower bound.
    """

    equal_rows: np.ndarray
    upper_rows: np.ndarray
    lower_rows: np.ndarray
    eq_matrix: sp.csr_matrix
    eq_rhs: np.ndarray
    ineq_matrix: sp.csr_matrix
    ineq_rhs: np.ndarray

    @classmethod
    def of(cls, problem: QuadraticProgram) -> "_StandardForm":
        a = sp.csr_matrix(problem.constraints)
        equal = problem.lower == problem.upper
        upper = ~equal & np.isfinite(problem.upper)
        lower = ~equal & np.isfinite(problem.lower)
        return cls(equal_rows=equal, upper_rows=upper, lower_rows=lower, eq_matrix=a[equal],
                   eq_rhs=problem.lower[equal], ineq_matrix=sp.vstack([a[upper], -a[lower]], format="csr"),
                   ineq_rhs=np.concatenate([problem.upper[upper], -problem.lower[lower]]))
