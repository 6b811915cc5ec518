"""Stiffnesses of the docs/model.md default seta (tapered 60 deg arc, theta0 = 45 deg) and their check.

Reference: the unit-load (Castigliano) integrals of the same curved, tapered beam with axial, shear and
bending terms (:func:`fem.reference.unit_load_compliance`, adaptive quadrature to 1e-13), turned into
``K_f, K_m, K_c, K_g, K_t`` by the docs/model.md definitions.  ``err``: the largest relative error of the five
(P3, 12 elements).  Run as a script for the table and a PNG of the seta under a guided-tip load.
"""
from fem import Contact, Seta, solve, stiffness
from fem.reference import unit_load_compliance
from fem.stiffnesses import compliance_to_stiffness

FIVE = ("K_f", "K_m", "K_c", "K_g", "K_t")
seta = Seta()
result = stiffness(seta, order=3, n_elements=12)
reference = compliance_to_stiffness(unit_load_compliance(seta), seta.chord_length)
err = max(abs(getattr(result, k) / reference[k] - 1.0) for k in FIVE)

if __name__ == "__main__":
    from _output import parser, run

    args = parser("fem_seta_stiffness", __doc__.splitlines()[0]).parse_args()
    for k in FIVE + ("beta_f", "beta_m", "eta"):
        print(f"{k:7s} {getattr(result, k):.8e}  reference {reference[k]:.8e}")
    print("dimensionless", result.dimensionless(Contact()))
    print("max relative error", err, "computed in", result.seconds, "s")
    P = 0.5 * (result.K_c + result.K_g) / seta.chord_length  # about 0.5 rad of chord rotation
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "fem_seta_stiffness.png"
    print(f"wrote {run('examples/fem_seta_stiffness.py', lambda: solve(seta, shear=P, tip='guided', steps=4).plot(path))}")
