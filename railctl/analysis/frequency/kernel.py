"""Vectorised frequency-response kernel: ``C (i w I - A)^-1 B + D`` at many frequencies.

Kernel methods (:func:`ss_frf`)
-------------------------------
``"modal"``
    ``A = V L V^-1`` once (after an exact power-of-two balancing), then the
    residues ``(C V)_k (V^-1 B)_k`` and a single matrix product over all
    frequencies. Plain partial fractions lose relative accuracy far below the
    lowest and far above the highest natural frequency (the terms cancel), so
    there the first :data:`MOMENT_TERMS` terms of the Taylor series at 0
    (``D - C A^-1 B``, ``-C A^-2 B``, ...) or of the Laurent series at
    infinity (``D``, ``C B``, ``C A B``, ...) are evaluated directly and only the
    remainder comes from the modes. For a real A the conjugate pairs are
    summed in real arithmetic (:mod:`railctl.analysis.frequency.pairs`): half
    the modes, real products, no complex division; delayed derivative inputs
    (:func:`ss_frf_delayed`) share one numerator per mode and delay.
``"hessenberg"``
    ``A = Q H Q^*`` once (:func:`scipy.linalg.hessenberg`), then the shifted
    Hessenberg systems ``(i w I - H) X = Q^* B`` are solved for all frequencies
    at once by a vectorised Gaussian elimination with partial pivoting
    (O(n^2) per frequency, backward stable). Robust for defective or nearly
    defective A.
``"auto"``
    ``"modal"`` when the eigenvector matrix of the balanced A has a 2-norm
    condition number ``cond(V) <= MODAL_COND_LIMIT`` (1e6), else
    ``"hessenberg"`` (:func:`select_method`).

Accuracy argument for the limit: the computed eigen-decomposition is exact for
a perturbed ``A + E`` with ``|E| ~ eps |A|``; eigenvalues and the projected
inputs ``V^-1 B`` then carry relative errors of order ``eps cond(V)``
(Bauer-Fike), and so does the modal sum. With ``cond(V) <= 1e6`` that is
``<= 2.2e-10``, below the 1e-9 to which the tests hold ``"modal"`` against a
per-frequency direct solve; the railway presets have ``cond(V)`` of 1 to 10
after balancing. A Jordan block gives ``cond(V) ~ 1e16`` and falls back.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from railctl.analysis.frequency.pairs import numerators, pair_sum, real_modes
from railctl.config import public_entry
from railctl.errors import ParameterError, check_choice

__all__ = [
    "ss_frf",
    "ss_frf_weighted",
    "ss_frf_delayed",
    "delay_weights",
    "select_method",
    "modal_condition",
    "MODAL_COND_LIMIT",
    "MOMENT_TERMS",
    "KERNEL_METHODS",
]

MODAL_COND_LIMIT = 1e6
"""Largest ``cond(V)`` (balanced A) for which ``method="auto"`` uses the modal kernel."""

MOMENT_TERMS = 3
"""Series terms evaluated directly below ``0.5 min|lambda|`` and above ``2 max|lambda|``."""

KERNEL_METHODS = ("auto", "modal", "hessenberg")
"""Methods of :func:`ss_frf`."""

_SERIES_RATIO = 0.5  # |s| / |lambda| bound where the series are used (remainder ~ 0.5^3)
_CHUNK_BYTES = 32 * 2**20  # working memory of one Hessenberg batch
_BLAS_BLOCK = 65536  # OpenBLAS runs a complex GEMM single-threaded up to m*n*k = 65536


# --------------------------------------------------------------------------- kernel
def _system_arrays(A, B, C, D):
    A, B, C, D = (np.asarray(x) for x in (A, B, C, D))
    A = A.reshape(0, 0) if A.size == 0 else A
    n = A.shape[0]
    if A.ndim != 2 or A.shape != (n, n):
        raise ParameterError("A", A.shape, "must be a square matrix")
    if B.ndim != 2 or B.shape[0] != n:
        raise ParameterError("B", B.shape, f"must have {n} rows (the states of A)")
    if C.ndim != 2 or C.shape[1] != n:
        raise ParameterError("C", C.shape, f"must have {n} columns (the states of A)")
    if D.shape != (C.shape[0], B.shape[1]):
        raise ParameterError("D", D.shape, f"must have shape {(C.shape[0], B.shape[1])}")
    for name, x in zip("ABCD", (A, B, C, D)):
        if not np.isfinite(x).all():
            raise ParameterError(name, "non-finite entries", "must contain finite numbers only")
    return A, B, C, D


_DGEEV, _ZGESDD = scipy.linalg.lapack.dgeev, scipy.linalg.lapack.zgesdd
_GEBAL = {
    np.dtype(float): scipy.linalg.lapack.dgebal,
    np.dtype(complex): scipy.linalg.lapack.zgebal,
}


def _balance(A, B, C):
    """Exact diagonal similarity ``T^-1 A T`` (powers of two) and the matching B, C.

    LAPACK's ``gebal`` without permutations, called directly (what
    :func:`scipy.linalg.matrix_balance` with ``permute=False`` calls, less its
    wrapper: a tenth of the time on a small system)."""
    gebal = _GEBAL.get(A.dtype)
    if gebal is None:
        Ab, (scale, _) = scipy.linalg.matrix_balance(A, permute=False, separate=True)
    else:
        Ab, _, _, scale, info = gebal(A, permute=0, scale=1)
        if info != 0:  # pragma: no cover (gebal fails only on invalid arguments)
            raise ParameterError("A", A.shape, "could not be balanced (LAPACK gebal)")
    return Ab, B / scale[:, None], C * scale[None, :]


def _eig(Ab):
    """Eigenvalues, eigenvectors and ``cond(V)`` (2-norm) of the balanced matrix.

    A real matrix goes to LAPACK's ``dgeev`` and ``zgesdd`` directly (numpy's
    wrappers cost more than the routines on a small system); the eigenvectors
    of a conjugate pair are ``vr[:, j] +/- i vr[:, j+1]``, as numpy builds them."""
    lam = V = None
    if Ab.dtype == np.float64 and Ab.size:
        wr, wi, _, vr, info = _DGEEV(Ab, compute_vl=0)
        if info == 0:
            lam, V = wr + 1j * wi, vr.astype(complex)
            up = np.flatnonzero(wi > 0)
            V[:, up] += 1j * vr[:, up + 1]
            V[:, up + 1] = V[:, up].conj()
    if lam is None:
        lam, V = np.linalg.eig(Ab)
    if not np.isfinite(V).all():
        return lam, V, np.inf
    sv, info = _ZGESDD(V, compute_uv=0)[1::2]
    with np.errstate(all="ignore"):
        kappa = float(sv[0] / sv[-1]) if info == 0 else float(np.linalg.cond(V))
    return lam, V, (kappa if np.isfinite(kappa) else np.inf)


def modal_condition(A) -> float:
    """2-norm condition number of the eigenvector matrix of the balanced ``A``.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix. [1/s]

    Returns
    -------
    float
        ``cond(V)`` (``inf`` for a numerically defective ``A``).
    """
    A = np.asarray(A)
    if A.size == 0:
        return 1.0
    return _eig(_balance(A, np.zeros((A.shape[0], 0)), np.zeros((0, A.shape[0])))[0])[2]


def select_method(A) -> str:
    """The kernel ``method="auto"`` uses for ``A``: ``"modal"`` or ``"hessenberg"``.

    ``"modal"`` when :func:`modal_condition` ``<= MODAL_COND_LIMIT``.
    """
    return "modal" if modal_condition(A) <= MODAL_COND_LIMIT else "hessenberg"


def _series(Ab, Bb, Cb, D, p, at_zero):
    """Directly evaluated series coefficients, shape (q, n_out, n_in).

    At 0 (Taylor): ``M_0 = D - C A^-1 B``, ``M_j = -C A^-(j+1) B``, ``H = sum_j M_j s^j + ...``.
    Each solve gets one step of iterative refinement with the residual and the
    products in long double: an output that vanishes at 0 (accelerations,
    deflections, forces) then has ``M_0`` zero to working precision instead of
    ``eps`` times its stiffness terms, and ``M_j`` keep their accuracy when A is
    badly scaled (stiff contact springs). At infinity (Laurent): ``D, C B, C A B,
    ...``, ``H = D + sum_j C A^j B s^-(j+1) + ...``.
    """
    if not at_zero:
        X, out = Bb.astype(complex), [np.asarray(D, dtype=complex)]
        for _ in range(p):
            out.append(Cb @ X)
            X = Ab @ X
        return np.array(out)
    ld, live = np.clongdouble, np.flatnonzero(np.any(Bb != 0, axis=0))
    A_ld, C_ld, X_ld = Ab.astype(ld), Cb.astype(ld), Bb[:, live].astype(ld)
    out = np.zeros((p,) + D.shape, dtype=complex)
    out[0] = D
    for j in range(p):  # numpy's gesv: scipy's lu_solve is slow with a complex rhs
        X = np.linalg.solve(Ab, X_ld.astype(complex))
        residual = X_ld - A_ld @ X.astype(ld)
        X_ld = X.astype(ld) + np.linalg.solve(Ab, residual.astype(complex))
        out[j][:, live] = ((D[:, live].astype(ld) if j == 0 else 0) - C_ld @ X_ld).astype(complex)
    return out


def _regions(lam, w):
    """Split the frequencies into (index, kind) groups.

    ``"plain"``: partial fractions ``1 / (s - lambda)``; ``"zero"``
    (``|w| <= 0.5 min|lambda|``) and ``"inf"`` (``|w| >= 2 max|lambda|``): the
    modes give only the remainder of the Taylor / Laurent series of
    ``1 / (s - lambda)`` (see :func:`_remainder`). Contiguous groups are slices.
    """
    mag = np.abs(lam)
    nonsingular = mag.min() > 1e-12 * mag.max()
    t_lo, t_hi = (_SERIES_RATIO * mag.min() if nonsingular else -1.0), mag.max() / _SERIES_RATIO
    if w.size and w[0] >= 0.0 and np.all(w[1:] >= w[:-1]):  # sorted, >= 0: two searches
        i_lo = int(np.searchsorted(w, t_lo, side="right"))
        i_hi = max(i_lo, int(np.searchsorted(w, t_hi, side="left")))
        parts = ((i_lo, i_hi, "plain"), (0, i_lo, "zero"), (i_hi, w.size, "inf"))
        return [(slice(a, b), kind) for a, b, kind in parts if b > a]
    wa = np.abs(w)
    lo = wa <= t_lo
    hi = (wa >= t_hi) & ~lo
    out = []
    for mask, kind in ((~(lo | hi), "plain"), (lo, "zero"), (hi, "inf")):
        where = np.flatnonzero(mask)
        if where.size:
            contiguous = where[-1] - where[0] + 1 == where.size
            out.append((slice(where[0], where[-1] + 1) if contiguous else where, kind))
    return out


def _remainder(lam, s, kind):
    """Numerator factor and series basis (k, m) of one frequency group: ``None``
    and ``[1]`` ("plain": ``1 / (s - lambda)``), ``(s/lambda)^p`` and ``[1, s, ..]``
    ("zero"), ``(lambda/s)^p`` and ``[1, 1/s, ..]`` ("inf"): the remainder of the
    Taylor / Laurent series of ``1 / (s - lambda)`` is ``factor / (s - lambda)``."""
    if kind == "plain":
        return None, np.ones((1, s.size), dtype=complex)
    p = MOMENT_TERMS
    sm = s if kind == "zero" else 1.0 / s
    q = sm[None, :] / lam[:, None] if kind == "zero" else lam[:, None] * sm[None, :]
    qp = q.copy()
    for _ in range(p - 1):
        qp *= q
    return qp, np.vander(sm, p + (kind == "inf"), increasing=True).T


def _mm(A, X):
    """``A @ X`` for a small A (p, k) and a long X (k, m) without threaded BLAS calls.

    A tiny A goes elementwise; otherwise X is cut into a stack of column blocks
    so that each GEMM stays below OpenBLAS's threading threshold for complex
    products (``p k m <= 65536``). On a busy machine a threaded call on such a
    skinny product costs milliseconds instead of microseconds.
    """
    p, k = A.shape
    if A.size <= 64:
        out = A[:, :1] * X[:1]
        for j in range(1, k):
            out += A[:, j : j + 1] * X[j : j + 1]
        return out
    m = X.shape[1]
    step = max(16, _BLAS_BLOCK // (p * k))
    if m <= step:
        return A @ X
    head, nb = m - m % step, m // step
    out = np.empty((p, m), dtype=np.result_type(A, X))
    stack = X[:, :head].reshape(k, nb, step).transpose(1, 0, 2)
    np.matmul(A, stack, out=out[:, :head].reshape(p, nb, step).transpose(1, 0, 2))
    if head < m:
        out[:, head:] = A @ X[:, head:]
    return out


def _modal_group(modal, M, s, kind, c, Uw):
    """Modal response at the frequencies ``s`` of one group; see :func:`_modal_frf`."""
    lam, W, U, PT, live = modal
    qp, basis = _remainder(lam, s, kind)
    d = s[None, :] - lam[:, None]
    if c is None:
        g = 1.0 / d if qp is None else qp / d
        poly = M.reshape(1, -1).T if qp is None else _mm(M.reshape(M.shape[0], -1).T, basis)
        return _mm(PT, g) + poly
    stacked = _mm(M.reshape(-1, M.shape[2]), c).reshape(M.shape[0], W.shape[0], -1)
    block = _mm(W, (Uw if qp is None else Uw * qp) / d) + stacked[0] * basis[0]
    for j in range(1, M.shape[0]):
        block += stacked[j] * basis[j]
    return block


def delay_weights(delays, powers, omega) -> np.ndarray:
    """Weights ``exp(-i w delays_i) (i w)^powers_i`` of delayed derivative inputs.

    Parameters
    ----------
    delays : ndarray, shape (n_in,)
        Delay of each input. [s]
    powers : ndarray of int, shape (n_in,)
        Derivative order of each input.
    omega : ndarray, shape (m,)
        Circular frequencies. [rad/s]

    Returns
    -------
    ndarray of complex, shape (n_in, m)
        ``(i w)^k`` by repeated products, so ``(i w)^2 = -w^2`` exactly.
    """
    delays, powers, omega = np.asarray(delays, float), np.asarray(powers), np.asarray(omega, float)
    taus, which = np.unique(delays, return_inverse=True)
    phase = taus[:, None] * omega  # trigonometry once per distinct delay
    out = (np.cos(phase) - 1j * np.sin(phase))[which.reshape(-1)]
    s_k = np.ones(omega.size, dtype=complex)
    for k in range(1, int(powers.max(initial=0)) + 1):
        s_k = s_k * (1j * omega)
        out[powers == k] *= s_k
    return out


def _residues(lam, W, U, n_out, n_in, live):
    """Complex residues of every channel, (n_out n_in, n)."""
    PT = np.zeros((n_out, n_in, lam.size), dtype=complex)
    PT[:, live] = W[:, None, :] * U.T[None, :, :]
    return PT.reshape(n_out * n_in, lam.size)


def _series_pairs(system, eig_parts, grouping, kind, w):
    """A series region of a real system in real form (:func:`pair_sum`).

    At 0 (``kind="zero"``): ``H = sum_(j<p) M_j s^j + s^p sum_k R_k lambda_k^-p / (s - lambda_k)``;
    at infinity: ``s^p H = sum_(j<=p) M_j s^(p-j) + sum_k R_k lambda_k^p / (s - lambda_k)``
    (``M_j`` of :func:`_series`, ``p`` = :data:`MOMENT_TERMS`): the remainder is a
    modal sum with scaled residues, the series a polynomial of direct terms.
    ``grouping`` is ``(powers, groups, delays)`` of delayed inputs, or None.
    """
    Ab, Bb, Cb, D = system
    lam, W, U, live = eig_parts
    p, at_zero = MOMENT_TERMS, kind == "zero"
    M = _series(Ab, Bb, Cb, D, p, at_zero).real  # real for a real system
    scale = lam**-p if at_zero else lam**p
    modes = real_modes(lam, W, U * scale[:, None], Bb.shape[1], live)
    poly, shift = (M, p) if at_zero else (M[::-1], 0)
    if grouping is None:
        Hs = pair_sum(modes, *numerators(modes, poly, shift=shift), w)
    else:
        powers, groups, delays = grouping
        Hs = pair_sum(modes, *numerators(modes, poly, powers, groups, shift=shift), w, delays)
    if not at_zero:
        Hs *= (-1j) ** p / w**p  # s^-p = (i w)^-p
    return Hs


def _modal_frf(Ab, Bb, Cb, D, w, weights=None, eig=None, track=None):
    """Modal kernel with direct series terms at both ends (see module docstring).

    Frequencies ``w`` [rad/s] in blocks of bounded memory. Without ``weights``
    or ``track``: shape (m, n_out, n_in). With ``weights`` of shape (n_in, m), or
    ``track = (delays, powers)`` (weights ``exp(-i w delays_i) (i w)^powers_i``):
    the weighted sum over the inputs, shape (m, n_out). For a real system the
    plain region is summed in real form (:mod:`.pairs`), a track-weighted one
    with the channels of equal delay combined into one numerator.
    """
    lam, V, _ = eig if eig is not None else _eig(Ab)
    n_out, n_in = Cb.shape[0], Bb.shape[1]
    live = np.flatnonzero(np.any(Bb != 0, axis=0))  # inputs that drive the states
    W, U = Cb @ V, np.linalg.solve(V, Bb[:, live])
    weighted = weights is not None or track is not None
    step = max(64, _CHUNK_BYTES // (16 * (lam.size + 2 * n_out * n_in)))  # bounded memory
    real = np.isrealobj(Ab) and np.isrealobj(Bb) and np.isrealobj(Cb)  # residue pairs conjugate
    modes = real_modes(lam, W, U, n_in, live) if real else None
    grouping = None  # (powers, groups, delays): the inputs of equal delay form one group
    if track is not None:
        delays, group = np.unique(track[0], return_inverse=True)
        grouping = (track[1], group.reshape(-1), delays)
    powers, groups, delays = grouping or (None, None, None)
    fused = None if modes is None else numerators(modes, D, powers, groups) + (delays,)
    H = np.empty((n_out * (1 if weighted else n_in), w.size), dtype=complex)
    modal = None
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for idx, kind in _regions(lam, w):
            if kind == "plain" and fused is not None and weights is None:
                if isinstance(idx, slice):  # written in place, no second copy
                    pair_sum(modes, *fused[:3], w[idx], fused[3], out=H[:, idx])
                else:
                    H[:, idx] = pair_sum(modes, *fused[:3], w[idx], fused[3])
                continue
            if fused is not None and weights is None:  # a series region, in real form
                H[:, idx] = _series_pairs(
                    (Ab, Bb, Cb, D), (lam, W, U, live), grouping, kind, w[idx]
                )
                continue
            if modal is None:
                PT = None if weighted else _residues(lam, W, U, n_out, n_in, live)
                modal = (lam, W, U, PT, live)
            M = (
                np.asarray(D, dtype=complex)[None]
                if kind == "plain"
                else _series(Ab, Bb, Cb, D, MOMENT_TERMS, kind == "zero")
            )
            pos = np.arange(w.size)[idx]
            for a in range(0, pos.size, step):
                sel = pos[a : a + step]
                sel = sel if isinstance(idx, np.ndarray) else slice(sel[0], sel[-1] + 1)
                c = weights[:, sel] if weights is not None else None
                c = delay_weights(*track, w[sel]) if track is not None else c
                if kind == "plain" and fused is not None:  # general weights, real form
                    Hp = pair_sum(modes, *fused[:3], w[sel])
                    H[:, sel] = np.einsum("oim,im->om", Hp.reshape(n_out, n_in, -1), c)
                    continue
                H[:, sel] = _modal_group(
                    modal, M, 1j * w[sel], kind, c, None if c is None else _mm(U, c[live])
                )
    shape = (n_out,) if weighted else (n_out, n_in)
    return np.moveaxis(H.reshape(shape + (w.size,)), -1, 0)


def _hessenberg_solve(Hh, Bq, s):
    """Solve ``(s_w I - Hh) X_w = Bq`` for all ``s_w`` at once; Hh upper Hessenberg.

    Gaussian elimination with partial pivoting (only rows k and k+1 compete in
    column k), vectorised over the frequencies. Returns shape (m, n, n_in).
    """
    m, n = s.size, Hh.shape[0]
    R = np.broadcast_to(-Hh.astype(complex), (m, n, n)).copy()
    R[:, np.arange(n), np.arange(n)] += s[:, None]
    X = np.broadcast_to(Bq.astype(complex), (m, n, Bq.shape[-1])).copy()
    for k in range(n - 1):
        sw = np.flatnonzero(np.abs(R[:, k + 1, k]) > np.abs(R[:, k, k]))
        if sw.size:
            R[sw, k : k + 2, k:] = R[sw, k : k + 2, k:][:, ::-1]
            X[sw, k : k + 2] = X[sw, k : k + 2][:, ::-1]
        lk = R[:, k + 1, k] / R[:, k, k]
        R[:, k + 1, k + 1 :] -= lk[:, None] * R[:, k, k + 1 :]
        X[:, k + 1] -= lk[:, None] * X[:, k]
    for k in range(n - 1, -1, -1):
        if k < n - 1:
            X[:, k] -= (R[:, k, None, k + 1 :] @ X[:, k + 1 :])[:, 0]
        X[:, k] /= R[:, k, k][:, None]
    return X


def _hessenberg_frf(Ab, Bb, Cb, D, s, weights=None):
    """Hessenberg kernel with one step of iterative refinement in the original
    coordinates (the orthogonal Q mixes large velocity and small displacement
    states; the refinement restores their componentwise accuracy)."""
    Hh, Q = scipy.linalg.hessenberg(Ab, calc_q=True)
    Qh = Q.conj().T
    n, k = Ab.shape[0], (1 if weights is not None else Bb.shape[1])
    chunk = max(1, _CHUNK_BYTES // (16 * n * (n + 3 * k)))
    out = np.empty((s.size, Cb.shape[0]) + ((k,) if weights is None else ()), dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for start in range(0, s.size, chunk):
            part = slice(start, start + chunk)
            sc, rhs, dterm = s[part], Bb, D
            if weights is not None:
                rhs, dterm = (weights[part] @ Bb.T)[:, :, None], (weights[part] @ D.T)[:, :, None]
            X = Q @ _hessenberg_solve(Hh, Qh @ rhs, sc)
            residual = rhs - (sc[:, None, None] * X - Ab @ X)
            X += Q @ _hessenberg_solve(Hh, Qh @ residual, sc)
            y = Cb @ X + dterm
            out[part] = y if weights is None else y[:, :, 0]
    return out


def _omega_array(omega) -> np.ndarray:
    try:
        w = np.atleast_1d(np.asarray(omega, dtype=float))
    except (TypeError, ValueError):
        raise ParameterError("omega", omega, "must be an array of real numbers") from None
    if w.ndim != 1 or not np.isfinite(w).all():
        raise ParameterError("omega", omega, "must be a 1-D array of finite numbers")
    return w


def _check_track(delays, powers, n_in):
    """``(delays, powers)`` as float and int arrays of one entry per input, or an error."""
    d = np.asarray(delays, dtype=float).reshape(-1)
    if d.size != n_in or not np.isfinite(d).all():
        raise ParameterError(
            "delays", d.tolist(), f"must be {n_in} finite numbers [s] (one per input)"
        )
    k = np.asarray(powers).reshape(-1)
    if k.size != n_in or k.dtype.kind not in "iu" or (k < 0).any():
        raise ParameterError("powers", k.tolist(), f"must be {n_in} integers >= 0 (one per input)")
    return d, k.astype(int)


def _kernel(A, B, C, D, omega, weights, method, track=None):
    check_choice("method", method, KERNEL_METHODS)
    A, B, C, D = _system_arrays(A, B, C, D)
    w = _omega_array(omega)
    if weights is not None:
        weights = np.asarray(weights, dtype=complex)
        if weights.shape != (w.size, B.shape[1]) or not np.isfinite(weights).all():
            raise ParameterError(
                "weights",
                weights.shape,
                f"must be finite with shape (n_omega, n_in) = {(w.size, B.shape[1])}",
            )
    if track is not None:
        track = _check_track(*track, B.shape[1])
    if A.shape[0] == 0 or method == "hessenberg":
        weights = delay_weights(*track, w).T if track is not None else weights
    if A.shape[0] == 0:
        Dc = D.astype(complex)
        return (
            weights @ Dc.T
            if weights is not None
            else np.broadcast_to(Dc, (w.size,) + D.shape).copy()
        )
    Ab, Bb, Cb = _balance(A, B, C)
    if method == "hessenberg":
        return _hessenberg_frf(Ab, Bb, Cb, D, 1j * w, weights)
    eig = _eig(Ab)
    if method == "auto" and not (eig[2] <= MODAL_COND_LIMIT and np.isfinite(eig[0]).all()):
        weights = delay_weights(*track, w).T if track is not None else weights
        return _hessenberg_frf(Ab, Bb, Cb, D, 1j * w, weights)
    return _modal_frf(Ab, Bb, Cb, D, w, None if weights is None else weights.T, eig, track)


@public_entry
def ss_frf(A, B, C, D, omega, *, method="auto") -> np.ndarray:
    """Frequency response ``C (i w I - A)^-1 B + D`` at many frequencies (Eq. 5-42a).

    Parameters
    ----------
    A, B, C, D : array_like
        State-space matrices, shapes (n, n), (n, n_in), (n_out, n), (n_out, n_in).
    omega : array_like
        Circular frequencies, any finite real values, any order. [rad/s]
    method : {"auto", "modal", "hessenberg"}
        See the module docstring; ``"auto"`` uses :func:`select_method`.

    Returns
    -------
    ndarray of complex, shape (n_omega, n_out, n_in)
        Non-finite entries where ``i w`` is an eigenvalue of ``A``.
    """
    return _kernel(A, B, C, D, omega, None, method)


@public_entry
def ss_frf_weighted(A, B, C, D, omega, weights, *, method="auto") -> np.ndarray:
    """Response to a frequency-dependent combination of the inputs.

    ``Y[w, o] = sum_i H[w, o, i] weights[w, i]`` with ``H`` of :func:`ss_frf`,
    computed without forming ``H`` at all frequencies at once: the modal
    kernel sums a real system's conjugate pairs per channel in blocks of
    frequencies of bounded memory and combines the channels there (elsewhere it
    projects the combined input ``B weights[w]`` on the modes), the Hessenberg
    kernel solves for one right-hand side per frequency. Used for the
    per-unit-irregularity response, where the weights are
    ``exp(-i w a_i / v) (i w)^k`` (Eq. 5-2b,c).

    Parameters
    ----------
    A, B, C, D, omega, method
        As for :func:`ss_frf`.
    weights : array_like of complex, shape (n_omega, n_in)
        Weight of each input at each frequency.

    Returns
    -------
    ndarray of complex, shape (n_omega, n_out)
    """
    if weights is None:
        raise ParameterError("weights", None, "must be an array of shape (n_omega, n_in)")
    return _kernel(A, B, C, D, omega, weights, method)


@public_entry
def ss_frf_delayed(A, B, C, D, omega, delays, powers, *, method="auto") -> np.ndarray:
    """Response to delayed inputs and their time derivatives: the track input (Eq. 5-2b,c).

    ``Y[w, o] = sum_i H[w, o, i] exp(-i w delays[i]) (i w)^powers[i]`` with ``H``
    of :func:`ss_frf`: input ``i`` carries the ``powers[i]``-th derivative of one
    excitation, ``delays[i]`` later (for a wheelset ``a_i / v``). The same as
    :func:`ss_frf_weighted` with those weights; the modal kernel of a real
    system folds the derivative channels of equal delay into one
    real-coefficient numerator per mode (:mod:`railctl.analysis.frequency.pairs`),
    so a vehicle with ``N`` wheelsets costs ``N`` entries per output, not ``3 N``.

    Parameters
    ----------
    A, B, C, D, omega, method
        As for :func:`ss_frf`.
    delays : array_like, shape (n_in,)
        Delay of each input. [s]
    powers : array_like of int, shape (n_in,)
        Derivative order of each input (0 displacement, 1 velocity, 2 acceleration).

    Returns
    -------
    ndarray of complex, shape (n_omega, n_out)
    """
    return _kernel(A, B, C, D, omega, None, method, (delays, powers))


# --------------------------------------------------------------------------- vehicle level
