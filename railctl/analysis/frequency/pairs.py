"""Modal sums of a real system in real arithmetic: conjugate pairs as one quadratic term.

For a real ``A`` the modes are real or come in conjugate pairs
``lambda = a +/- i b`` whose residues ``R``, ``conj(R)`` are conjugate too (when
``B`` and ``C`` are real). A pair then sums to one real-coefficient term

    ``R / (s - lambda) + conj(R) / (s - conj(lambda)) = (alpha s + beta) / (s^2 - 2 a s + M)``

with ``alpha = 2 Re R``, ``beta = -2 (a Re R + b Im R)`` and ``M = |lambda|^2``:
half the modes and no complex division. A response that combines input
channels with powers of ``s = i w`` (a velocity or acceleration channel of the
track input, Eq. 5-2b,c) keeps this form with a polynomial numerator
``n(s) = sum_j c_j s^j``. At ``s = i w``, with ``P = M - w^2``,
``N = P^2 + 4 a^2 w^2``, ``r = 1 / N`` and ``u = P r``,

    ``1 / (s^2 - 2 a s + M) = u + i w (2 a r)``, so ``n(s) / (...) = sum_j s^j Z_j``,
    ``Z_j = c_j u + 2 a c_(j-1) r``,

and a real mode ``R / (s - a)`` with ``q = 1 / (a^2 + w^2)`` gives
``Z_j = -(a c_j + c_(j-1)) q``. Summed over the modes, the ``Z_j`` are two real
matrix products per block of frequencies; the response is
``Re H = Z_0 - w^2 Z_2 + w^4 Z_4 ...``, ``Im H = w (Z_1 - w^2 Z_3 + ...)``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["RealModes", "real_modes", "numerators", "pair_sum"]

_BLOCK = 16384  # modes x frequencies per block (the temporaries stay in cache)


class RealModes(NamedTuple):
    """Modes of a real system in real form (:func:`real_modes`).

    Attributes
    ----------
    M, a : ndarray, shape (P,)
        ``|lambda|^2`` [1/s^2] and ``Re lambda`` [1/s] of the pairs (``Im lambda > 0``).
    ar : ndarray, shape (R,)
        The real eigenvalues. [1/s]
    beta, alpha : ndarray, shape (n_out, n_in, P)
        Numerator ``alpha s + beta`` of each pair per channel.
    rr : ndarray, shape (n_out, n_in, R)
        Residue of each real mode per channel.
    """

    M: np.ndarray
    a: np.ndarray
    ar: np.ndarray
    beta: np.ndarray
    alpha: np.ndarray
    rr: np.ndarray


def real_modes(lam, W, U, n_in, live):
    """Real-form modes from the eigenvalues and the projected outputs and inputs.

    Parameters
    ----------
    lam : ndarray of complex, shape (n,)
        Eigenvalues, conjugate pairs adjacent (as LAPACK returns them for a real A). [1/s]
    W : ndarray of complex, shape (n_out, n)
        ``C V``.
    U : ndarray of complex, shape (n, n_live)
        ``V^-1 B`` for the inputs ``live``.
    n_in : int
        Number of inputs (the others have zero residues).
    live : ndarray of int, shape (n_live,)

    Returns
    -------
    RealModes or None
        None when ``lam`` is not conjugate-closed in that order (complex A).
    """
    up, real = np.flatnonzero(lam.imag > 0), np.flatnonzero(lam.imag == 0)
    if 2 * up.size + real.size != lam.size or (up.size and up[-1] + 1 >= lam.size):
        return None
    if not np.array_equal(lam[up + 1], lam[up].conj()):
        return None
    a, b = lam[up].real, lam[up].imag
    R = W[:, None, up] * U.T[None, :, up]  # (n_out, n_live, P)
    beta = np.zeros((W.shape[0], n_in, up.size))
    alpha, rr = np.zeros_like(beta), np.zeros((W.shape[0], n_in, real.size))
    beta[:, live] = -2.0 * (a * R.real + b * R.imag)
    alpha[:, live] = 2.0 * R.real
    rr[:, live] = (W[:, None, real] * U.T[None, :, real]).real
    return RealModes(a * a + b * b, a, lam[real].real, beta, alpha, rr)


def numerators(modes, D, powers=None, groups=None, shift=0):
    """Numerator coefficients ``c_j`` per output, group and mode, and the direct terms.

    Without ``powers`` every channel is its own entry: ``c_0 = beta``,
    ``c_1 = alpha`` (pairs), ``c_0 = rr`` (real modes), direct term ``D``. With
    ``powers`` (the power ``k_i`` of ``s`` weighting input ``i``) the inputs of
    each group (``groups[i]``, e.g. a wheelset) are summed as
    ``sum_i s^k_i H_i``: the numerators shift by ``k_i`` and ``D`` becomes a
    polynomial too. ``shift`` multiplies the modal part by ``s^shift`` (the
    remainder of a series, :mod:`railctl.analysis.frequency.kernel`), and a
    3-D ``D`` is a polynomial ``sum_j D[j] s^j`` of direct terms.

    Parameters
    ----------
    modes : RealModes
    D : ndarray, shape (n_out, n_in) or (q, n_out, n_in)
    powers, groups : ndarray of int, shape (n_in,), optional
    shift : int

    Returns
    -------
    cp : ndarray, shape (J + 1, E, P)
        Pair numerators, ``E = n_out n_in`` (or ``n_out n_groups``).
    cr : ndarray, shape (J + 1, E, R)
        Real-mode numerators.
    d : ndarray, shape (J + 1, E)
        Direct-term polynomial.
    """
    Dp = D[None] if D.ndim == 2 else D
    q, n_out, n_in = Dp.shape
    if powers is None:
        powers, groups = np.zeros(n_in, dtype=int), np.arange(n_in)
    n_g = int(groups.max()) + 1
    J = max(int(powers.max()) + shift + 1, int(powers.max()) + q - 1)
    # one-hot maps input i -> (power, group): the sums over the inputs of a group
    # as products instead of a loop over the inputs
    take = np.zeros((J + 2, J + 1, n_g, n_in))  # take[t]: input i at power powers_i + t
    i = np.arange(n_in)
    for t in range(min(J + 1, max(q, shift + 2))):
        ok = powers + t <= J
        take[t, (powers + t)[ok], groups[ok], i[ok]] = 1.0
    cp = np.einsum("jgi,oip->jogp", take[shift], modes.beta)
    cp += np.einsum("jgi,oip->jogp", take[shift + 1], modes.alpha)
    cr = np.einsum("jgi,oip->jogp", take[shift], modes.rr)
    d = sum(np.einsum("jgi,oi->jog", take[t], Dp[t]) for t in range(q))
    E = n_out * n_g
    return cp.reshape(J + 1, E, -1), cr.reshape(J + 1, E, -1), d.reshape(J + 1, E)


def _products(modes, cp, cr, d):
    """The two coefficient matrices of ``Z`` (see the module docstring) and the plan
    of their rows: ``ka`` on ``[u; q]`` gives ``Z_j`` (``j`` in ``ja``), ``kb`` on
    ``[q; r]`` adds to ``Z_(j+1)``; rows that are zero for every entry are left out."""
    J1 = cp.shape[0]
    ka = np.concatenate([cp, -modes.ar * cr], axis=2)
    kb = np.concatenate([-cr, 2.0 * modes.a * cp], axis=2)
    ja = [j for j in range(J1) if ka[j].any() or d[j].any()]
    jb = [j for j in range(J1) if kb[j].any()]
    return ka[ja].reshape(-1, ka.shape[2]), kb[jb].reshape(-1, kb.shape[2]), ja, jb, d[ja]


def _assemble(Za, Zb, ja, jb, w, negw2, out_re, out_im):
    """``Re H = Z_0 - w^2 Z_2 + ...``, ``Im H = w (Z_1 - w^2 Z_3 + ...)`` (Horner in
    ``-w^2``, the last step written to ``out``) from the row blocks of ``Za``
    (``Z_j``, ``j`` in ``ja``) and ``Zb`` (``Z_(j+1)``, ``j`` in ``jb``); the
    blocks are temporaries and are overwritten."""
    Z = dict(zip(ja, Za))
    for j, part in zip(jb, Zb):
        if j + 1 in Z:
            Z[j + 1] += part
        else:
            Z[j + 1] = part
    for parity, out in ((0, out_re), (1, out_im)):
        js = sorted(j for j in Z if j % 2 == parity)
        if not js:
            out[...] = 0.0
            continue
        acc = Z[js[-1]]
        for j in range(js[-1] - 2, parity - 1, -2):
            acc *= negw2
            if j not in Z:
                continue
            if j == 0:  # the last step of Re H, written straight into the result
                np.add(acc, Z[0], out=out)
                acc = None
                break
            acc += Z[j]
        if acc is not None and parity:
            np.multiply(acc, w, out=out)
        elif acc is not None:
            np.copyto(out, acc)


def pair_sum(modes, cp, cr, d, w, delays=None, out=None):
    """``sum_modes n(s) / (...)`` plus the direct term at ``s = i w``, in real arithmetic.

    Parameters
    ----------
    modes : RealModes
    cp, cr, d : ndarray
        From :func:`numerators`; ``E`` entries.
    w : ndarray, shape (m,)
        Circular frequencies. [rad/s]
    delays : ndarray, shape (n_groups,), optional
        Delay of each group [s]: entries ``(o, g)`` are then combined as
        ``sum_g exp(-i w delays[g]) H[o, g]``.
    out : ndarray of complex, optional
        Where to write the result (shape as returned).

    Returns
    -------
    ndarray of complex, shape (E, m), or (E / n_groups, m) with ``delays``
    """
    E, P, R = cp.shape[1], modes.M.size, modes.ar.size
    ka, kb, ja, jb, da = _products(modes, cp, cr, d)
    n_g = 1 if delays is None else delays.size
    if n_g == 1 and delays is not None and delays[0] == 0.0:
        delays = None
    H = np.empty((E // n_g, w.size), dtype=complex) if out is None else out
    step = min(w.size, max(128, _BLOCK // max(1, P + R, ka.shape[0] // 2)))
    buf, w2b = np.empty((2 * P + R, step)), np.empty((max(P, R), step))
    # full-size rows: numpy's broadcasting loops are 2-3x slower than plain ones
    M = np.repeat(modes.M[:, None], step, axis=1)
    a4 = np.repeat(4.0 * (modes.a * modes.a)[:, None], step, axis=1)
    ar2 = np.repeat((modes.ar**2)[:, None], step, axis=1)
    parts = np.empty((2, E, step)) if delays is not None else None
    moving = None if delays is None else np.flatnonzero(delays)
    still = None if delays is None else np.flatnonzero(delays == 0.0)
    direct = bool(da.any())
    for start in range(0, w.size, step):
        wb = w[start : start + step]
        m, w2 = wb.size, wb * wb
        negw2, sq = -w2, w2b[:, :m]
        u, q, r = buf[:P, :m], buf[P : P + R, :m], buf[P + R :, :m]
        np.copyto(sq, w2)
        np.subtract(M[:, :m], sq[:P], out=u)
        np.multiply(u, u, out=r)
        np.multiply(a4[:, :m], sq[:P], out=sq[:P])
        r += sq[:P]
        np.divide(1.0, r, out=r)
        u *= r
        if R:
            np.add(ar2[:, :m], w2, out=q)
            np.divide(1.0, q, out=q)
        Za = (ka @ buf[: P + R, :m]).reshape(len(ja), E, m)
        if direct:
            Za += da[:, :, None]
        Zb = (kb @ buf[P:, :m]).reshape(len(jb), E, m)
        Hb = H[:, start : start + m]
        if delays is None:
            _assemble(Za, Zb, ja, jb, wb, negw2, Hb.real, Hb.imag)
            continue
        hr, hi = parts[0, :, :m], parts[1, :, :m]
        _assemble(Za, Zb, ja, jb, wb, negw2, hr, hi)
        hr, hi = hr.reshape(-1, n_g, m), hi.reshape(-1, n_g, m)
        phase = delays[moving, None] * wb
        cs, sn = np.cos(phase), np.sin(phase)  # exp(-i phase) = cs - i sn
        re, im = hr[:, still].sum(axis=1), hi[:, still].sum(axis=1)  # exp(0) = 1
        re += np.einsum("ogm,gm->om", hr[:, moving], cs)
        re += np.einsum("ogm,gm->om", hi[:, moving], sn)
        im += np.einsum("ogm,gm->om", hi[:, moving], cs)
        im -= np.einsum("ogm,gm->om", hr[:, moving], sn)
        Hb.real, Hb.imag = re, im
    return H
