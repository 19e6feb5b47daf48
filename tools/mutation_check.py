"""Scripted mutation check of railctl's numeric core: python tools/mutation_check.py

Each mutation is one plausible slip in a formula (a sign, a factor, a dropped
term, a transposed index, a boundary). It is applied to the source in place,
the tests that cover that code run (``pytest -x -q``), and the file is
restored whatever happens. A mutation is *killed* when the tests fail. The
script prints one line per mutation and the kill rate; it exits 1 below the
target rate (95 %) or when a mutation no longer applies (its text changed:
update the list with the code).

Options: ``--only SUBSTRING`` runs the mutations whose label contains it;
``--list`` prints them without running.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = 0.95

# (label, file, original text, mutated text, test files)
MUTATIONS = [
    (
        "state matrix: sign of -M^-1 K",
        "railctl/models/vehicle.py",
        "A[n:, :n] = -Minv @ asm.K",
        "A[n:, :n] = Minv @ asm.K",
        ["tests/test_system.py"],
    ),
    (
        "state matrix: factor on the track-velocity column",
        "railctl/models/vehicle.py",
        "B[n:, 1 : 2 * n_w : 2] = Minv @ asm.Ct",
        "B[n:, 1 : 2 * n_w : 2] = 0.5 * Minv @ asm.Ct",
        ["tests/test_system.py"],
    ),
    (
        "spring-force D row without its stiffness",
        "railctl/models/vehicle.py",
        'k * defl_c, k * defl_d, "force"',
        'k * defl_c, defl_d, "force"',
        ["tests/test_points.py"],
    ),
    (
        "actuator reaction sign in a contact force",
        "railctl/models/vehicle.py",
        "d_row[3 * n_w :] = -asm.act_rows[:, t]",
        "d_row[3 * n_w :] = asm.act_rows[:, t]",
        ["tests/test_points.py"],
    ),
    (
        "wheelset inertia sign in Q",
        "railctl/models/vehicle.py",
        "d_row[2 * n_w + i] = -asm.rigid_mass[i]",
        "d_row[2 * n_w + i] = asm.rigid_mass[i]",
        ["tests/test_system.py"],
    ),
    (
        "wheelbase delay: phase sign of the explicit weights",
        "railctl/analysis/frequency/kernel.py",
        "out = (np.cos(phase) - 1j * np.sin(phase))[which.reshape(-1)]",
        "out = (np.cos(phase) + 1j * np.sin(phase))[which.reshape(-1)]",
        ["tests/test_frf.py", "tests/test_frf_pairs.py"],
    ),
    (
        "wheelbase delay: phase sign in the fused real-form kernel",
        "railctl/analysis/frequency/pairs.py",
        'im -= np.einsum("ogm,gm->om", hr[:, moving], sn)',
        'im += np.einsum("ogm,gm->om", hr[:, moving], sn)',
        ["tests/test_frf.py", "tests/test_frf_pairs.py"],
    ),
    (
        "track derivative channels: the numerator's shift by the channel's power",
        "railctl/analysis/frequency/pairs.py",
        'cp += np.einsum("jgi,oip->jogp", take[shift + 1], modes.alpha)',
        'cp += np.einsum("jgi,oip->jogp", take[shift], modes.alpha)',
        ["tests/test_frf.py", "tests/test_frf_pairs.py"],
    ),
    (
        "series regions in real form: the remainder's residue scaling at 0",
        "railctl/analysis/frequency/kernel.py",
        "scale = lam**-p if at_zero else lam**p",
        "scale = lam**-(p - 1) if at_zero else lam**p",
        ["tests/test_frf.py", "tests/test_frf_pairs.py"],
    ),
    (
        "real-pair FRF kernel: Horner in -w^2 loses its sign",
        "railctl/analysis/frequency/pairs.py",
        "negw2, sq = -w2, w2b[:, :m]",
        "negw2, sq = w2, w2b[:, :m]",
        ["tests/test_frf.py", "tests/test_frf_pairs.py"],
    ),
    (
        "real-pair FRF kernel: sign of the 2 a r term",
        "railctl/analysis/frequency/pairs.py",
        "kb = np.concatenate([-cr, 2.0 * modes.a * cp], axis=2)",
        "kb = np.concatenate([-cr, -2.0 * modes.a * cp], axis=2)",
        ["tests/test_frf.py", "tests/test_frf_pairs.py"],
    ),
    (
        "real-pair FRF kernel: real modes' residue term",
        "railctl/analysis/frequency/pairs.py",
        "ka = np.concatenate([cp, -modes.ar * cr], axis=2)",
        "ka = np.concatenate([cp, modes.ar * cr], axis=2)",
        ["tests/test_frf.py", "tests/test_frf_pairs.py"],
    ),
    (
        "closed-form 2x2 poles: the smaller real root",
        "railctl/analysis/random/covariance.py",
        "complex(det / big if big != 0.0 else 0.0)",
        "complex(big / det if det != 0.0 else 0.0)",
        ["tests/test_covariance_kernels.py"],
    ),
    (
        "Kronecker Lyapunov matrix: the X A^T term overwrites instead of adding",
        "railctl/analysis/random/covariance.py",
        "K[pos_right] += A.reshape(-1)",
        "K[pos_right] = A.reshape(-1)",
        ["tests/test_covariance_kernels.py"],
    ),
    (
        "Lyapunov (Kronecker form): sign of Q",
        "railctl/analysis/random/covariance.py",
        "_GESV(K, -Q.reshape(-1, 1))",
        "_GESV(K, Q.reshape(-1, 1))",
        ["tests/test_random.py"],
    ),
    (
        "band variance: feedthrough over w2 + w1",
        "railctl/analysis/random/covariance.py",
        "* (w2 - w1)",
        "* (w2 + w1)",
        ["tests/test_band_kernels.py"],
    ),
    (
        "lagged covariance: sign of the feedthrough cross term",
        "railctl/analysis/random/lagged.py",
        "+ Gs @ Pgg  # c^T X_i + G_i P_gg",
        "- Gs @ Pgg  # c^T X_i + G_i P_gg",
        ["tests/test_lagged.py"],
    ),
    (
        "spectral: Filon lag sign of the cross terms",
        "railctl/analysis/random/spectral.py",
        "_filon(w[k:], g, taus[j] - taus[i])",
        "_filon(w[k:], g, taus[i] - taus[j])",
        ["tests/test_random.py"],
    ),
    (
        "shaping filter: |G|^2 = 2 pi S instead of pi S",
        "railctl/track/factor.py",
        "math.sqrt(math.pi * v) * B_O",
        "math.sqrt(2 * math.pi * v) * B_O",
        ["tests/test_track_filters.py"],
    ),
    (
        "P95: Satterthwaite degrees of freedom without the 2",
        "railctl/analysis/ride/p95.py",
        "max(2.0 * variance * variance / var_ms, 1.0)",
        "max(variance * variance / var_ms, 1.0)",
        ["tests/test_comfort_model.py"],
    ),
    (
        "comfort: band mask of the P95 spectrum dropped",
        "railctl/analysis/ride/comfort.py",
        "g[(f < band[0]) | (f > band[1])] = 0.0",
        "pass",
        ["tests/test_comfort_model.py"],
    ),
    (
        "modes: sign of the damping ratio",
        "railctl/analysis/modal/modes.py",
        "np.where(zero, 0.0, -lam.real / safe)",
        "np.where(zero, 0.0, lam.real / safe)",
        ["tests/test_modes.py"],
    ),
    (
        "simulation: track velocity without the speed",
        "railctl/track/profile.py",
        "c = stack.c[:, i0 : i1 + 1] * np.array([1.0, v, v * v])",
        "c = stack.c[:, i0 : i1 + 1] * np.array([1.0, 1.0, v * v])",
        ["tests/test_simulate.py", "tests/test_track_profile.py"],
    ),
    (
        "nonlinear contact takes tension",
        "railctl/analysis/simulation/forces.py",
        "return raw, np.maximum(raw, 0.0), k_loc * on",
        "return raw, raw, k_loc * on",
        ["tests/test_nonlinear.py"],
    ),
    (
        "contact check: 2 sigma instead of 3",
        "railctl/analysis/validity.py",
        "q0[i] - 3.0 * sig[i] < 0.0",
        "q0[i] - 2.0 * sig[i] < 0.0",
        ["tests/test_simulate.py"],
    ),
    (
        "layout: two wheelsets at one position accepted",
        "railctl/models/assembly.py",
        "any(b >= a for a, b in",
        "any(b > a for a, b in",
        ["tests/test_bad_inputs.py"],
    ),
    (
        "boundary: track column added with the wrong sign",
        "railctl/analysis/system.py",
        "Bt[:, col[lab]] += B[:, j]",
        "Bt[:, col[lab]] -= B[:, j]",
        ["tests/test_systems.py"],
    ),
    (
        "speed limit: 10 times too lax",
        "railctl/errors.py",
        "if out > MAX_SPEED:",
        "if out > 10 * MAX_SPEED:",
        ["tests/test_bad_inputs.py"],
    ),
    (
        "Pade source: velocity of a delayed channel without the feedthrough",
        "railctl/analysis/random/blocks.py",
        "U_s[iv, :m] = (Cp @ Bp).item() * rz + d * rv",
        "U_s[iv, :m] = (Cp @ Bp).item() * rz",
        ["tests/test_random.py"],
    ),
    (
        "lateral: conicity term with the wrong factor",
        "railctl/lateral/contact.py",
        "a = 2.0 * f11 * l0 * conicity / r0",
        "a = f11 * l0 * conicity / r0",
        ["tests/test_lateral.py"],
    ),
    (
        "Sperling: exponent 0.3 -> 0.33",
        "railctl/human/sperling.py",
        "return 4.42 * a_w_rms**0.3",
        "return 4.42 * a_w_rms**0.33",
        ["tests/test_comfort_signals.py"],
    ),
    (
        "first-order hold: input scaled by dt twice",
        "railctl/analysis/simulation/lsim.py",
        "aug[:n, n : n + m] = B * dt",
        "aug[:n, n : n + m] = B * dt * dt",
        ["tests/test_simulate.py"],
    ),
]


def run(label, file, old, new, tests) -> str:
    path = ROOT / file
    text = path.read_text()
    if text.count(old) != 1:
        return "STALE"
    try:
        path.write_text(text.replace(old, new))
        env = dict(os.environ, MPLBACKEND="Agg")
        proc = subprocess.run(
            [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests],
            cwd=ROOT,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
        return "killed" if proc.returncode != 0 else "SURVIVED"
    finally:
        path.write_text(text)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default=None, help="run the mutations whose label contains this")
    parser.add_argument("--list", action="store_true", help="list the mutations and exit")
    args = parser.parse_args(argv)
    chosen = [m for m in MUTATIONS if args.only is None or args.only in m[0]]
    if args.list:
        for m in chosen:
            print(f"{m[0]}  ({m[1]}; tests: {', '.join(m[4])})")
        return 0
    results = []
    for m in chosen:
        start = time.perf_counter()
        status = run(*m)
        results.append(status)
        print(f"{status:<9} {time.perf_counter() - start:5.1f} s  {m[0]}  ({m[1]})", flush=True)
    killed = results.count("killed")
    valid = len(results) - results.count("STALE")
    rate = killed / valid if valid else 0.0
    print(
        f"\n{killed} of {valid} mutations killed ({100 * rate:.0f} %, target "
        f"{100 * TARGET:.0f} %); {results.count('STALE')} stale"
    )
    return 0 if rate >= TARGET and "STALE" not in results else 1


if __name__ == "__main__":
    sys.exit(main())
