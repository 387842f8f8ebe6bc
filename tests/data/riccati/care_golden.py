"""Golden steady-state Kalman filter covariance for design_22.json, by SciPy.

Reads A, C, W, V from design_22.json (written by
`cargo test -p occupant-analysis --release --test riccati_problem -- --ignored
dump_design_problem`),
solves A P + P A^T - P C^T V^-1 C P + W = 0 as the dual CARE
scipy.linalg.solve_continuous_are(A.T, C.T, W, V), and writes to design_22_golden.json: that P,
P refined by one Newton step (F dP + dP F^T + Res(P) = 0 with F = A - P C^T V^-1 C, by
scipy.linalg.solve_continuous_lyapunov), their relative residuals and the versions used.
Run by hand (needs numpy and scipy), not by CI:

    python3 tests/data/riccati/care_golden.py
"""

import json
import pathlib

import numpy as np
import scipy
import scipy.linalg

HERE = pathlib.Path(__file__).resolve().parent


def relative_residual(a, c, w, v, p):
    """||A P + P A^T - P C^T V^-1 C P + W||_F over the sum of the terms' Frobenius norms."""
    ap = a @ p
    pgp = p @ c.T @ np.linalg.solve(v, c @ p)
    terms = [ap, ap.T, pgp, w]
    return np.linalg.norm(ap + ap.T - pgp + w) / sum(np.linalg.norm(t) for t in terms)


def newton_step(a, c, w, v, p):
    """P + dP with F dP + dP F^T = -Res(P), F = A - P C^T V^-1 C: one Newton-Kleinman step."""
    pc = p @ c.T
    residual = a @ p + p @ a.T - pc @ np.linalg.solve(v, pc.T) + w
    f = a - pc @ np.linalg.solve(v, c)
    refined = p + scipy.linalg.solve_continuous_lyapunov(f, -residual)
    return 0.5 * (refined + refined.T)


def main():
    problem = json.loads((HERE / "design_22.json").read_text())
    a, c, w, v = (np.array(problem[k], dtype=float) for k in ("a", "c", "w", "v"))
    p = scipy.linalg.solve_continuous_are(a.T, c.T, w, v)
    p = 0.5 * (p + p.T)
    refined = newton_step(a, c, w, v, p)
    gain = refined @ c.T @ np.linalg.inv(v)
    golden = {
        "generator": f"scipy {scipy.__version__}, numpy {np.__version__}: "
        "solve_continuous_are(A.T, C.T, W, V), then one Newton step",
        "residual": relative_residual(a, c, w, v, p),
        "refined_residual": relative_residual(a, c, w, v, refined),
        "max_real_part": float(np.max(np.linalg.eigvals(a - gain @ c).real)),
        "p": p.tolist(),
        "p_refined": refined.tolist(),
    }
    (HERE / "design_22_golden.json").write_text(json.dumps(golden, indent=2) + "\n")
    print(
        f"residual {golden['residual']:.3e}, refined {golden['refined_residual']:.3e}, "
        f"correction {np.linalg.norm(refined - p) / np.linalg.norm(p):.3e}, "
        f"max real part {golden['max_real_part']:.6g} 1/s"
    )


if __name__ == "__main__":
    main()
