"""Exact-delay covariance on the block structure (railctl.analysis.random.lagged).

References:
- ``_reference_lagged``: the previous implementation (one joint matrix with a
  full system copy per wheelset, one Lyapunov equation on it, one matrix
  exponential of the whole matrix per wheelset pair), copied here as an
  independent oracle. Same mathematics, different algorithm: agreement to
  1e-10 is the required agreement (rounding of two exact algorithms; measured ~1e-12).
- ``method="spectral"``: integration of ``|H|^2 S`` with exact delays, accurate to
  ~1e-5 (trapezoid on a 600-per-decade grid, Filon on the delay terms).
"""

import dataclasses

import control
import numpy as np
import pytest
import scipy.linalg
import threadpoolctl

import railctl
from railctl.analysis.random import lagged
from railctl.analysis.random.blocks import output_system, track_rows
from railctl.analysis.random.covariance import stationary_covariance
from railctl.analysis.system import as_track_system
from railctl.errors import InfiniteVarianceError, UnstableSystemError
from railctl.track import seed_standard

TRK = seed_standard()
KMH = 1 / 3.6


@pytest.fixture(autouse=True)
def _one_blas_thread():
    # the oracle and lagged_variance are called below the public entry points that limit
    # BLAS threads: on a shared 2-core machine threaded BLAS made the oracle 40x slower
    with threadpoolctl.threadpool_limits(1, user_api="blas"):
        yield


def _reference_lagged(ts, track, speed, names, weightings=None):
    """The previous algorithm (test oracle): joint F of the filter and one full copy per
    wheelset, P = lyap(F), var = sum_i L_i P L_i^T + 2 sum_{i>j} L_j expm(F lag) P L_i^T."""
    weightings = dict(weightings or {})
    A_s, B_s, rz, rv, ra, fa = track_rows(track, speed)
    m = A_s.shape[0]
    A, B, C, D, all_names = output_system(ts, weightings, "EN12299")
    rows = [all_names.index(n) for n in names]
    n_w, nx = ts.n_wheelsets, A.shape[0]
    F = np.zeros((m + n_w * nx, m + n_w * nx))
    F[:m, :m] = A_s
    E = np.zeros((F.shape[0], 1))
    E[:m] = B_s
    L = []
    for i in range(n_w):
        U = np.zeros((B.shape[1], m))
        U[[2 * i, 2 * i + 1, 2 * n_w + i]] = rz, rv, ra
        sl = slice(m + i * nx, m + (i + 1) * nx)
        F[sl, sl], F[sl, :m] = A, B @ U
        E[sl, 0] = B[:, 2 * n_w + i] * fa
        Li = np.zeros((len(rows), F.shape[0]))
        Li[:, :m], Li[:, sl] = D[rows] @ U, C[rows]
        L.append(Li)
    P = stationary_covariance(F, E)
    var = sum(np.einsum("ij,jk,ik->i", Li, P, Li) for Li in L)
    taus = ts.wheelset_distances / speed
    for i in range(n_w):
        for j in range(i):
            var = var + 2 * np.einsum(
                "ij,jk,ik->i", L[j], scipy.linalg.expm(F * (taus[i] - taus[j])) @ P, L[i]
            )
    return var


def _rescaled(ts, s):
    """``ts`` in the state coordinates ``x' = x / s`` (exact for powers of two)."""
    return dataclasses.replace(
        ts,
        A=ts.A * s[None, :] / s[:, None],
        B=ts.B / s[:, None],
        C=ts.C * s[None, :],
        B_ext=ts.B_ext / s[:, None],
    )


def _balanced(ts):
    """The same system in exactly balanced coordinates (a power-of-two diagonal similarity:
    every result is mathematically unchanged, no rounding in the transformation)."""
    _, (s, _) = scipy.linalg.matrix_balance(ts.A, permute=False, separate=True)
    return _rescaled(ts, s)


def coupled_cars(cars, k_c=1e6, c_c=2e4, spacing=25.0, end=12.5):
    """``cars`` full vehicles in a row, neighbouring carbody ends (x = -+end) coupled by a
    vertical spring-damper (deflection (zc_k + end chic_k) - (zc_k+1 - end chic_k+1)), built
    by hand with control.ss: track inputs zt1..zt<4N>, outputs car<k>_zc_ddot/_chic_ddot."""
    veh = railctl.full_vehicle()
    A1, B1 = (np.asarray(m) for m in veh.abcd()[:2])
    nd, n, nw, N = veh.n_dofs, A1.shape[0], veh.n_wheelsets, cars * A1.shape[0]
    A, B = scipy.linalg.block_diag(*[A1] * cars), np.zeros((N, 3 * nw * cars))
    for k in range(cars):
        for i in range(nw):
            g = k * nw + i
            B[k * n : (k + 1) * n, 2 * g : 2 * g + 2] = B1[:, 2 * i : 2 * i + 2]
            B[k * n : (k + 1) * n, 2 * nw * cars + g] = B1[:, 2 * nw + i]
    Minv, izc, ich = np.linalg.inv(veh.M), veh.dofs.index("zc"), veh.dofs.index("chic")
    for k in range(cars - 1):
        g = np.zeros(N)
        g[[k * n + izc, k * n + ich, (k + 1) * n + izc, (k + 1) * n + ich]] = 1.0, end, -1.0, end
        qs = np.flatnonzero(g)
        for c in (k, k + 1):
            acc = Minv @ -np.outer(g[c * n : c * n + nd], g[qs])
            A[c * n + nd : (c + 1) * n, qs] += k_c * acc
            A[c * n + nd : (c + 1) * n, qs + nd] += c_c * acc
    rows = [k * n + nd + j for k in range(cars) for j in (izc, ich)]
    tags = [str(g + 1) for g in range(nw * cars)]
    sys = control.ss(
        A,
        B,
        A[rows],
        B[rows],
        inputs=[f"zt{t}{s}" for t in tags for s in ("", "_dot")] + [f"zt{t}_ddot" for t in tags],
        outputs=[f"car{k + 1}_{d}_ddot" for k in range(cars) for d in ("zc", "chic")],
        states=[f"car{k + 1}_{s}" for k in range(cars) for s in veh.states],
    )
    return sys, np.concatenate([veh.wheelset_x - spacing * k for k in range(cars)])


CASES = [
    (railctl.bounce_pitch, ["z_ddot", "chi_ddot", "susp1_defl", "z"]),
    (railctl.full_vehicle, ["zc_ddot", "chic_ddot", "zb1_ddot", "secondary1_defl", "front_ddot"]),
]


@pytest.mark.parametrize("make, outs", CASES, ids=["bounce_pitch", "full_vehicle"])
@pytest.mark.parametrize("kmh", [20, 120, 300])
@pytest.mark.parametrize("weighting", [None, "Wb"])
def test_equals_previous_implementation(make, outs, kmh, weighting):
    # The oracle runs on the exactly balanced system. On the raw one its own rounding is larger
    # than 1e-10 (measured: full_vehicle at 72 km/h, 6e-10 from the block method; its results
    # move by up to 6e-7 under exact power-of-two rescalings of the states, the block
    # method's by 3e-11): that is the oracle's error, not a difference of the methods.
    # Balanced, the two agree to ~1e-12 from 20 km/h up.
    ts = as_track_system(make())
    w = {} if weighting is None else {outs[0]: weighting}
    names = outs + [f"{o}_w" for o in w]
    got = lagged.lagged_variance(ts, TRK, kmh * KMH, names, weightings=w)
    ref = _reference_lagged(_balanced(ts), TRK, kmh * KMH, names, w)
    assert np.max(np.abs(got / ref - 1)) <= 1e-10


@pytest.mark.parametrize("make, outs", CASES, ids=["bounce_pitch", "full_vehicle"])
@pytest.mark.parametrize("kmh", [50, 160, 300])
def test_equals_spectral_integration(make, outs, kmh):
    # spectral is accurate to ~1e-5 in r.m.s. (module docstring): 3e-5
    veh = make()
    got = railctl.rms(veh, TRK, kmh * KMH, outs, method="covariance")
    ref = railctl.rms(veh, TRK, kmh * KMH, outs, method="spectral")
    assert np.max(np.abs(got / ref - 1)) < 3e-5
    got = railctl.rms(veh, TRK, kmh * KMH, outs[0], weighting="Wb", method="covariance")
    ref = railctl.rms(veh, TRK, kmh * KMH, outs[0], weighting="Wb", method="spectral")
    assert abs(got / ref - 1) < 3e-5


def test_invariant_under_exact_rescaling_of_the_states():
    # The block method balances internally: a power-of-two rescaling of the states (exact)
    # changes its result only by rounding (measured 3.6e-12 here; the previous method moved
    # by 1.4e-7 under this same rescaling), so 1e-9 has a wide margin.
    ts = as_track_system(railctl.full_vehicle())
    s = 2.0 ** np.random.default_rng(1).integers(-6, 7, ts.nstates)
    moved = _rescaled(ts, s)
    outs = ["zc_ddot", "chic_ddot", "secondary1_defl"]
    a = lagged.lagged_variance(ts, TRK, 14.0, outs)
    b = lagged.lagged_variance(moved, TRK, 14.0, outs)
    assert np.max(np.abs(a / b - 1)) < 1e-9


def test_equal_lags_share_one_exponential(monkeypatch):
    # full_vehicle wheelsets at x = 10.78, 8.22, -8.22, -10.78: the 6 pairs have 4 distinct
    # lags (2 Lb twice, 2 Lc twice), so 4 exponentials (the old method took 6)
    lags = lagged.distinct_lags(railctl.full_vehicle().wheelset_distances / 50.0)
    assert [len(j) for _, j, _ in lags] == [4, 2, 1, 2, 1]  # lag 0: the 4 own terms
    assert lags[1][0] == pytest.approx(2 * 1.28 / 50.0) and lags[3][0] == pytest.approx(19.0 / 50.0)
    calls = []
    expm = scipy.linalg.expm
    monkeypatch.setattr(scipy.linalg, "expm", lambda M: calls.append(M.shape) or expm(M))
    lagged.lagged_variance(as_track_system(railctl.full_vehicle()), TRK, 50.0, ["zc_ddot"])
    assert len(calls) == 4


def test_coupled_cars_against_previous_and_spectral():
    sys, x = coupled_cars(2)
    outs = ["car1_zc_ddot", "car2_chic_ddot", "car2_zc_ddot"]
    v = 160 * KMH
    ts = as_track_system(sys, wheelset_x=x)
    got = lagged.lagged_variance(ts, TRK, v, outs)
    ref = _reference_lagged(_balanced(ts), TRK, v, outs)
    assert np.max(np.abs(got / ref - 1)) <= 1e-10  # as test_equals_previous_implementation
    spec = railctl.rms(sys, TRK, v, outs, method="spectral", wheelset_x=x) ** 2
    assert np.max(np.abs(got / spec - 1)) < 6e-5  # 3e-5 in r.m.s. (above), doubled in variance
    w = railctl.rms(sys, TRK, v, "car2_zc_ddot", weighting="Wb", wheelset_x=x)
    w_ref = railctl.rms(
        sys, TRK, v, "car2_zc_ddot", weighting="Wb", wheelset_x=x, method="spectral"
    )
    assert abs(w / w_ref - 1) < 3e-5


def test_uncoupled_cars_respond_like_a_lone_vehicle():
    # without a coupler car 2 is the lone vehicle 25 m behind: a stationary response is
    # unchanged by the extra delay, so equal to rounding (1e-10)
    sys, x = coupled_cars(2, k_c=0.0, c_c=0.0)
    got = railctl.rms(
        sys, TRK, 40.0, ["car1_zc_ddot", "car2_zc_ddot", "car2_chic_ddot"], wheelset_x=x
    )
    lone = railctl.rms(railctl.full_vehicle(), TRK, 40.0, ["zc_ddot", "zc_ddot", "chic_ddot"])
    assert np.max(np.abs(got / lone - 1)) < 1e-10


def test_errors_unstable_and_white_noise_feedthrough():
    with pytest.raises(UnstableSystemError):
        railctl.rms(railctl.bounce_pitch(c1=0.0, c2=0.0), TRK, 30.0, "z_ddot")
    with pytest.raises(InfiniteVarianceError, match="Q1"):  # -m_w zt1_ddot in Q1
        lagged.lagged_variance(
            as_track_system(railctl.full_vehicle()), TRK, 30.0, ["zc_ddot", "Q1"]
        )
