"""Exact first-order-hold simulation of LTI systems without a per-step Python loop.

Between samples the inputs are linear in time (first-order hold, as in
:func:`control.forced_response`), for which ``x[k+1] = Ad x[k] + B0 u[k] + B1 u[k+1]``
is exact (:func:`discretize_foh`: one matrix exponential of the augmented
matrix). :func:`lsim_foh` evaluates the recursion without a per-step Python
loop: ``"modal"`` (diagonal ``Ad`` in the balanced eigenvector basis, blocks of
64 samples solved by per-position batched products and 63 vectorised running
additions, block carries by a scaled cumulative sum, cache-sized segments;
modes decaying within a step by :func:`scipy.signal.lfilter`) or ``"blocked"``
(full ``Ad``, blocks of ~sqrt(N) steps; the fallback for defective or
ill-conditioned A). Both equal :func:`control.forced_response` to rounding.
"""

from __future__ import annotations

import math
import sys

import numpy as np
import scipy.linalg as sla

from railctl.config import public_entry
from railctl.errors import ParameterError, check_choice, check_positive

__all__ = ["discretize_foh", "lsim_foh", "progress_bar", "LSIM_METHODS", "MAX_STEPS"]

LSIM_METHODS = ("auto", "modal", "blocked")
"""Recursion schemes of :func:`lsim_foh`."""


_COND_MAX = 1e6  # modal basis accepted up to this eigenvector condition number
_CACHE_DOUBLES = 200_000  # working set of one modal segment (about 1.6 MB, in L2)
_BLOCK = 64  # block length of the modal path
_BLOCKED_SEGMENT = 1 << 17  # samples per segment of the blocked path
_EXP_RANGE = 500.0  # |ln ld| * segment length stays below this (no overflow)
_FAST_DECAY = 1.0  # modes with |Re(lambda dt)| above this go through lfilter
MAX_STEPS = 50_000_000  # refuse runs larger than this (memory)
_PROGRESS_SECONDS = 2.0  # automatic progress bar above this estimated wall time


# --- progress ---------------------------------------------------------------
class _NoBar:
    disable = True

    def update(self, n=1):
        pass

    def close(self):
        pass


def progress_bar(progress, total, estimate_s, *, desc="simulate", unit="step"):
    """A tqdm progress bar on stderr, or a do-nothing stand-in.

    Parameters
    ----------
    progress : bool or None
        True: always; False: never; None: only when ``estimate_s`` exceeds 2 s
        and stderr is a terminal.
    total : float
        Total amount of work (steps, or simulated seconds).
    estimate_s : float
        Estimated wall time. [s]
    """
    if progress is None:
        progress = estimate_s > _PROGRESS_SECONDS and sys.stderr.isatty()
    if not progress:
        return _NoBar()
    from tqdm.auto import tqdm

    return tqdm(
        total=total,
        desc=desc,
        unit=unit,
        file=sys.stderr,
        leave=False,
        bar_format="{l_bar}{bar}| {n:.4g}/{total:.4g} " + unit + " [{elapsed}<{remaining}]",
    )


# --- discretisation and recursion -------------------------------------------
def discretize_foh(A, B, dt):
    """Exact first-order-hold discretisation of ``x' = A x + B u``.

    Parameters
    ----------
    A : ndarray, shape (n, n)
    B : ndarray, shape (n, m)
    dt : float
        Time step. [s]

    Returns
    -------
    Ad, B0, B1 : ndarray
        ``x[k+1] = Ad x[k] + B0 u[k] + B1 u[k+1]`` is exact when ``u`` is
        linear between the samples (the scheme of :func:`control.forced_response`).
    """
    A, B = np.asarray(A, float), np.asarray(B, float)
    n, m = B.shape
    aug = np.zeros((n + 2 * m, n + 2 * m))
    aug[:n, :n] = A * dt
    aug[:n, n : n + m] = B * dt
    aug[n : n + m, n + m :] = np.eye(m)
    E = sla.expm(aug)
    B1 = E[:n, n + m :]
    return E[:n, :n].copy(), E[:n, n : n + m] - B1, B1.copy()


def _modal_basis(A):
    """Eigenvalues and eigenvectors ``(lam, V, Vinv)`` of A, or None when the
    (balanced) eigenvector matrix is singular or ill conditioned."""
    n = A.shape[0]
    if n == 0:
        return None
    Ab, (scale, _perm) = sla.matrix_balance(A, permute=False, separate=True)
    lam, W = np.linalg.eig(Ab)
    W = W / np.linalg.norm(W, axis=0)
    cond = np.linalg.cond(W)
    if not math.isfinite(cond) or cond > _COND_MAX:
        return None
    V = scale[:, None] * W
    Vinv = np.linalg.solve(W, np.diag(1.0 / scale))
    return lam, V, Vinv


def _output_rows(Cz):
    """Real rows acting on interleaved (Re, Im) modal values: ``Re(Cz z)`` (r, m) -> (2m, r)."""
    out = np.empty((2 * Cz.shape[1], Cz.shape[0]))
    out[0::2], out[1::2] = Cz.real.T, -Cz.imag.T
    return out


class _ModalPlan:
    """The modal form of the FOH recursion, split into slow and fast modes.

    Slow modes (``|Re(lambda dt)| <= 1``) use ``xi[k] = (z[k+1] - G1 u[k+1]) / ld``,
    which obeys ``xi[k] = ld xi[k-1] + (G0 / ld + G1) u[k]`` with ``z[k] = xi[k] - G0 u[k] / ld``:
    its input and output share the sample index. Fast modes, which forget their
    past within a step, use ``zeta[k] = z[k] - G1 u[k]``, ``zeta[k+1] = ld zeta[k] +
    (G0 + ld G1) u[k]``, through :func:`scipy.signal.lfilter`. Only one mode of
    each complex conjugate pair is kept; the factor 2 in ``Cz`` adds its partner.
    """

    def __init__(self, A, B, C, D, dt, basis):
        lam, V, Vinv = basis
        keep = lam.imag >= 0.0
        _, B0, B1 = discretize_foh(A, B, dt)
        lam_dt = lam[keep] * dt
        Vk = Vinv[keep]
        G0, G1 = Vk @ B0, Vk @ B1
        Cz = (C @ V[:, keep]) * np.where(lam.imag[keep] > 0.0, 2.0, 1.0)
        self.fast = np.abs(lam_dt.real) > _FAST_DECAY
        sl, fa = ~self.fast, self.fast
        ld = np.exp(lam_dt)
        self.lam_s, self.lam_f, self.ld_f = lam_dt[sl], lam_dt[fa], ld[fa]
        self.W_s = (G0[sl] / ld[sl, None] + G1[sl]).T  # (nu, m_s)
        self.W_f = (G0[fa] + ld[fa, None] * G1[fa]).T  # (nu, m_f)
        self.Cz_s, self.Cz_f = Cz[:, sl], Cz[:, fa]
        self.Dp = D - (Cz[:, sl] @ (G0[sl] / ld[sl, None])).real + (Cz[:, fa] @ G1[fa]).real
        self.Vk, self.G1, self.ld_s = Vk, G1, ld[sl]

    def initial(self, x0, u0):
        """``xi[-1]`` of the slow modes and ``zeta[0]`` of the fast ones."""
        zeta0 = self.Vk @ x0 - self.G1 @ u0
        return zeta0[~self.fast] / self.ld_s, zeta0[self.fast]


def _fast_modes(plan, U, zeta0, n_pad):
    """``zeta`` of the fast modes as real rows (Re, Im interleaved per mode),
    shape (2 m_f, n_pad), one :func:`scipy.signal.lfilter` per mode."""
    from scipy.signal import lfilter

    N = U.shape[1]
    Z = np.zeros((plan.ld_f.size, n_pad), dtype=complex)
    Z[:, 0] = zeta0
    Z[:, 1:N] = plan.W_f.T @ U[:, : N - 1]
    for j, ld in enumerate(plan.ld_f):
        Z[j] = lfilter([1.0], [1.0, -ld], Z[j])
    out = np.empty((2 * Z.shape[0], n_pad))
    out[0::2], out[1::2] = Z.real, Z.imag
    return out


def _segment_operators(plan, L, nb):
    """Per-position projections ``Wp`` (L, 2 m_s, nu), output rows ``Ct``
    (L, cols + nu, p) and block-level factors for segments of ``nb`` blocks."""
    m_s, nu = plan.lam_s.size, plan.W_s.shape[0]
    log_pow = np.arange(L)[:, None] * plan.lam_s[None, :]  # ln ld^i, (L, m_s)
    scaled = plan.W_s.T[None, :, :] * np.exp(-log_pow)[:, :, None]  # (W' ld^-i)^T, (L, m_s, nu)
    Wp = np.empty((L, 2 * m_s, nu))
    Wp[:, 0::2], Wp[:, 1::2] = scaled.real, scaled.imag
    Cs = plan.Cz_s.T[None, :, :] * np.exp(log_pow)[:, :, None]  # (Cz ld^i)^T, (L, m_s, p)
    cols = 2 * m_s + 2 * plan.lam_f.size
    Ct = np.empty((L, cols + nu, plan.Dp.shape[0]))
    Ct[:, 0 : 2 * m_s : 2], Ct[:, 1 : 2 * m_s : 2] = Cs.real, -Cs.imag
    Ct[:, 2 * m_s : cols] = _output_rows(plan.Cz_f)[None]
    Ct[:, cols:] = plan.Dp.T[None]
    b = np.arange(1, nb + 1)[:, None]
    up = np.exp(b * L * plan.lam_s)  # ldL^(b+1)
    down = np.exp(-b * L * plan.lam_s + (L - 1) * plan.lam_s)  # ldL^-(b+1) ld^(L-1)
    return Wp, Ct, up, down


def _fill_rows(dest, src, k0):
    """``dest[i, j, b] = src[j, k0 + b L + i]`` for dest (L, r, nb); zeros past the end."""
    L, rows, nb = dest.shape
    if rows == 0:
        return
    avail = max(0, min(L * nb, src.shape[1] - k0))
    if avail == L * nb:
        dest[...] = src[:, k0 : k0 + avail].reshape(-1, nb, L).transpose(2, 0, 1)
    else:
        tmp = np.zeros((src.shape[0], L * nb))
        tmp[:, :avail] = src[:, k0 : k0 + avail]
        dest[...] = tmp.reshape(-1, nb, L).transpose(2, 0, 1)


def _watch_min(mins, Yseg, watch):
    """Running minimum of the columns ``watch`` of a time-major output block (in cache)."""
    if watch is not None and Yseg.shape[0]:
        np.minimum(mins, Yseg[:, watch].min(axis=0), out=mins)


def _modal_run(plan, U, x0, bar, watch=None, mins=None):
    """Time-major outputs (N, p) of the modal path.

    Segments of K = nb L samples are arranged as (L, nb) (position in block,
    block). Inside a block, ``z[bL+i] = ld^i (ld E[b-1] + sum_{i'<=i} ld^-i' g[bL+i'])``
    with ``E[b]`` the state at the end of block b: the inner sum is a running
    sum over the L positions, each one vectorised addition over all blocks and
    modes; the block ends follow from a scaled cumulative sum over the nb
    blocks. The scalings ``ld^-i`` and ``ld^i`` sit in the projection and output
    matrices (one per position), so the only elementwise work is the L-1
    additions. Segment lengths keep ``|ld|^-K`` far from overflow and the
    working set in cache."""
    nu, N = U.shape
    m_s, m_f = plan.lam_s.size, plan.lam_f.size
    L = _BLOCK
    cols = 2 * m_s + 2 * m_f
    rate = float(np.abs(plan.lam_s.real).max(initial=0.0))
    K = min(_CACHE_DOUBLES // (cols + nu + 1), _EXP_RANGE / max(rate, 1e-300), 1 << 16)
    nb = max(1, min(int(K) // L, -(-N // L)))
    segments = -(-N // (nb * L))
    nb = -(-N // (segments * L))  # the same segment count, padded by < L per segment
    n_pad = segments * nb * L
    E_in, zeta_f = plan.initial(x0, U[:, 0])
    Zf = _fast_modes(plan, U, zeta_f, n_pad) if m_f else None
    Wp, Ct, up, down = _segment_operators(plan, L, nb)
    ld = np.exp(plan.lam_s)
    Y = np.empty((n_pad, Ct.shape[2]))
    buf = np.empty((L, cols + nu, nb))
    q = buf[:, : 2 * m_s]
    for k0 in range(0, n_pad, nb * L):
        _fill_rows(buf[:, cols:], U, k0)
        if m_f:
            _fill_rows(buf[:, 2 * m_s : cols], Zf, k0)
        np.matmul(Wp, buf[:, cols:], out=q)
        if m_s:
            s = q.sum(axis=0)  # block sums, (2 m_s, nb)
            s = (s[0::2] + 1j * s[1::2]).T
            E = up * (E_in + np.cumsum(down * s, axis=0))  # state at each block end
            carry = ld * np.vstack([E_in[None], E[:-1]])  # carry-in of each block
            q[0, 0::2] += carry.real.T
            q[0, 1::2] += carry.imag.T
            for i in range(1, L):
                q[i] += q[i - 1]
            E_in = E[-1]
        np.matmul(
            buf.transpose(0, 2, 1),
            Ct,
            out=Y[k0 : k0 + nb * L].reshape(nb, L, -1).transpose(1, 0, 2),
        )
        _watch_min(mins, Y[k0 : min(k0 + nb * L, N)], watch)
        bar.update(max(0, min(nb * L, N - k0)))
    return Y[:N]


def _full_recursion(Ad, W, x0):
    """``x[0] = x0, x[k+1] = Ad x[k] + W[k]``; W time-major (N-1, n). Returns (N, n).

    Blocks of L ~ sqrt(N) steps: a loop over the L steps vectorised over all
    blocks, the block carries by a loop over the blocks, then one product adds
    ``Ad^(i+1)`` times each block's carry-in."""
    N, n = W.shape[0] + 1, W.shape[1]
    L = max(8, int(math.sqrt(N)))
    nb = -(-N // L)
    buf = np.zeros((nb * L, n))
    buf[0], buf[1:N] = x0, W
    X = buf.reshape(nb, L, n)
    AdT = Ad.T
    for i in range(1, L):
        X[:, i] += X[:, i - 1] @ AdT
    powers = np.empty((L, n, n))  # powers[i] = (Ad^(i+1))^T
    powers[0] = AdT
    for i in range(1, L):
        powers[i] = powers[i - 1] @ AdT
    carry = np.zeros((nb, n))
    for b in range(1, nb):
        carry[b] = carry[b - 1] @ powers[L - 1] + X[b - 1, L - 1]
    X += (carry @ powers.transpose(1, 0, 2).reshape(n, L * n)).reshape(nb, L, n)
    return buf[:N]


def _blocked_run(A, B, C, D, Ut, dt, x0, bar, watch=None, mins=None):
    """Time-major outputs (N, p) of the blocked path (full ``Ad``)."""
    Ad, B0, B1 = discretize_foh(A, B, dt)
    N = Ut.shape[0]
    Y = np.empty((N, C.shape[0]))
    x = np.asarray(x0, float)
    for k0 in range(0, max(N - 1, 1), _BLOCKED_SEGMENT):
        k1 = min(k0 + _BLOCKED_SEGMENT, N - 1)
        W = Ut[k0:k1] @ B0.T + Ut[k0 + 1 : k1 + 1] @ B1.T
        X = _full_recursion(Ad, W, x)
        Y[k0 : k1 + 1] = X @ C.T + Ut[k0 : k1 + 1] @ D.T
        _watch_min(mins, Y[k0 : k1 + 1], watch)
        x = X[-1].copy()
        bar.update(k1 - k0)
    return Y


@public_entry
def lsim_foh(
    A, B, C, D, U, dt, x0=None, *, method="auto", return_x=True, progress=False, min_rows=None
):
    """Simulate ``x' = A x + B u, y = C x + D u`` with first-order-hold inputs.

    Exact for inputs linear between samples; equals :func:`control.forced_response`
    to rounding, without a Python loop per step (module notes).

    Parameters
    ----------
    A, B, C, D : array_like
        Continuous-time state-space matrices.
    U : array_like, shape (m, N)
        Inputs at the times ``k dt``.
    dt : float
        Sample interval, > 0. [s]
    x0 : array_like, shape (n,), optional
        Initial state (default zeros).
    method : {"auto", "modal", "blocked"}
        Recursion scheme; "modal" raises a ParameterError when A is defective
        or its eigenvectors are ill conditioned.
    return_x : bool
        Also return the states.
    progress : bool or None
        Progress bar (see :func:`progress_bar`).
    min_rows : sequence of int, optional
        Output rows whose minimum over the run is also returned, taken block
        by block while the block is in cache (a strided pass over a long
        Fortran-order result costs about as much as reading all of it).

    Returns
    -------
    Y : ndarray, shape (p, N)
    X : ndarray, shape (n, N)
        Only with ``return_x=True``. Both are transposed views of time-major
        arrays (Fortran order).
    mins : ndarray, shape (len(min_rows),)
        Only with ``min_rows``: the minimum of each of those rows of ``Y``.
    """
    check_choice("method", method, LSIM_METHODS)
    A, B, C, D, U = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (A, B, C, D, U))
    n, N = A.shape[0], U.shape[1]
    dt = check_positive("dt", dt)
    x0 = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float).reshape(n)
    used = np.flatnonzero(np.any(B != 0, axis=0) | np.any(D != 0, axis=0))
    B, D = B[:, used], D[:, used]  # drop inputs that act nowhere
    # a contiguous run of used inputs is a view, not a copy of the whole input history
    contiguous = used.size and used[-1] - used[0] + 1 == used.size
    U_used = U[used[0] : used[-1] + 1] if contiguous else U[used]
    if return_x:
        C, D = np.vstack([C, np.eye(n)]), np.vstack([D, np.zeros((n, used.size))])
    basis = None if method == "blocked" else _modal_basis(A)
    if method == "modal" and basis is None:
        raise ParameterError(
            "method",
            method,
            "needs a diagonalisable A with well-conditioned eigenvectors; use 'blocked' or 'auto'",
        )
    watch = _check_rows(min_rows, C.shape[0] - (n if return_x else 0))
    mins = None if watch is None else np.full(watch.size, np.inf)
    bar = progress_bar(progress, N, N * n * (n + C.shape[0] + used.size) * 2e-9, desc="simulate")
    try:
        if N == 1:
            Y = (C @ x0 + D @ U[used, 0])[None, :]
            _watch_min(mins, Y, watch)
        elif basis is not None:
            plan = _ModalPlan(A, B, C, D, dt, basis)
            Y = _modal_run(plan, U_used, x0, bar, watch, mins)
        else:
            Ut = np.ascontiguousarray(U_used.T)
            Y = _blocked_run(A, B, C, D, Ut, dt, x0, bar, watch, mins)
    finally:
        bar.close()
    p = C.shape[0] - (n if return_x else 0)
    extra = () if watch is None else (mins,)
    if not return_x:
        return (Y.T,) + extra if extra else Y.T
    Y[0, p:] = x0  # the initial state as given, not re-composed from modes
    return (Y[:, :p].T, Y[:, p:].T) + extra


def _check_rows(rows, p):
    """``min_rows`` as an index array into the ``p`` outputs, or None."""
    if rows is None:
        return None
    idx = np.asarray(rows)
    idx = idx.astype(int) if idx.size == 0 else idx
    if idx.ndim != 1 or idx.dtype.kind not in "iu" or np.any((idx < 0) | (idx >= p)):
        raise ParameterError("min_rows", rows, f"must be output row indices in 0 ... {p - 1}")
    return idx


# --- the track under the wheelsets ------------------------------------------
