"""The real-form modal sums (railctl.analysis.frequency.pairs) and the delayed-input kernel.

Reference everywhere: a dense complex solve ``C (i w I - A)^-1 B + D`` per
frequency (numpy's LU), combined with weights built here by hand, so an error
in the numerator algebra (a shifted power, a sign, a lost real mode or direct
term) shows up as an O(1) difference. Tolerance 1e-9 as in test_frf.py: the
test systems have cond(V) ~ 10, so the modal sums carry ~1e-14.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_frf import RTOL, direct, mixed_modes, rel_err

import railctl
from railctl.analysis.frequency.channels import channel_weights, track_channels
from railctl.analysis.frequency.frf import frf
from railctl.analysis.frequency.kernel import delay_weights, ss_frf, ss_frf_delayed
from railctl.analysis.frequency.pairs import numerators, pair_sum, real_modes
from railctl.errors import ParameterError


def delayed_system(seed=5):
    """mixed_modes' dynamics (two pairs, one with zeta = 3e-4, two real modes) with six
    inputs: one that drives no state, derivative orders 0 to 3, repeated and zero delays."""
    A = mixed_modes()[0]
    rng = np.random.default_rng(seed)
    B = rng.standard_normal((6, 6))
    B[:, 3] = 0.0
    C, D = rng.standard_normal((2, 6)), rng.standard_normal((2, 6))
    delays = np.array([0.0, 0.0, 0.2, 0.2, 0.5, 0.0])
    powers = np.array([0, 1, 0, 1, 2, 3])
    return A, B, C, D, delays, powers


def by_hand(A, B, C, D, w, delays, powers):
    weights = np.exp(-1j * np.outer(w, delays)) * (1j * w[:, None]) ** powers
    return np.einsum("woi,wi->wo", direct(A, B, C, D, w), weights)


# series regions (w << and >> every |lambda|), the exact resonances, and between
W = np.sort(np.concatenate([np.geomspace(1e-3, 1e4, 400), np.sqrt([7.0**2 + 0.09, 900.0])]))


@pytest.mark.parametrize("method", ["auto", "modal", "hessenberg"])
def test_delayed_kernel_equals_weighted_sum(method):
    A, B, C, D, delays, powers = delayed_system()
    Y = ss_frf_delayed(A, B, C, D, W, delays, powers, method=method)
    assert Y.shape == (W.size, 2)
    assert rel_err(Y, by_hand(A, B, C, D, W, delays, powers)) < RTOL


def test_delayed_kernel_without_delays_and_complex_systems():
    A, B, C, D, _, powers = delayed_system()
    zero = np.zeros(6)
    assert (
        rel_err(ss_frf_delayed(A, B, C, D, W, zero, powers), by_hand(A, B, C, D, W, zero, powers))
        < RTOL
    )
    # a complex B has no conjugate residue pairs: the complex partial fractions are used
    Bc = B + 0.4j * np.roll(B, 1, axis=0)
    delays = np.array([0.0, 0.1, 0.1, 0.3, 0.0, 0.7])
    ref = by_hand(A, Bc, C, D, W, delays, powers)
    assert rel_err(ss_frf_delayed(A, Bc, C, D, W, delays, powers), ref) < RTOL
    # a static system (no states): the direct terms only
    Y = ss_frf_delayed(np.zeros((0, 0)), np.zeros((0, 6)), np.zeros((2, 0)), D, W, delays, powers)
    assert (
        rel_err(
            Y,
            np.einsum(
                "oi,wi->wo", D, np.exp(-1j * np.outer(W, delays)) * (1j * W[:, None]) ** powers
            ),
        )
        < 1e-14
    )


def test_pair_sum_polynomial_numerators_per_channel():
    # numerators() without powers: every channel alone, as ss_frf gives it
    A, B, C, D, _, _ = delayed_system()
    lam, V = np.linalg.eig(A)
    live = np.flatnonzero(np.any(B != 0, axis=0))
    modes = real_modes(lam, C @ V, np.linalg.solve(V, B[:, live]), B.shape[1], live)
    assert modes is not None and modes.M.size == 2 and modes.ar.size == 2
    w = np.geomspace(1.0, 100.0, 50)  # between the series regions
    H = pair_sum(modes, *numerators(modes, D), w).reshape(2, 6, -1)
    assert rel_err(np.moveaxis(H, -1, 0), direct(A, B, C, D, w)) < RTOL
    # complex eigenvalues out of conjugate order: no real form
    assert real_modes(lam[::-1] * 1j, C @ V, np.linalg.solve(V, B[:, live]), 6, live) is None


def test_delay_weights_are_exact_powers():
    w = np.array([0.5, 3.0, 40.0])
    out = delay_weights(np.array([0.0, 0.0, 0.25]), np.array([0, 2, 1]), w)
    assert np.array_equal(out[0], np.ones(3, dtype=complex))
    assert np.array_equal(out[1], -(w * w) + 0j)  # (i w)^2 = -w^2, no rounding of a complex power
    assert rel_err(out[2], 1j * w * np.exp(-0.25j * w)) < 1e-15


def test_track_channels_match_channel_weights():
    # the per-unit-irregularity weights (Eq. 5-2b,c) in the input order of the vehicles
    veh = railctl.full_vehicle()
    w = np.geomspace(0.5, 200.0, 30)
    d, k = track_channels(veh.wheelset_distances, 30.0, veh.n_wheelsets)
    assert list(k) == [0, 1] * 4 + [2] * 4
    ref = np.exp(-1j * np.outer(w, d)) * (1j * w[:, None]) ** k
    assert rel_err(channel_weights(w, veh.wheelset_distances, 30.0, 4), ref) < 1e-14
    # the vehicle-level path: the fused kernel against python-control's per-frequency route
    f = w / (2 * np.pi)
    for out in ("zc_ddot", "Q3", "chib2"):
        assert (
            rel_err(frf(veh, out, f, speed=30.0), frf(veh, out, f, speed=30.0, method="control"))
            < 1e-8
        )


def test_delayed_kernel_validation():
    A, B, C, D, delays, powers = delayed_system()
    with pytest.raises(ParameterError, match="delays"):
        ss_frf_delayed(A, B, C, D, W, delays[:5], powers)
    with pytest.raises(ParameterError, match="delays"):
        ss_frf_delayed(A, B, C, D, W, np.where(delays > 0, np.nan, 0.0), powers)
    with pytest.raises(ParameterError, match="powers"):
        ss_frf_delayed(A, B, C, D, W, delays, powers - 1)
    with pytest.raises(ParameterError, match="powers"):
        ss_frf_delayed(A, B, C, D, W, delays, powers + 0.5)
    # the plain kernel is unchanged: the delayed one with zero delays and powers
    zero = np.zeros(6, dtype=int)
    H = ss_frf(A, B, C, D, W)
    assert rel_err(ss_frf_delayed(A, B, C, D, W, zero, zero), H.sum(axis=2)) < RTOL


def test_frequency_order_does_not_matter():
    # sorted frequencies split into regions by two searches, any other order by masks:
    # both must give the same response (negative frequencies: the conjugate response).
    # 1e-13: the same arithmetic per frequency, only the blocking differs (rounding)
    A, B, C, D, delays, powers = delayed_system()
    rng = np.random.default_rng(0)
    perm = rng.permutation(W.size)
    ref = ss_frf(A, B, C, D, W)
    assert rel_err(ss_frf(A, B, C, D, W[perm]), ref[perm]) < 1e-13
    assert rel_err(ss_frf(A, B, C, D, -W[::-1]), ref[::-1].conj()) < 1e-13
    Y = ss_frf_delayed(A, B, C, D, W, delays, powers)
    assert rel_err(ss_frf_delayed(A, B, C, D, W[perm], delays, powers), Y[perm]) < 1e-13
