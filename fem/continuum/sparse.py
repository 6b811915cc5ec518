"""Fixed-pattern sparse assembly and factorisations that reuse their ordering.

The tangent of the continuum model has the same sparsity pattern at every Newton iteration,
load step and ray: only its values change. :class:`FixedPattern` is built once from the
(row, column) index pairs of every contribution (element matrices, the interface matrix, the
root body's couplings); it maps each contribution to its slot in the data array of one CSC
matrix, so an assembly is a single ``np.bincount``.

Two factorisations of such a matrix, both with the fill-reducing ordering computed once:

* :class:`LDLFactor` (default): ``P A P^T = L D L^T`` by QDLDL (package ``qdldl``), with its
  approximate-minimum-degree ordering and elimination tree computed when the solver is made and
  reused by every numerical refactorisation of the same pattern. No pivoting, which suits the
  tangent here: it is symmetric, and positive definite on every stable equilibrium. By
  Sylvester's law of inertia the number of negative entries of ``D`` is the number of negative
  eigenvalues of ``A``, so the factor says directly whether the tangent is indefinite.
* :class:`LUFactor`: SuperLU (scipy) on the matrix stored with SuperLU's minimum-degree ordering
  on ``A^T + A`` computed once, factorised with ``permc_spec="NATURAL"`` and partial pivoting;
  ``sign det A = sign(Pr) sign(Pc) prod sign(U_ii)``, the permutation signs from their cycle
  counts (vectorised pointer jumping).

Measured on the default mesh (3954 unknowns, docs/benchmarks.md), a fresh ``splu`` with its own
ordering takes 1.2–1.9 times the time of :class:`LUFactor`'s refactorisation, which takes 2.1–2.5
times that of :class:`LDLFactor`'s (the ranges: a loaded and a quieter machine).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

TRIANGLES = ("full", "upper")


def permutation_sign(p: np.ndarray) -> int:
    """Sign (+1 even, -1 odd) of the permutation ``p`` (a rearrangement of ``0 .. n-1``).

    ``sign = (-1)^(n - cycles)``; the cycles are counted by pointer jumping: after ``k`` rounds
    ``label[i]`` is the smallest index among ``p^j(i)``, ``j < 2^k``, so after
    ``ceil(log2 n)`` rounds it is the smallest index of ``i``'s cycle, and each cycle has exactly
    one element equal to its label.
    """
    p = np.asarray(p, dtype=np.intp)
    n = p.size
    if n == 0:
        return 1
    label = np.arange(n)
    jump = p.copy()
    for _ in range(int(np.ceil(np.log2(max(n, 2)))) + 1):
        label = np.minimum(label, label[jump])
        jump = jump[jump]
    cycles = int(np.count_nonzero(label == np.arange(n)))
    return -1 if (n - cycles) % 2 else 1


def lu_det_sign(lu) -> int:
    """Sign of det(A) from SuperLU's ``Pr A Pc = L U`` (``L`` has a unit diagonal); 0 if singular."""
    d = lu.U.diagonal()
    if np.any(d == 0):
        return 0
    neg = int(np.count_nonzero(d < 0))
    return (-1 if neg % 2 else 1) * permutation_sign(lu.perm_r) * permutation_sign(lu.perm_c)


@dataclass(frozen=True, eq=False)
class FixedPattern:
    """A symmetric sparsity pattern stored permuted, as CSC, with slots for given index pairs.

    Build with :meth:`build`. The stored matrix is ``A[perm][:, perm]``, whole (``"full"``) or
    its upper triangle (``"upper"``; entries below the diagonal are dropped by :meth:`slots`,
    which is right for a symmetric matrix whose every entry is also given transposed).

    Attributes
    ----------
    n : int
        Matrix size.
    triangle : {"full", "upper"}
    perm, inverse : ndarray of int, shape (n,)
        The ordering and its inverse (``inverse[perm] = arange(n)``).
    indices, indptr : ndarray of int32
        CSC structure of the stored matrix.
    """

    n: int
    triangle: str
    perm: np.ndarray = field(repr=False)
    inverse: np.ndarray = field(repr=False)
    indices: np.ndarray = field(repr=False)
    indptr: np.ndarray = field(repr=False)
    _keys: np.ndarray = field(repr=False)

    @property
    def nnz(self) -> int:
        """Stored entries."""
        return int(self.indices.size)

    @property
    def dump(self) -> int:
        """The slot that :meth:`slots` gives a dropped entry: one past the last stored one."""
        return self.nnz

    @classmethod
    def build(cls, n: int, rows: np.ndarray, cols: np.ndarray, triangle: str = "full",
              ordering: str = "MMD_AT_PLUS_A") -> "FixedPattern":
        """Pattern of the pairs ``(rows, cols)``, their transposes and the diagonal.

        Parameters
        ----------
        n : int
            Matrix size.
        rows, cols : ndarray of int
            Every position that can be non-zero.
        triangle : {"full", "upper"}
            Store the whole matrix or its upper triangle.
        ordering : str
            SuperLU ``permc_spec`` used once to compute the ordering, or ``"NATURAL"`` (none). The
            ordering depends on the pattern only; SuperLU returns it from a factorisation, done
            here once on the pattern with a dominant diagonal.
        """
        import scipy.sparse as sp
        from scipy.sparse.linalg import splu

        if triangle not in TRIANGLES:
            raise ValueError(f"FixedPattern: triangle = {triangle!r}, allowed {TRIANGLES}")
        rows = np.asarray(rows, dtype=np.int64).ravel()
        cols = np.asarray(cols, dtype=np.int64).ravel()
        diag = np.arange(n, dtype=np.int64)
        r = np.concatenate([rows, cols, diag])
        c = np.concatenate([cols, rows, diag])
        if ordering == "NATURAL":
            perm = np.arange(n)
        else:
            A = sp.csc_matrix((np.ones(r.size), (r, c)), shape=(n, n))
            A = (A + sp.diags(np.asarray(A.sum(axis=0)).ravel() + 1.0)).tocsc()
            lu = splu(A, permc_spec=ordering)
            # SuperLU factors A Pc with Pc[i, perm_c[i]] = 1: column i of A goes to place perm_c[i]
            perm = np.argsort(lu.perm_c)
        inverse = np.empty(n, dtype=np.int64)
        inverse[perm] = np.arange(n)
        pr, pc = inverse[r], inverse[c]
        if triangle == "upper":
            keep = pr <= pc
            pr, pc = pr[keep], pc[keep]
        keys = np.unique(pc * n + pr)  # column-major: sorted by column, then row
        kcol, krow = np.divmod(keys, n)
        indptr = np.concatenate([[0], np.cumsum(np.bincount(kcol, minlength=n))]).astype(np.int32)
        return cls(n=n, triangle=triangle, perm=perm, inverse=inverse, indices=krow.astype(np.int32),
                   indptr=indptr, _keys=keys)

    def slots(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Positions in the data array of the entries ``(rows, cols)`` (unpermuted indices).

        Entries below the diagonal of an ``"upper"`` pattern get :attr:`dump`.

        Raises
        ------
        ValueError
            If an entry lies outside the pattern.
        """
        pr = self.inverse[np.asarray(rows, dtype=np.int64)]
        pc = self.inverse[np.asarray(cols, dtype=np.int64)]
        below = (pr > pc) if self.triangle == "upper" else np.zeros(pr.shape, dtype=bool)
        # an entry below the diagonal of an upper pattern is dropped, if its transpose is stored
        keys = np.where(below, pr * self.n + pc, pc * self.n + pr)
        pos = np.searchsorted(self._keys, keys)
        found = (pos < self._keys.size) & (self._keys[np.minimum(pos, self._keys.size - 1)] == keys)
        pos = np.where(below, self.dump, pos)
        if not np.all(found):
            raise ValueError("FixedPattern.slots: an entry outside the pattern")
        return pos

    def assemble(self, slots: np.ndarray, values: np.ndarray) -> np.ndarray:
        """Data array (nnz,) of the sum of ``values`` placed at ``slots`` (dropped ones discarded)."""
        return np.bincount(slots, weights=values, minlength=self.nnz + 1)[:self.nnz]

    def matrix(self, data: np.ndarray):
        """The stored (permuted) matrix with the given data, as CSC."""
        import scipy.sparse as sp

        return sp.csc_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))


class LDLFactor:
    """``L D L^T`` of a symmetric matrix on an ``"upper"`` :class:`FixedPattern`, refactorised in place.

    The ordering and the symbolic factorisation are made once (by the first :meth:`factorise`)
    and reused by every later one. One object holds one factorisation at a time.
    """

    triangle = "upper"
    ordering = "NATURAL"  # QDLDL orders by approximate minimum degree itself

    def __init__(self, pattern: FixedPattern):
        if pattern.triangle != "upper":
            raise ValueError(f"LDLFactor: pattern.triangle = {pattern.triangle!r}, expected 'upper'")
        self.pattern = pattern
        self._solver = None
        self._d = None

    def factorise(self, data: np.ndarray) -> bool:
        """Factorise the matrix with these data; False (and no usable factor) on a zero or non-finite pivot."""
        import qdldl

        self._d = None
        A = self.pattern.matrix(data)
        try:
            if self._solver is None:
                self._solver = qdldl.Solver(A, upper=True)
            else:
                self._solver.update(A, upper=True)
            d = self._solver.factors()[1]
        except (ValueError, RuntimeError):
            self._solver = None  # QDLDL reports a zero pivot met while building as a bad pattern
            return False
        if not (np.all(np.isfinite(d)) and np.all(d != 0)):
            return False
        self._d = d
        return True

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``x`` with ``A x = b``; b of shape (n,) (original numbering)."""
        p = self.pattern
        x = np.empty(p.n)
        x[p.perm] = self._solver.solve(np.ascontiguousarray(b[p.perm], dtype=float))
        return x

    @property
    def negative_pivots(self) -> int:
        """Number of negative eigenvalues of the factorised matrix (Sylvester's law of inertia)."""
        return int(np.count_nonzero(self._d < 0))

    @property
    def det_sign(self) -> int:
        """Sign of det(A)."""
        return -1 if self.negative_pivots % 2 else 1


class LUFactor:
    """LU factors (SuperLU, partial pivoting) of a matrix on a ``"full"`` :class:`FixedPattern`.

    The pattern carries a fill-reducing ordering; SuperLU is called with ``permc_spec="NATURAL"``.
    """

    triangle = "full"
    ordering = "MMD_AT_PLUS_A"

    def __init__(self, pattern: FixedPattern):
        if pattern.triangle != "full":
            raise ValueError(f"LUFactor: pattern.triangle = {pattern.triangle!r}, expected 'full'")
        self.pattern = pattern
        self._lu = None
        self._sign = None

    def factorise(self, data: np.ndarray) -> bool:
        """Factorise; False on an exactly singular matrix."""
        from scipy.sparse.linalg import splu

        self._sign = None
        try:
            self._lu = splu(self.pattern.matrix(data), permc_spec="NATURAL")
        except RuntimeError:
            self._lu = None
            return False
        return True

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``x`` with ``A x = b``; b of shape (n,) (original numbering)."""
        p = self.pattern
        x = np.empty(p.n)
        x[p.perm] = self._lu.solve(np.ascontiguousarray(b[p.perm], dtype=float))
        return x

    @property
    def det_sign(self) -> int:
        """Sign of det(A) (symmetric permutations leave it unchanged); computed once, on demand."""
        if self._sign is None:
            self._sign = lu_det_sign(self._lu)
        return self._sign

    @property
    def negative_pivots(self) -> int:
        """0 or 1 from the determinant's sign: an LU factor does not give the inertia."""
        return 1 if self.det_sign < 0 else 0


FACTORS = {"ldl": LDLFactor, "lu": LUFactor}
