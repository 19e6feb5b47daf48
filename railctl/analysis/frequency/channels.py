"""The track input channels of a vehicle per unit irregularity (Eq. 5-2a-c).

A vehicle's inputs are three channels per wheelset, ``zt_i``, ``zt_i_dot`` and
``zt_i_ddot`` (input order ``zt1, zt1_dot, ..., ztN_dot, zt1_ddot, ...,
ztN_ddot``). Per unit irregularity under the leading wheelset, wheelset ``i``
sees it ``a_i / v`` later, and the rate and acceleration channels are ``i w``
and ``(i w)^2`` times the displacement: :func:`track_channels` gives those
delays and powers, :func:`channel_weights` the weights
``exp(-i w a_i / v) (i w)^k``, :func:`combine_wheelsets` the combined response
from a per-channel FRF.
"""

from __future__ import annotations

import numpy as np

from railctl.analysis.frequency.kernel import delay_weights
from railctl.errors import ParameterError, check_positive

__all__ = ["channel_weights", "track_channels", "combine_wheelsets"]


def channel_weights(omega, distances, speed, n_wheelsets) -> np.ndarray:
    """Weights of the track input channels per unit irregularity (Eq. 5-2a-c).

    Parameters
    ----------
    omega : array_like
        Circular frequencies. [rad/s]
    distances : array_like, shape (n_wheelsets,)
        Distance ``a_i`` of each wheelset behind the leading one. [m]
    speed : float or None
        Vehicle speed; may be None only if every ``a_i`` is 0. [m/s]
    n_wheelsets : int

    Returns
    -------
    ndarray of complex, shape (n_omega, 3 n_wheelsets)
        In the input order ``zt1, zt1_dot, ..., ztN_dot, zt1_ddot, ..., ztN_ddot``:
        ``exp(-i w a_i / v) * (1, i w, (i w)^2)``.
    """
    w = np.asarray(omega, dtype=float).reshape(-1)
    return delay_weights(*track_channels(distances, speed, n_wheelsets), w).T


def track_channels(distances, speed, n_wheelsets):
    """Delay and derivative order of each track input channel (Eq. 5-2a-c).

    Parameters
    ----------
    distances, speed, n_wheelsets
        As for :func:`channel_weights`.

    Returns
    -------
    delays : ndarray, shape (3 n_wheelsets,)
        ``a_i / v`` of the channel's wheelset. [s]
    powers : ndarray of int, shape (3 n_wheelsets,)
        0, 1, 2 for ``zt_i``, ``zt_i_dot``, ``zt_i_ddot``; input order as
        :func:`channel_weights`.
    """
    a = np.asarray(distances, dtype=float).reshape(-1)
    if a.size != n_wheelsets:
        raise ParameterError(
            "distances", a.tolist(), f"must have {n_wheelsets} entries (one per wheelset)"
        )
    if speed is None and (a != 0).any():
        raise ParameterError("speed", None, "is required (> 0, m/s) when the wheelsets are apart")
    tau = a / check_positive("speed", speed) if speed is not None else a
    delays = np.concatenate([np.repeat(tau, 2), tau])
    powers = np.concatenate([np.tile([0, 1], n_wheelsets), np.full(n_wheelsets, 2)])
    return delays, powers


def combine_wheelsets(H_raw, omega, distances, speed, n_wheelsets) -> np.ndarray:
    """Response per unit irregularity from the per-channel FRF (Eq. 5-2b,c, exact delays).

    ``H(w) = sum_i exp(-i w a_i / v) [H_zt_i + (i w) H_zt_i_dot + (i w)^2 H_zt_i_ddot]``

    Parameters
    ----------
    H_raw : array_like of complex, shape (n_omega, n_out, 3 n_wheelsets)
        FRF of the track channels, inputs in the order of ``VehicleModel.inputs``.
    omega, distances, speed, n_wheelsets
        As for :func:`channel_weights`.

    Returns
    -------
    ndarray of complex, shape (n_omega, n_out)
    """
    H_raw = np.asarray(H_raw)
    w = np.asarray(omega, dtype=float).reshape(-1)
    if H_raw.ndim != 3 or H_raw.shape[0] != w.size or H_raw.shape[2] != 3 * n_wheelsets:
        raise ParameterError(
            "H_raw",
            H_raw.shape,
            f"must have shape (n_omega={w.size}, n_out, "
            f"{3 * n_wheelsets}) (3 track channels per wheelset)",
        )
    return np.einsum("woi,wi->wo", H_raw, channel_weights(w, distances, speed, n_wheelsets))
