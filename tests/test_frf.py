"""Frequency response functions (railctl.analysis.frequency.frf) against the seed's closed forms.

Reference values are the seed chapter's equations (Section 5.3 and 5.1), evaluated
here in plain numpy from the model parameters, and per-frequency direct solves.
Tolerance 1e-9 relative throughout unless a comment says otherwise: the closed
forms and the kernels are both evaluated in double precision, and the kernel's
low-frequency series terms (railctl.analysis.frequency.frf module docstring) keep the
relative error near 1e-13 even at 1e-3 Hz where plain partial fractions or
``C x + D u`` lose up to 1e-9.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import control
import numpy as np
import pytest

import railctl
from railctl.analysis.frequency.channels import channel_weights, combine_wheelsets
from railctl.analysis.frequency.frf import (
    FRF_METHODS,
    default_output,
    find_peaks,
    frd,
    frf,
    frf_matrix,
    frf_peaks,
    frf_unit,
)
from railctl.analysis.frequency.kernel import (
    MODAL_COND_LIMIT,
    modal_condition,
    select_method,
    ss_frf,
    ss_frf_weighted,
)
from railctl.errors import ParameterError

RTOL = 1e-9
ROOT = Path(__file__).resolve().parents[1]
SEED_2DOF = dict(
    mc=38200.0, mb=6000.0, k1=11.2e6, c1=240e3, k2=2.16e6, c2=160e3
)  # Section 5.3 example
OTHER_2DOF = dict(
    mc=30000.0, mb=3500.0, k1=4.0e6, c1=30e3, k2=0.9e6, c2=25e3
)  # lightly damped variant


def rel_err(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return np.max(np.abs(a - b) / np.abs(b))


def direct(A, B, C, D, omega):
    """Per-frequency dense solve, the textbook evaluation of Eq. 5-42a."""
    n = A.shape[0]
    return np.array([C @ np.linalg.solve(1j * w * np.eye(n) - A, B) + D for w in omega])


def freqs_hz(*resonances):
    """1e-3 Hz to 1e3 Hz, log-spaced, plus the given resonance frequencies."""
    return np.sort(np.concatenate([np.geomspace(1e-3, 1e3, 121), np.asarray(resonances, float)]))


def random_stable(n, n_in, n_out, seed):
    """A well-conditioned random stable system: complex pairs -a +/- i b in a random basis."""
    rng = np.random.default_rng(seed)
    blocks = []
    for _ in range(n // 2):
        a, b = rng.uniform(0.1, 2.0), rng.uniform(0.5, 50.0)
        blocks.append(np.array([[-a, b], [-b, -a]]))
    T = np.eye(n) + 0.3 * rng.standard_normal((n, n))
    A = (
        T
        @ np.block(
            [
                [blocks[i] if i == j else np.zeros((2, 2)) for j in range(n // 2)]
                for i in range(n // 2)
            ]
        )
        @ np.linalg.inv(T)
    )
    B, C = rng.standard_normal((n, n_in)), rng.standard_normal((n_out, n))
    return A, B, C, rng.standard_normal((n_out, n_in))


# --------------------------------------------------------------------------- kernel
@pytest.mark.parametrize("method", ["auto", "modal", "hessenberg"])
def test_kernel_matches_direct_solve(method):
    # Reference: per-frequency numpy.linalg.solve; both backward stable for this
    # well-conditioned system (cond(V) ~ 10), so 1e-9 relative holds per entry.
    A, B, C, D = random_stable(12, 3, 4, seed=1)
    w = np.concatenate([[0.0], np.geomspace(1e-3, 1e4, 150)])
    H = ss_frf(A, B, C, D, w, method=method)
    assert H.shape == (w.size, 4, 3)
    assert rel_err(H, direct(A, B, C, D, w)) < RTOL


@pytest.mark.parametrize("method", ["auto", "modal", "hessenberg"])
def test_kernel_on_vehicle_preserves_order_and_zero(method):
    A, B, C, D = railctl.full_vehicle(k_contact=1.5e9).abcd()
    w = np.array([30.0, 0.0, 3.0, 300.0, 1.0])  # unsorted, with 0
    H = ss_frf(A, B, C, D, w, method=method)
    ref = direct(A, B, C, D, w)
    # normwise per output (its largest entry over all inputs and frequencies): the
    # outputs span 1e-8 m to 1e8 N, the velocities at 0 Hz are exact zeros, and
    # the contact damper forces (c_contact = 0) vanish identically
    scale = np.abs(ref).max(axis=(0, 2), keepdims=True)
    assert np.max(np.abs(H - ref) / np.where(scale > 0, scale, 1.0)) < RTOL


@pytest.mark.parametrize(
    "A",
    [
        np.array([[-1.0, 1.0], [0.0, -1.0]]),  # Jordan block: defective, cond(V) ~ 1e16
        np.array([[-1.0, 1.0], [1e-14, -1.0]]),  # nearly defective pair: cond(V) ~ 1e7
        np.kron(np.eye(2), [[-0.1, 5.0], [-5.0, -0.1]])
        + np.kron([[0, 1], [0, 0]], np.eye(2)),  # double pair
    ],
    ids=["jordan", "nearly_defective", "repeated_pair"],
)
def test_fallback_for_defective_A(A):
    n = A.shape[0]
    B, C, D = np.linspace(0.3, 1.0, n)[:, None], np.arange(1.0, n + 1)[None, :], np.zeros((1, 1))
    w = np.geomspace(1e-2, 1e3, 200)
    assert modal_condition(A) > MODAL_COND_LIMIT
    assert select_method(A) == "hessenberg"
    ref = direct(A, B, C, D, w)
    for method in ("auto", "hessenberg"):
        assert rel_err(ss_frf(A, B, C, D, w, method=method), ref) < RTOL
    # the forced modal kernel is what the fallback avoids: visibly wrong here
    assert rel_err(ss_frf(A, B, C, D, w, method="modal"), ref) > 1e-11


def mixed_modes(seed=3):
    """Real-form test system: two complex pairs (one with zeta = 3e-4) and two real
    modes in a random basis, an input column that drives no state, nonzero D."""
    rng = np.random.default_rng(seed)
    J = np.zeros((6, 6))
    J[0:2, 0:2] = [[-0.3, 7.0], [-7.0, -0.3]]
    J[2:4, 2:4] = [[-0.01, 30.0], [-30.0, -0.01]]
    J[4, 4], J[5, 5] = -2.0, -50.0
    T = np.eye(6) + 0.3 * rng.standard_normal((6, 6))
    A = T @ J @ np.linalg.inv(T)
    B = rng.standard_normal((6, 3))
    B[:, 1] = 0.0
    return A, B, rng.standard_normal((2, 6)), rng.standard_normal((2, 3))


def test_real_pair_kernel_mixed_modes():
    # Reference: per-frequency dense solve. The modal kernel sums the conjugate
    # pairs in real arithmetic (and the real modes separately); it must hold the
    # same 1e-9 as the complex partial fractions, at the exact resonances too.
    A, B, C, D = mixed_modes()
    w = np.sort(np.concatenate([np.geomspace(1e-2, 1e3, 300), np.sqrt([7.0**2 + 0.09, 900.0])]))
    ref = direct(A, B, C, D, w)
    for method in ("auto", "modal"):
        assert rel_err(ss_frf(A, B, C, D, w, method=method), ref) < RTOL
    weights = np.exp(-1j * np.outer(w, [0.0, 0.2, 0.5])) * (1 + 1j * w[:, None])
    Y = ss_frf_weighted(A, B, C, D, w, weights)
    assert rel_err(Y, np.einsum("woi,wi->wo", ref, weights)) < RTOL
    # a complex A has no conjugate pairs: the complex partial fractions are used
    Ac = A + 0.5j * np.eye(6)
    assert rel_err(ss_frf(Ac, B, C, D, w), direct(Ac, B, C, D, w)) < RTOL
    # a real A with a complex B or C: the residues of a pair are not conjugate either
    Bc, Cc = B + 0.3j * np.roll(B, 1, axis=0), C - 0.2j * C[::-1]
    assert rel_err(ss_frf(A, Bc, C, D, w), direct(A, Bc, C, D, w)) < RTOL
    assert rel_err(ss_frf(A, B, Cc, D, w), direct(A, B, Cc, D, w)) < RTOL
    assert rel_err(ss_frf([[-1.0]], [[1j]], [[1.0]], [[0.0]], [1.0]), [[[0.5 + 0.5j]]]) < RTOL


def test_presets_are_well_conditioned_for_modal():
    for veh in (
        railctl.one_dof(),
        railctl.two_dof(),
        railctl.bounce_pitch(),
        railctl.full_vehicle(),
        railctl.full_vehicle(k_contact=1.5e9),
    ):
        assert modal_condition(veh.abcd()[0]) < 100
        assert select_method(veh.abcd()[0]) == "modal"


@pytest.mark.parametrize("method", ["auto", "modal", "hessenberg"])
def test_weighted_kernel_equals_weighted_sum(method):
    A, B, C, D = random_stable(10, 4, 3, seed=2)
    w = np.geomspace(1e-2, 1e3, 80)
    weights = np.exp(1j * np.outer(w, [0.0, 0.1, 0.2, 0.3])) * (1 + 1j * w[:, None])
    Y = ss_frf_weighted(A, B, C, D, w, weights, method=method)
    ref = np.einsum("woi,wi->wo", direct(A, B, C, D, w), weights)
    assert Y.shape == (w.size, 3)
    assert rel_err(Y, ref) < RTOL


def test_kernel_static_system_and_validation():
    D = np.array([[2.0, -1.0]])
    H = ss_frf(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)), D, [1.0, 2.0])
    assert np.array_equal(H, np.broadcast_to(D, (2, 1, 2)))
    A, B, C, D = random_stable(4, 1, 1, seed=3)
    with pytest.raises(ParameterError, match="method"):
        ss_frf(A, B, C, D, [1.0], method="fastest")
    with pytest.raises(ParameterError, match="'B'"):
        ss_frf(A, B[:2], C, D, [1.0])
    with pytest.raises(ParameterError, match="'omega'"):
        ss_frf(A, B, C, D, [1.0, np.nan])
    with pytest.raises(ParameterError, match="'weights'"):
        ss_frf_weighted(A, B, C, D, [1.0, 2.0], np.ones((3, 1)))


# --------------------------------------------------------------------------- one DOF
def h_z_1dof(m, c, k, w):
    """Eq. 5-47a: H^z_zw = (c i w + k) / (-m w^2 + c i w + k)."""
    return (c * 1j * w + k) / (-m * w**2 + c * 1j * w + k)


def h_z_beta(beta, zeta):
    """Eq. 5-48a: H^z_zw(beta, zeta) = (1 + 2 i zeta beta) / ((1 - beta^2) + 2 i zeta beta)."""
    return (1 + 2j * zeta * beta) / ((1 - beta**2) + 2j * zeta * beta)


@pytest.mark.parametrize("zeta", [0.02, 0.1, 0.279, 0.7, 1.5])
@pytest.mark.parametrize("m,k", [(38200.0, 2160e3), (500.0, 2e7)])
def test_one_dof_closed_form(zeta, m, k):
    w0 = np.sqrt(k / m)  # Eq. 5-26a
    c = 2 * zeta * np.sqrt(k * m)  # Eq. 5-26b
    f = freqs_hz(w0 / (2 * np.pi))
    w = 2 * np.pi * f
    H = frf(railctl.one_dof(m=m, c=c, k=k), ["z", "z_dot", "z_ddot"], f)
    Hz = h_z_1dof(m, c, k, w)
    assert rel_err(H[:, 0], Hz) < RTOL
    assert rel_err(H[:, 1], 1j * w * Hz) < RTOL
    # Eq. 5-47b as printed has H^zddot on both sides (a typo); the acceleration
    # FRF is -w^2 H^z (Eq. 5-42b writes w^2: same magnitude, sign of i w squared).
    assert rel_err(H[:, 2], -(w**2) * Hz) < RTOL
    # Eq. 5-48a,b: normalised by -w0^2 the FRFs depend on beta and zeta only
    beta = w / w0
    assert rel_err(H[:, 0], h_z_beta(beta, zeta)) < RTOL
    assert rel_err(H[:, 2] / (-(w0**2)), beta**2 * h_z_beta(beta, zeta)) < RTOL


@pytest.mark.parametrize("zeta", [0.05, 0.3, 1.0])
def test_one_dof_normalised_depends_only_on_beta_zeta(zeta):
    beta = np.geomspace(0.01, 100.0, 60)
    curves = []
    for m, k in ((38200.0, 2160e3), (1200.0, 9e5), (7.0, 3e3)):
        w0 = np.sqrt(k / m)
        veh = railctl.one_dof(m=m, c=2 * zeta * np.sqrt(k * m), k=k)
        curves.append(frf(veh, ["z", "z_ddot"], omega=beta * w0) / np.array([1.0, -(w0**2)]))
    # Eq. 5-48: three different (m, k) with the same zeta give the same curves
    assert rel_err(curves[1], curves[0]) < RTOL
    assert rel_err(curves[2], curves[0]) < RTOL


def test_one_dof_contact_force():
    m, c, k, mw = 38200.0, 160e3, 2160e3, 1500.0
    f = freqs_hz(1.197)
    w = 2 * np.pi * f
    H = frf(railctl.one_dof(m=m, c=c, k=k, mw=mw), "Q", f)
    # Eq. 5-7b: Q_d = -m z'' - m_w z_w'' -> per unit irregularity w^2 (m H^z + m_w)
    assert rel_err(H, w**2 * (m * h_z_1dof(m, c, k, w) + mw)) < RTOL


# --------------------------------------------------------------------------- two DOF
def h_2dof(mc, mb, k1, c1, k2, c2, w):
    """Eq. 5-57 (H^zc) and Cramer's rule on Eq. 5-54 for H^zb."""
    s = 1j * w
    num = c1 * c2 * s**2 + (c1 * k2 + c2 * k1) * s + k1 * k2
    den = (
        mc * mb * w**4
        + (mc * c1 + mc * c2 + mb * c2) * s**3
        + (mc * k1 + mc * k2 + mb * k2 + c1 * c2) * s**2
        + (c1 * k2 + c2 * k1) * s
        + k1 * k2
    )
    det = (-mc * w**2 + c2 * s + k2) * (-mb * w**2 + (c1 + c2) * s + k1 + k2) - (c2 * s + k2) ** 2
    return num / den, (-mc * w**2 + c2 * s + k2) * (c1 * s + k1) / det


@pytest.mark.parametrize("params", [SEED_2DOF, OTHER_2DOF], ids=["seed", "other"])
@pytest.mark.parametrize("method", FRF_METHODS)
def test_two_dof_closed_form(params, method):
    modes = railctl.modes(railctl.two_dof(**params)).natural_frequency_hz
    f = freqs_hz(*modes)
    w = 2 * np.pi * f
    Hzc, Hzb = h_2dof(**params, w=w)
    H = frf(railctl.two_dof(**params), ["zc", "zc_ddot", "zb"], f, method=method)
    tol = RTOL if method != "control" else 1e-8  # control's C x + D u: ~2e-9 at 1e-3 Hz
    assert rel_err(H[:, 0], Hzc) < tol
    # Eq. 5-58 writes w^2 H^zc; with the sign of (i w)^2 the acceleration is -w^2 H^zc
    assert rel_err(H[:, 1], -(w**2) * Hzc) < tol
    assert rel_err(H[:, 2], Hzb) < tol


def test_two_dof_contact_force():
    params, mw = SEED_2DOF, 1800.0
    f = freqs_hz(1.104, 7.45)
    w = 2 * np.pi * f
    Hzc, Hzb = h_2dof(**params, w=w)
    H = frf(railctl.two_dof(**params, mw=mw), "Q", f)
    # Eq. 5-11: Q_dyn = -m_c zc'' - m_b zb'' - m_w z_t'' v^2 (z_t'' v^2 = z_w'')
    assert rel_err(H, w**2 * (params["mc"] * Hzc + params["mb"] * Hzb + mw)) < RTOL


# --------------------------------------------------------------------------- bounce and pitch
BP = dict(
    m=3200.0,
    J=2100.0,
    k1=2.6e6,
    c1=12e3,
    k2=1.9e6,
    c2=20e3,
    L1=1.1,
    L2=1.45,
    mw1=1300.0,
    mw2=1600.0,
)


def bounce_pitch_by_hand(p, w, v):
    """Solve (-w^2 M + i w C + K) x = F (Eq. 5-41) with M, C, K, F of Eq. 5-17a-d.

    z_w1 = 1 (unit irregularity at the leading wheelset at L1), z_w2 = exp(-i w (L1+L2)/v),
    z_w_dot = i w z_w. Returns z, chi, Q1, Q2 (dynamic parts of Eq. 5-16c,d).
    """
    m, J, k1, c1, k2, c2, L1, L2 = (p[x] for x in ("m", "J", "k1", "c1", "k2", "c2", "L1", "L2"))
    M = np.diag([m, J])
    C = np.array([[c1 + c2, -c1 * L1 + c2 * L2], [-c1 * L1 + c2 * L2, c1 * L1**2 + c2 * L2**2]])
    K = np.array([[k1 + k2, -k1 * L1 + k2 * L2], [-k1 * L1 + k2 * L2, k1 * L1**2 + k2 * L2**2]])
    out = []
    for wi in w:
        s = 1j * wi
        zw1, zw2 = 1.0, np.exp(-s * (L1 + L2) / v)
        F = np.array(
            [
                c1 * s * zw1 + c2 * s * zw2 + k1 * zw1 + k2 * zw2,
                -c1 * s * zw1 * L1 + c2 * s * zw2 * L2 - k1 * zw1 * L1 + k2 * zw2 * L2,
            ]
        )
        z, chi = np.linalg.solve(-(wi**2) * M + s * C + K, F)
        d1, d2 = z - chi * L1 - zw1, z + chi * L2 - zw2  # Eq. 5-14a,b
        Q1 = -p["mw1"] * s**2 * zw1 + (c1 * s + k1) * d1  # Eq. 5-16c, dynamic part
        Q2 = -p["mw2"] * s**2 * zw2 + (c2 * s + k2) * d2  # Eq. 5-16d
        out.append([z, chi, s**2 * z, s**2 * chi, Q1, Q2])
    return np.array(out)


@pytest.mark.parametrize("speed", [20.0, 69.4])
@pytest.mark.parametrize("method", ["fast", "hessenberg"])
def test_bounce_pitch_asymmetric(speed, method):
    f = np.geomspace(1e-2, 100.0, 70)  # 2x2 dense solve per frequency in the oracle
    ref = bounce_pitch_by_hand(BP, 2 * np.pi * f, speed)
    H = frf(
        railctl.bounce_pitch(**BP),
        ["z", "chi", "z_ddot", "chi_ddot", "Q1", "Q2"],
        f,
        speed=speed,
        method=method,
    )
    # the oracle's own dense solve and Q's k (z - z_w) cancel at low frequency: ~1e-11
    assert rel_err(H, ref) < RTOL


def test_bounce_pitch_delay_matters():
    f = [0.5, 2.0, 5.0]
    veh = railctl.bounce_pitch(**BP)
    slow, fast_ = frf(veh, "z", f, speed=10.0), frf(veh, "z", f, speed=80.0)
    assert np.all(np.abs(slow - fast_) > 1e-3)


# --------------------------------------------------------------------------- API
def test_frequency_arguments():
    veh = railctl.two_dof()
    assert (
        rel_err(frf(veh, "zc", [1.0, 2.0]), frf(veh, "zc", omega=2 * np.pi * np.array([1.0, 2.0])))
        < 1e-15
    )
    for kwargs in ({}, {"f": [1.0], "omega": [1.0]}):
        with pytest.raises(ParameterError, match="exactly one"):
            frf(veh, "zc", **kwargs)
    for bad in ([], [-1.0], [np.nan], [np.inf], [[1.0, 2.0]], "abc"):
        with pytest.raises(ParameterError):
            frf(veh, "zc", bad)
    # 0 Hz is allowed: the static response, H^z(0) = 1 and every acceleration 0 (Eq. 5-47)
    H0 = frf(veh, ["zc", "zb", "zc_ddot", "Q"], [0.0])[0]
    assert np.allclose(H0, [1.0, 1.0, 0.0, 0.0], atol=1e-12, rtol=0)


def test_speed_rules():
    one, many = railctl.two_dof(), railctl.full_vehicle()
    with pytest.raises(ParameterError, match="speed"):
        frf(many, "zc_ddot", [1.0])
    for bad in (0.0, -5.0, np.nan, np.inf):
        with pytest.raises(ParameterError, match="speed"):
            frf(many, "zc_ddot", [1.0], speed=bad)
        with pytest.raises(ParameterError, match="speed"):
            frf(one, "zc_ddot", [1.0], speed=bad)  # validated even if unused
    assert np.array_equal(frf(one, "zc", [1.0, 3.0]), frf(one, "zc", [1.0, 3.0], speed=30.0))


def test_outputs_shapes_and_names():
    veh = railctl.two_dof()
    assert frf(veh, "zc", [1.0, 2.0, 3.0]).shape == (3,)
    assert frf(veh, ["zc", "Q", "zc"], [1.0, 2.0, 3.0]).shape == (3, 3)
    with pytest.raises(ParameterError, match="zc_ddot"):  # the message lists the valid names
        frf(veh, "carbody", [1.0])
    with pytest.raises(ParameterError):
        frf(veh, [], [1.0])
    assert default_output(veh) == "zc_ddot"
    assert default_output(railctl.bounce_pitch()) == "z_ddot"
    assert frf_unit(veh, "zc_ddot") == "(m/s^2)/m" and frf_unit(veh, "Q") == "N/m"


@pytest.mark.parametrize("method", ["modal", "hessenberg", "control"])
def test_methods_agree_full_vehicle(method):
    veh = railctl.full_vehicle()
    f = np.geomspace(0.1, 30.0, 120)
    outs = ["zc_ddot", "chic_ddot", "zb1", "Q1", "secondary1_force"]
    ref = frf(veh, outs, f, speed=55.0)
    H = frf(veh, outs, f, speed=55.0, method=method)
    # normwise per output: the geometric-filter minima of the carbody outputs sit
    # 1e-5 below the peak, where relative errors of any double evaluation grow
    assert np.max(np.abs(H - ref) / np.abs(ref).max(axis=0)) < RTOL


def test_control_method_keeps_frequency_order():
    veh = railctl.bounce_pitch(**BP)
    f = np.array([3.0, 0.2, 12.0, 0.2, 1.0])  # unsorted, with a repeat
    H = frf(veh, ["z_ddot", "Q2"], f, speed=30.0, method="control")
    assert rel_err(H, frf(veh, ["z_ddot", "Q2"], f, speed=30.0)) < RTOL


def test_combine_wheelsets_matches_frf():
    veh = railctl.full_vehicle()
    f = np.geomspace(0.1, 30.0, 50)
    w = 2 * np.pi * f
    raw = frf_matrix(veh, f)
    combined = combine_wheelsets(raw, w, veh.wheelset_distances, 40.0, veh.n_wheelsets)
    rows = [veh.output_row(n) for n in ("zc", "Q2", "primary3_defl")]
    ref = frf(veh, ["zc", "Q2", "primary3_defl"], f, speed=40.0)
    assert np.max(np.abs(combined[:, rows] - ref) / np.abs(ref).max(axis=0)) < RTOL
    weights = channel_weights(w, veh.wheelset_distances, 40.0, veh.n_wheelsets)
    assert weights.shape == (f.size, len(veh.inputs))
    assert np.allclose(np.abs(weights[:, :8:2]), 1.0)
    with pytest.raises(ParameterError, match="speed"):
        combine_wheelsets(raw, w, veh.wheelset_distances, None, veh.n_wheelsets)
    with pytest.raises(ParameterError, match="H_raw"):
        combine_wheelsets(raw[:, :, :6], w, veh.wheelset_distances, 40.0, veh.n_wheelsets)


def test_frf_matrix_matches_control():
    veh = railctl.two_dof(mw=900.0)
    f = np.geomspace(0.05, 200.0, 60)
    H = frf_matrix(veh, f)
    ref = control.frequency_response(veh.ss(), 2 * np.pi * f).complex.transpose(2, 0, 1)
    assert H.shape == (f.size, len(veh.outputs), len(veh.inputs))
    nz = np.abs(ref) > 0
    assert rel_err(H[nz], ref[nz]) < RTOL
    assert np.all(H[~nz] == 0)
    assert rel_err(frf_matrix(veh, f, method="control")[nz], ref[nz]) < 1e-14


def test_frd_object_bode_and_pandas():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    veh = railctl.two_dof()
    f = np.array([10.0, 0.5, 2.0, 1.0])  # sorted by frd
    data = frd(veh, ["zc_ddot", "zb"], f)
    assert isinstance(data, control.FrequencyResponseData)
    assert data.input_labels == ["zt"] and data.output_labels == ["zc_ddot", "zb"]
    assert np.allclose(data.omega, 2 * np.pi * np.sort(f))
    assert rel_err(data.complex[0, 0], frf(veh, "zc_ddot", np.sort(f))) < 1e-15
    control.bode_plot(data, Hz=True)
    plt.close("all")
    pd = pytest.importorskip("pandas")
    df = data.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == f.size and "omega" in df.columns
    assert frd(veh, f=[1.0]).noutputs == len(veh.outputs)


def test_peaks_one_dof():
    m, c, k = 38200.0, 160e3, 2160e3
    f = np.geomspace(0.1, 10.0, 200)
    peaks = frf_peaks(railctl.one_dof(m=m, c=c, k=k), "z", f)
    # reference: maximum of |Eq. 5-50a| on a grid 1e-6 fine in log f around w0
    fine = np.geomspace(0.9, 1.4, 200001)
    ref = fine[np.argmax(np.abs(h_z_1dof(m, c, k, 2 * np.pi * fine)))]
    assert len(peaks) == 1
    assert abs(peaks[0]["f_hz"] / ref - 1) < 1e-4  # zoom resolution ~ 1/500 grid step
    assert find_peaks([1, 2, 3], [1.0, 0.5, 0.2]).size == 0


# --------------------------------------------------------------------------- examples
@pytest.mark.parametrize(
    "name,png",
    [
        ("fig5_7_transmissibility", "fig5_7_transmissibility.png"),
        ("fig5_8_primary_suspension", "fig5_8_primary_suspension.png"),
    ],
)
def test_examples_write_png(tmp_path, name, png):
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    paths = module.main(tmp_path)
    assert (tmp_path / png).is_file() and (tmp_path / png).stat().st_size > 10_000
    assert [Path(p).name for p in paths] == [png]


def test_fig5_8_shape():
    # Fig. 5-8: the 1-DOF peak near f0 = 1.2 Hz, the 2-DOF peaks near its modes
    # (1.10 Hz; the heavily damped bogie mode at 7.45 Hz, zeta 0.72, shows as a
    # flat maximum near 11 Hz), and far less acceleration at high frequency
    f = np.geomspace(0.1, 100.0, 400)
    one = frf(railctl.one_dof(m=38200.0, c=160e3, k=2160e3), "z_ddot", f)
    two = frf(railctl.two_dof(), "zc_ddot", f)
    p1, p2 = frf_peaks(railctl.one_dof(), "z_ddot", f), frf_peaks(railctl.two_dof(), "zc_ddot", f)
    assert 1.1 < p1[0]["f_hz"] < 1.4 and 1.1 < p2[0]["f_hz"] < 1.25 and 7.0 < p2[1]["f_hz"] < 12.0
    assert abs(two[-1]) < abs(one[-1]) / 10
