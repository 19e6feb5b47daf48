"""Longitudinal track profiles: a vertical irregularity z(s) along the track.

A :class:`Profile` holds sampled positions ``s`` [m] (strictly increasing) and
heights ``z`` [m]. Following the seed chapter (Section 5.4), ``z`` is the vertical
track irregularity, positive downwards. Profiles come from
:func:`railctl.track.realize` (synthetic) or from measured CSV files
(:func:`load_profile`), and are consumed by time simulation through
:meth:`Profile.at`.

The CSV reader :func:`read_numeric_columns` is shared with
:meth:`railctl.track.TabulatedSpectrum.from_csv`.
"""

from __future__ import annotations

import math
import os
import warnings
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline, PPoly

from railctl.errors import ParameterError, check_positive
from railctl.track.units import UnitWarning, check_str_choice

__all__ = [
    "Profile",
    "load_profile",
    "read_numeric_columns",
    "check_columns",
    "MM_RMS_LIMIT",
    "MM_PEAK_LIMIT",
]

_HEIGHT_UNITS = {"m": 1.0, "mm": 1e-3}
_MIN_POINTS = 4

MM_RMS_LIMIT = 0.05
"""R.m.s. height [m] above which :func:`load_profile` warns that heights read as
metres look like millimetres. Measured vertical irregularities have r.m.s.
values of a few millimetres (EN 13848-5 sets its alert limits for the standard
deviation of longitudinal level at a few mm); 50 mm is ten times the worst
of them."""

MM_PEAK_LIMIT = 0.2
"""Largest height magnitude [m] that :func:`load_profile` accepts as metres
without a :class:`~railctl.track.units.UnitWarning`: isolated defects of
longitudinal level are tens of millimetres (EN 13848-5), not 0.2 m."""


def _checked_samples(name: str, values) -> np.ndarray:
    """Return ``values`` as a read-only 1-D float array of finite numbers."""
    try:
        if np.iscomplexobj(values):
            raise TypeError("complex")
        arr = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, values, "must be a 1-D array of real numbers") from None
    if arr.ndim != 1:
        raise ParameterError(name, values, "must be a 1-D array of real numbers")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        i = int(bad[0])
        raise ParameterError(
            name, values, f"must be finite everywhere; first bad index {i} ({name}[{i}] = {arr[i]})"
        )
    arr.setflags(write=False)
    return arr


class Profile:
    """A sampled longitudinal track profile z(s).

    Immutable: the arrays are read-only and attributes cannot be reassigned.

    Parameters
    ----------
    s : array_like
        Positions along the track, strictly increasing, at least 4. [m]
    z : array_like
        Vertical irregularity at ``s``, positive downwards (seed chapter,
        Section 5.4), same length as ``s``. [m]
    name : str, optional
        Label, e.g. the spectrum or file it came from.

    Raises
    ------
    ParameterError
        If ``s`` or ``z`` is not a finite 1-D array, the lengths differ, there
        are fewer than 4 samples, or ``s`` is not strictly increasing; the
        message names the array and the first bad index.

    Notes
    -----
    :meth:`at` interpolates with a cubic spline through all samples
    (``scipy.interpolate.CubicSpline``, "not-a-knot" end conditions): heights,
    slopes and curvatures are continuous, and the spline reproduces the samples
    exactly. It is built on first use and cached.
    """

    __slots__ = ("_s", "_z", "_name", "_spline", "_stack")

    def __init__(self, s, z, name: str = ""):
        s_arr = _checked_samples("s", s)
        z_arr = _checked_samples("z", z)
        if s_arr.size < _MIN_POINTS:
            raise ParameterError("s", s, f"needs at least {_MIN_POINTS} samples, got {s_arr.size}")
        if z_arr.size != s_arr.size:
            raise ParameterError(
                "z", z, f"must have the same length as s ({s_arr.size}), got {z_arr.size}"
            )
        bad = np.flatnonzero(np.diff(s_arr) <= 0.0)
        if bad.size:
            i = int(bad[0]) + 1
            raise ParameterError(
                "s",
                s,
                f"must be strictly increasing; first bad index {i} "
                f"(s[{i}] = {s_arr[i]} <= s[{i - 1}] = {s_arr[i - 1]})",
            )
        object.__setattr__(self, "_s", s_arr)
        object.__setattr__(self, "_z", z_arr)
        object.__setattr__(self, "_name", str(name))
        object.__setattr__(self, "_spline", None)
        object.__setattr__(self, "_stack", None)

    def __setattr__(self, key, value):
        raise AttributeError(f"Profile is immutable; cannot set {key!r}")

    def __delattr__(self, key):
        raise AttributeError(f"Profile is immutable; cannot delete {key!r}")

    @property
    def s(self) -> np.ndarray:
        """Positions along the track (read-only). [m]"""
        return self._s

    @property
    def z(self) -> np.ndarray:
        """Vertical irregularity, positive downwards (read-only). [m]"""
        return self._z

    @property
    def name(self) -> str:
        """Label of the profile."""
        return self._name

    @property
    def length(self) -> float:
        """Covered length ``s[-1] - s[0]``. [m]"""
        return float(self._s[-1] - self._s[0])

    @property
    def ds(self) -> float:
        """Mean sample spacing ``length / (len(s) - 1)``. [m]"""
        return self.length / (self._s.size - 1)

    def __len__(self) -> int:
        return int(self._s.size)

    def __eq__(self, other):
        if not isinstance(other, Profile):
            return NotImplemented
        return (
            self._name == other._name
            and np.array_equal(self._s, other._s)
            and np.array_equal(self._z, other._z)
        )

    __hash__ = None

    def __reduce__(self):
        return (type(self), (self._s, self._z, self._name))

    def __repr__(self) -> str:
        return (
            f"Profile(name={self._name!r}, n={self._s.size}, s=[{self._s[0]:g}, "
            f"{self._s[-1]:g}] m, ds={self.ds:.4g} m, rms={float(np.std(self._z)):.3g} m)"
        )

    def _get_spline(self) -> CubicSpline:
        if self._spline is None:
            object.__setattr__(self, "_spline", CubicSpline(self._s, self._z))
        return self._spline

    def _get_stack(self) -> PPoly:
        """The spline and its first two derivatives as one piecewise polynomial with
        three values per point: one interval search gives all three (``PPoly``
        evaluates trailing dimensions together). Built on first use, cached."""
        if self._stack is None:
            spline = self._get_spline()
            c = np.zeros(spline.c.shape + (3,))
            c[..., 0] = spline.c
            c[1:, :, 1] = spline.derivative(1).c  # degree 2, leading zero row
            c[2:, :, 2] = spline.derivative(2).c  # degree 1
            object.__setattr__(self, "_stack", PPoly(c, spline.x))
        return self._stack

    def at(self, s_query, derivative: int = 0):
        """Interpolated height, slope or curvature at arbitrary positions.

        Parameters
        ----------
        s_query : float or array_like
            Positions inside ``[s[0], s[-1]]``. [m] A tolerance of 1e-9 of the
            profile length absorbs rounding at the ends.
        derivative : {0, 1, 2}
            0: height z [m]; 1: slope dz/ds [m/m]; 2: curvature d2z/ds2 [1/m].

        Returns
        -------
        float or numpy.ndarray
            Same shape as ``s_query``.

        Raises
        ------
        ParameterError
            For non-finite positions, positions outside the profile range (the
            message names the range), or another ``derivative``.

        Notes
        -----
        Cubic spline through all samples (``scipy.interpolate.CubicSpline`` with
        "not-a-knot" ends), built once on the first call and cached.
        """
        if (
            isinstance(derivative, (bool, np.bool_))
            or not isinstance(derivative, (int, np.integer))
            or derivative not in (0, 1, 2)
        ):
            raise ParameterError("derivative", derivative, "must be one of 0, 1, 2 (an integer)")
        q = self._inside(s_query)
        # the slope and curvature from the stacked polynomial: bit-identical to derivatives()
        out = self._get_spline()(q) if derivative == 0 else self._get_stack()(q)[..., derivative]
        return float(out) if out.ndim == 0 else out

    def derivatives(self, s_query) -> tuple:
        """Height, slope and curvature at once (one range check for all three).

        Parameters
        ----------
        s_query : array_like
            Positions inside ``[s[0], s[-1]]``, as for :meth:`at`. [m]

        Returns
        -------
        tuple of numpy.ndarray
            ``(z, dz/ds, d2z/ds2)`` [m, m/m, 1/m], each shaped like ``s_query``
            and equal to :meth:`at` with ``derivative=0, 1, 2``.
        """
        out = self._get_stack()(self._inside(s_query))
        return out[..., 0], out[..., 1], out[..., 2]

    def channels(self, s_query, speed) -> np.ndarray:
        """Track input channels ``(z, v dz/ds, v^2 d2z/ds2)`` at speed ``v`` (Eq. 5-2a-c).

        The irregularity, its time rate and its time acceleration seen by a
        wheelset passing ``s_query`` at constant speed (``d/dt = v d/ds``), from one
        interval search per point.

        Parameters
        ----------
        s_query : array_like
            Positions inside ``[s[0], s[-1]]``, as for :meth:`at`. [m]
        speed : float
            Speed, > 0. [m/s]

        Returns
        -------
        numpy.ndarray
            Shape ``s_query.shape + (3,)``: [m], [m/s], [m/s^2].
        """
        v = check_positive("speed", speed)
        q, span = self._inside_range(s_query)
        stack = self._get_stack()
        if span is None:
            return np.zeros(q.shape + (3,))
        # only the intervals the positions reach are scaled (a short run on a long profile)
        x = stack.x
        i0 = max(int(np.searchsorted(x, span[0], side="right")) - 1, 0)
        i1 = min(int(np.searchsorted(x, span[1], side="right")) - 1, x.size - 2)
        c = stack.c[:, i0 : i1 + 1] * np.array([1.0, v, v * v])
        return PPoly.construct_fast(c, x[i0 : i1 + 2])(q)

    def _inside(self, s_query) -> np.ndarray:
        """``s_query`` as finite floats inside the profile (clipped to its ends)."""
        return self._inside_range(s_query)[0]

    def _inside_range(self, s_query):
        """:meth:`_inside` and the clipped extremes of the positions (None if empty)."""
        try:
            if np.iscomplexobj(s_query):
                raise TypeError("complex")
            q = np.asarray(s_query, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError("s_query", s_query, "must be real numbers") from None
        if q.size == 0:
            return q, None
        q_lo, q_hi = float(q.min()), float(q.max())  # NaN and inf show in the extremes
        if not (math.isfinite(q_lo) and math.isfinite(q_hi)):
            raise ParameterError("s_query", s_query, "must be finite (no NaN or inf)")
        lo, hi = float(self._s[0]), float(self._s[-1])
        tol = 1e-9 * max(self.length, 1.0)
        if q_lo < lo - tol or q_hi > hi + tol:
            raise ParameterError(
                "s_query", s_query, f"must lie inside the profile range [{lo:g}, {hi:g}] m"
            )
        span = (max(q_lo, lo), min(q_hi, hi))
        return (np.clip(q, lo, hi) if q_lo < lo or q_hi > hi else q), span

    def to_csv(self, path) -> None:
        """Write the profile as CSV: a comment with the name, a header
        ``s_m,z_m`` and one row per sample at full double precision. [m]

        Parameters
        ----------
        path : str or path-like
            File to write (replaced if it exists), UTF-8.

        Raises
        ------
        ParameterError
            If ``path`` is not a file name or cannot be written.
        """
        path = _as_path(path)
        try:
            with path.open("w", encoding="utf-8") as fh:
                fh.write(f"# name: {self._name}\n")
                fh.write("s_m,z_m\n")
                for si, zi in zip(self._s, self._z):
                    fh.write(f"{float(si)!r},{float(zi)!r}\n")
        except OSError as exc:
            raise ParameterError("path", str(path), f"cannot be written ({exc.strerror})") from None

    @classmethod
    def from_csv(cls, path, **kwargs) -> "Profile":
        """Read a profile from CSV; see :func:`load_profile` for the options.

        Parameters
        ----------
        path : str or path-like
            Text file with one sample per line.
        **kwargs
            ``position_column``, ``height_column``, ``delimiter``, ``height_unit``
            of :func:`load_profile`.

        Returns
        -------
        Profile
        """
        return load_profile(path, **kwargs)


def _as_path(path) -> Path:
    if isinstance(path, (bytes, bytearray)) or not isinstance(path, (str, os.PathLike)):
        raise ParameterError("path", path, "must be a file name (str or path-like)")
    return Path(path)


def check_columns(**columns) -> None:
    """Check 0-based column indices: integers >= 0, all different.

    Parameters
    ----------
    **columns : int
        Column indices by parameter name, e.g. ``position_column=0``.

    Raises
    ------
    ParameterError
        Naming the first bad parameter.
    """
    seen = {}
    for label, col in columns.items():
        if isinstance(col, (bool, np.bool_)) or not isinstance(col, (int, np.integer)) or col < 0:
            raise ParameterError(label, col, "must be an integer >= 0 (a 0-based column index)")
        if int(col) in seen:
            raise ParameterError(
                label,
                col,
                f"must differ from {seen[int(col)]} = {col} (the two would read the same column)",
            )
        seen[int(col)] = label


def _read_text(path: Path) -> str:
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ParameterError("path", str(path), f"cannot be read ({exc.strerror})") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise ParameterError(
            "path",
            str(path),
            f"is not UTF-8 text: byte 0x{data[exc.start]:02x} on line {line} "
            "cannot be decoded; save the file as UTF-8 (plain ASCII numbers are UTF-8)",
            path=f"{path.name}: line {line}",
        ) from None


def _split(line: str, delimiter):
    if delimiter is None:
        for cand in (",", ";", "\t"):
            if cand in line:
                return [c.strip() for c in line.split(cand)]
        return line.split()
    return [c.strip() for c in line.split(delimiter)]


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_numeric_columns(path, columns, *, delimiter=None, names=None):
    """Read numeric columns from a delimited text file.

    Lines are split on ``delimiter`` (``None``: a comma, semicolon or tab if the
    line contains one, else whitespace). Everything after ``#`` is a comment;
    blank lines are skipped. Lines before the first data line that hold any
    non-numeric cell are headers; from the first all-numeric line on, every
    line must be data.

    Parameters
    ----------
    path : str or path-like
        File to read.
    columns : sequence of int
        0-based column indices to return.
    delimiter : str or None
        Cell separator.
    names : sequence of str, optional
        Names of the columns for messages (default ``column <i+1>``).

    Returns
    -------
    values : numpy.ndarray, shape (rows, len(columns))
    lines : numpy.ndarray of int
        1-based line number of each row in the file.
    meta : dict
        ``"name: value"`` pairs found in comment lines before the data.

    Raises
    ------
    ParameterError
        If the file cannot be read or is not UTF-8 text, a line lacks a column,
        a cell is not a number, or a value is NaN/inf; the message names the
        file and the 1-based line number.
    """
    path = _as_path(path)
    if delimiter is not None and (not isinstance(delimiter, str) or not delimiter):
        raise ParameterError("delimiter", delimiter, "must be None (detect) or a non-empty string")
    names = list(names) if names is not None else [f"column {c + 1}" for c in columns]
    text = _read_text(path)
    rows, lines, meta = [], [], {}
    for lineno, raw in enumerate(text.splitlines(), start=1):
        body, _, comment = raw.partition("#")
        if not rows and ":" in comment and not body.strip():
            key, _, val = comment.partition(":")
            meta.setdefault(key.strip(), val.strip())
        if not body.strip():
            continue
        cells = _split(body, delimiter)
        if not rows and not all(_is_number(c) for c in cells if c):
            continue  # a header line (it holds text) before the data
        rows.append(_parse_row(path, lineno, cells, columns, names))
        lines.append(lineno)
    values = np.array(rows, dtype=float).reshape(len(rows), len(columns))
    return values, np.array(lines, dtype=int), meta


def _parse_row(path: Path, lineno: int, cells, columns, names):
    where = f"{path.name}: line {lineno}"
    row = []
    for c, label in zip(columns, names):
        if c >= len(cells):
            raise ParameterError(
                label,
                cells,
                f"column {c + 1} is missing: the line has {len(cells)} column(s)",
                path=f"{where}, {label}",
            )
        try:
            value = float(cells[c])
        except ValueError:
            raise ParameterError(
                label, cells[c], "must be a number", path=f"{where}, {label}"
            ) from None
        if not math.isfinite(value):
            raise ParameterError(
                label, cells[c], "must be finite (no NaN or inf)", path=f"{where}, {label}"
            )
        row.append(value)
    return row


def _check_rows(path: Path, s: np.ndarray, lines: np.ndarray) -> None:
    """At least 4 data rows, positions strictly increasing; errors name file and line."""
    if len(s) < _MIN_POINTS:
        if not len(lines):
            raise ParameterError(
                "rows",
                0,
                f"need at least {_MIN_POINTS} data rows; the file has "
                "none (only headers, comments or blank lines)",
                path=path.name,
            )
        last = int(lines[-1])
        raise ParameterError(
            "rows",
            len(s),
            f"need at least {_MIN_POINTS} data rows (the data end on line {last})",
            path=f"{path.name}: line {last}, data rows",
        )
    bad = np.flatnonzero(np.diff(s) <= 0.0)
    if bad.size:
        i = int(bad[0]) + 1
        raise ParameterError(
            "position",
            float(s[i]),
            f"positions must be strictly increasing (previous row, line "
            f"{lines[i - 1]}, has {float(s[i - 1])!r})",
            path=f"{path.name}: line {lines[i]}, position",
        )


def _warn_if_millimetres(path: Path, z: np.ndarray) -> None:
    rms, peak = float(np.sqrt(np.mean(z * z))), float(np.max(np.abs(z)))
    if rms > MM_RMS_LIMIT or peak > MM_PEAK_LIMIT:
        warnings.warn(
            f"{path.name}: heights read as metres have r.m.s. {rms:.3g} m "
            f"and max |z| {peak:.3g} m, "
            f"far above track irregularities (limits {MM_RMS_LIMIT:g} m, {MM_PEAK_LIMIT:g} m); if "
            'the file is in millimetres, pass height_unit="mm"',
            UnitWarning,
            stacklevel=3,
        )


def load_profile(
    path,
    *,
    position_column: int = 0,
    height_column: int = 1,
    delimiter=None,
    height_unit: str = "m",
) -> Profile:
    """Read a measured or exported profile from a CSV file.

    Parameters
    ----------
    path : str or path-like
        Text file with one sample per line. Optional header line(s) (non-numeric)
        before the data, ``#`` comments and blank lines are allowed. A comment
        ``# name: ...`` before the data sets the profile name (default: file stem).
    position_column, height_column : int
        0-based columns of the position [m] and the height.
    delimiter : str or None
        Cell separator; ``None`` detects comma, semicolon, tab or whitespace.
    height_unit : {"m", "mm"}
        Unit of the height column; converted to metres.

    Returns
    -------
    Profile

    Raises
    ------
    ParameterError
        A file that cannot be read or is not UTF-8 text, missing columns,
        non-numeric cells, NaN/inf, positions not strictly increasing, or fewer
        than 4 data rows (the message names the file and the 1-based line
        number); equal ``position_column`` and ``height_column``; a bad
        ``delimiter`` or ``height_unit``.

    Warns
    -----
    UnitWarning
        With ``height_unit="m"``, when the heights look like millimetres
        (r.m.s. > :data:`MM_RMS_LIMIT` or max ``|z|`` > :data:`MM_PEAK_LIMIT`):
        pass ``height_unit="mm"`` if they are.
    """
    check_str_choice("height_unit", height_unit, tuple(_HEIGHT_UNITS))
    check_columns(position_column=position_column, height_column=height_column)
    path = _as_path(path)
    values, lines, meta = read_numeric_columns(
        path, (position_column, height_column), delimiter=delimiter, names=("position", "height")
    )
    _check_rows(path, values[:, 0], lines)
    s, z = values[:, 0], values[:, 1] * _HEIGHT_UNITS[height_unit]
    if height_unit == "m":
        _warn_if_millimetres(path, z)
    return Profile(s, z, name=meta.get("name", path.stem))
