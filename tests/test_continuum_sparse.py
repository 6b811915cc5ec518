"""Fixed-pattern assembly and the factorisations of fem.continuum.sparse against dense linear algebra."""
import itertools

import numpy as np
import pytest

from fem.continuum.sparse import FACTORS, FixedPattern, LDLFactor, LUFactor, permutation_sign


def test_permutation_sign_matches_the_determinant_of_the_permutation_matrix():
    rng = np.random.default_rng(0)
    perms = [np.array(p) for p in itertools.permutations(range(5))]
    perms += [rng.permutation(n) for n in (1, 2, 17, 64, 257) for _ in range(5)]
    for p in perms:
        expected = round(np.linalg.det(np.eye(p.size)[p]))
        assert permutation_sign(p) == expected


def _random_symmetric(n, rng, shift):
    """A sparse symmetric matrix (a banded-plus-random pattern) with the spectrum moved by ``shift``."""
    rows, cols = [], []
    for k in range(n):
        for j in range(k, min(n, k + 3)):
            rows.append(k), cols.append(j)
    extra = rng.integers(0, n, size=(n, 2))
    rows += list(extra[:, 0])
    cols += list(extra[:, 1])
    rows, cols = np.array(rows, dtype=np.int64), np.array(cols, dtype=np.int64)
    vals = rng.standard_normal(rows.size)
    A = np.zeros((n, n))
    np.add.at(A, (rows, cols), vals)
    A = A + A.T
    A += shift * np.eye(n)
    return A, rows, cols


@pytest.mark.parametrize("name", sorted(FACTORS))
@pytest.mark.parametrize("shift", [12.0, 0.5, -0.7])
def test_factor_solves_and_counts_negative_eigenvalues(name, shift):
    rng = np.random.default_rng(3)
    n = 40
    A, rows, cols = _random_symmetric(n, rng, shift)
    cls = FACTORS[name]
    pat = FixedPattern.build(n, rows, cols, cls.triangle, cls.ordering)
    r, c = np.nonzero(A)
    data = pat.assemble(pat.slots(r, c), A[r, c])
    f = cls(pat)
    assert f.factorise(data)
    b = rng.standard_normal(n)
    np.testing.assert_allclose(A @ f.solve(b), b, atol=1e-9 * np.abs(b).max() * np.linalg.cond(A))
    neg = int(np.sum(np.linalg.eigvalsh(A) < 0))
    assert f.det_sign == (-1 if neg % 2 else 1)
    if name == "ldl":
        assert f.negative_pivots == neg  # Sylvester's law of inertia
    else:
        assert f.negative_pivots == (neg % 2)


def test_pattern_assembles_duplicates_and_rejects_entries_outside_it():
    rows, cols = np.array([0, 1, 1, 2]), np.array([1, 1, 1, 0])
    for triangle in ("full", "upper"):
        pat = FixedPattern.build(3, rows, cols, triangle)
        M = pat.matrix(pat.assemble(pat.slots(rows, cols), np.ones(4))).toarray()
        dense = np.zeros((3, 3))  # stored = A[perm][:, perm]
        for r, c in zip(rows, cols):
            i, j = pat.inverse[r], pat.inverse[c]
            if triangle == "full" or i <= j:
                dense[i, j] += 1
        np.testing.assert_array_equal(M, dense)
        with pytest.raises(ValueError, match="outside the pattern"):
            pat.slots(np.array([1]), np.array([2]))
    with pytest.raises(ValueError, match="triangle"):
        FixedPattern.build(3, rows, cols, "lower")


def test_ldl_reports_a_zero_pivot_instead_of_a_factor():
    pat = FixedPattern.build(2, np.array([0, 0, 1]), np.array([0, 1, 1]), "upper", "NATURAL")
    f = LDLFactor(pat)
    A = np.array([[0.0, 1.0], [1.0, 0.0]])  # indefinite and needs pivoting: no LDL^T without it
    r, c = np.nonzero(np.triu(np.ones((2, 2))))
    assert not f.factorise(pat.assemble(pat.slots(r, c), A[r, c]))
    A = np.array([[2.0, 1.0], [1.0, 3.0]])
    assert f.factorise(pat.assemble(pat.slots(r, c), A[r, c]))  # and recovers
    np.testing.assert_allclose(f.solve(np.array([1.0, 0.0])), np.linalg.solve(A, [1.0, 0.0]))
    with pytest.raises(ValueError, match="expected 'upper'"):
        LDLFactor(FixedPattern.build(2, np.array([0]), np.array([1]), "full"))
    with pytest.raises(ValueError, match="expected 'full'"):
        LUFactor(pat)
