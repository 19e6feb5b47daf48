"""Profiles (construction, interpolation, CSV files) and random realizations."""

import math
import warnings

import numpy as np
import pytest

import railctl.track as tr
from railctl.errors import ParameterError

# ---------------------------------------------------------------- Profile


def _cubic_profile():
    s = np.linspace(0.0, 10.0, 21)
    return tr.Profile(s, 1e-3 * (s**3 - 2 * s**2 + s - 4))


def test_profile_properties_and_immutability():
    p = tr.Profile([0.0, 0.5, 1.0, 2.0], [0.0, 1e-3, 2e-3, 0.0], name="p")
    assert p.length == 2.0 and p.ds == pytest.approx(2.0 / 3.0) and len(p) == 4
    assert p.name == "p" and "p" in repr(p)
    with pytest.raises(AttributeError):
        p.name = "q"
    with pytest.raises(ValueError):
        p.z[0] = 1.0  # read-only arrays


def test_spline_is_exact_for_a_cubic():
    # not-a-knot cubic spline reproduces a cubic polynomial exactly (round-off only)
    p = _cubic_profile()
    q = np.array([0.0, 0.37, 5.5, 9.99, 10.0])
    np.testing.assert_allclose(p.at(q), 1e-3 * (q**3 - 2 * q**2 + q - 4), rtol=1e-12)
    np.testing.assert_allclose(p.at(q, 1), 1e-3 * (3 * q**2 - 4 * q + 1), rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(p.at(q, derivative=2), 1e-3 * (6 * q - 4), rtol=1e-9, atol=1e-14)
    assert isinstance(p.at(3.0), float)
    np.testing.assert_array_equal(p.at(p.s), p.z)  # passes through the samples


def test_derivatives_equal_at_and_check_the_range():
    # one range check for the three: each row must be bit-identical to at()
    p = _cubic_profile()
    q = np.array([[0.0, 0.37, 5.5], [9.99, 10.0, 2.0]])
    z = p.derivatives(q)
    assert len(z) == 3 and all(zk.shape == (2, 3) for zk in z)
    for k in range(3):
        np.testing.assert_array_equal(z[k], p.at(q, derivative=k))
    with pytest.raises(ParameterError, match=r"range \[0, 10\]"):
        p.derivatives([1.0, 10.5])


def test_channels_are_the_time_derivatives_at_speed():
    # Eq. 5-2a-c: zt = z(s), zt_dot = v z'(s), zt_ddot = v^2 z''(s). Reference: the
    # cubic's exact derivatives (the not-a-knot spline reproduces a cubic exactly, so
    # 1e-12 relative covers rounding); the height column is bit-identical to at().
    p, v = _cubic_profile(), 55.0
    q = np.array([[0.0, 0.37, 5.5], [9.99, 10.0, 2.0]])
    ch = p.channels(q, v)
    assert ch.shape == (2, 3, 3)
    np.testing.assert_array_equal(ch[..., 0], p.at(q))
    np.testing.assert_allclose(ch[..., 1], v * 1e-3 * (3 * q**2 - 4 * q + 1), rtol=1e-12)
    np.testing.assert_allclose(ch[..., 2], v * v * 1e-3 * (6 * q - 4), rtol=1e-12)
    # positions over a few middle intervals only (the coefficients are sliced to them)
    mid = np.array([2.3, 2.5, 2.6])
    np.testing.assert_allclose(
        p.channels(mid, v)[:, 1], v * 1e-3 * (3 * mid**2 - 4 * mid + 1), rtol=1e-12
    )
    np.testing.assert_array_equal(p.channels(mid, v)[:, 0], p.at(mid))
    assert p.channels(np.zeros((0,)), v).shape == (0, 3)
    with pytest.raises(ParameterError, match="speed"):
        p.channels(q, 0.0)
    with pytest.raises(ParameterError, match=r"range \[0, 10\]"):
        p.channels([1.0, 10.5], v)


@pytest.mark.parametrize("q", [-0.1, 10.5, [1.0, 11.0]])
def test_query_outside_range(q):
    with pytest.raises(ParameterError, match=r"range \[0, 10\]"):
        _cubic_profile().at(q)


def test_query_bad_derivative_and_nan():
    with pytest.raises(ParameterError, match="derivative"):
        _cubic_profile().at(1.0, derivative=3)
    with pytest.raises(ParameterError, match="s_query"):
        _cubic_profile().at(float("nan"))


@pytest.mark.parametrize(
    "s, z, pattern",
    [
        ([0, 1, 1, 2], [0, 0, 0, 0], r"'s'.*first bad index 2"),
        ([0, 1, 3, 2], [0, 0, 0, 0], r"'s'.*first bad index 3"),
        ([0, 1, float("nan"), 2], [0, 0, 0, 0], r"'s'.*first bad index 2"),
        ([0, 1, 2, 3], [0, 0, float("inf"), 0], r"'z'.*first bad index 2"),
        ([0, 1, 2, 3], [0, 0, 0], r"'z'.*same length"),
        ([0, 1, 2], [0, 0, 0], r"'s'.*at least 4"),
        ([[0, 1], [2, 3]], [0, 0, 0, 0], r"'s'.*1-D"),
    ],
)
def test_profile_bad_arrays(s, z, pattern):
    with pytest.raises(ParameterError, match=pattern):
        tr.Profile(s, z)


# ---------------------------------------------------------------- CSV files


def test_csv_round_trip(tmp_path):
    p = tr.realize("seed_standard", 100.0, 0.25, rng=3)
    path = tmp_path / "profile.csv"
    p.to_csv(path)
    q = tr.load_profile(path)
    assert q == p  # full double precision (repr), name kept in a comment
    assert tr.Profile.from_csv(path) == p


def test_csv_options(tmp_path):
    path = tmp_path / "measured.txt"
    path.write_text(
        "# measured on line 7\nkm  s_m  z_mm\n\n"
        "0.0 0.0 1.5  # first\n0.0 0.5 -2.0\n0.0 1.0 0.5\n0.0 1.5 0.0\n"
    )
    p = tr.load_profile(path, position_column=1, height_column=2, height_unit="mm")
    np.testing.assert_allclose(p.z, [1.5e-3, -2e-3, 0.5e-3, 0.0], rtol=1e-15)
    assert p.name == "measured" and p.length == 1.5
    semi = tmp_path / "semi.csv"
    semi.write_text("s;z\n0;0.001\n1;0.002\n2;0.003\n3;0.004\n")
    assert tr.load_profile(semi, delimiter=";").z.tolist() == [0.001, 0.002, 0.003, 0.004]


@pytest.mark.parametrize(
    "text, line, pattern",
    [
        ("s,z\n0,0\n1,1\n1,2\n3,3\n", 4, "strictly increasing"),
        ("s,z\n0,0\n2,1\n1,2\n3,3\n", 4, "strictly increasing"),
        ("s,z\n0,0\n1\n2,2\n3,3\n", 3, "missing"),
        ("s,z\n0,0\n1,x\n2,2\n3,3\n", 3, "must be a number"),
        ("s,z\n0,0\n1,nan\n2,2\n3,3\n", 3, "finite"),
        ("s,z\n0,0\n1,1\n2,inf\n3,3\n", 4, "finite"),
        ("# c\ns,z\n0,0\n1,1\n2,2\n", 5, "at least 4"),
    ],
)
def test_csv_errors_name_file_and_line(tmp_path, text, line, pattern):
    path = tmp_path / "track.csv"
    path.write_text(text)
    with pytest.raises(ParameterError, match=rf"track\.csv: line {line}\b.*{pattern}"):
        tr.load_profile(path)


def test_csv_missing_file_and_bad_options(tmp_path):
    with pytest.raises(ParameterError, match="cannot be read"):
        tr.load_profile(tmp_path / "nope.csv")
    path = tmp_path / "ok.csv"
    path.write_text("0,0\n1,1\n2,2\n3,3\n")
    with pytest.raises(ParameterError, match="height_unit"):
        tr.load_profile(path, height_unit="cm")
    with pytest.raises(ParameterError, match="height_column"):
        tr.load_profile(path, height_column=-1)


# ---------------------------------------------------------------- realize


def test_realize_reproducible():
    a = tr.realize("ore_low", 500.0, 0.25, rng=42)
    b = tr.realize(tr.ore_b176("low"), 500.0, 0.25, rng=np.random.default_rng(42))
    c = tr.realize("ore_low", 500.0, 0.25, rng=43)
    np.testing.assert_array_equal(a.z, b.z)
    assert not np.array_equal(a.z, c.z)
    assert a.name == "ore_low" and a.s[-1] == 500.0 and a.ds == 0.25
    assert len(tr.realize("seed_standard", 50.0, 0.25).z) == 201  # rng=None: fresh generator


# Welch PSD and the statistics of Gaussian realizations: tests/test_track_gaussian.py


@pytest.mark.parametrize("name", ["seed_standard", "ore_high", "fra3", "chinese_hs"])
def test_realize_fixed_variance(name):
    # amplitudes="fixed" carries the exact bin integrals, so over a full FFT period
    # the sample variance equals the band-limited variance; a 20 km window of a
    # ~20 km period deviates by well under 1 % (observed); tolerance 3 %. (Gaussian
    # amplitudes scatter by design: tests/test_track_gaussian.py.)
    spec = tr.get_track(name)
    p = tr.realize(spec, 20000.0, 0.25, rng=7, amplitudes="fixed")
    assert np.var(p.z) == pytest.approx(spec.variance((1.0, 200.0)), rel=0.03)


def test_realize_band_limits_content():
    # band (5, 50) m: no energy outside 2 pi/50 .. 2 pi/5 rad/m beyond round-off
    p = tr.realize("seed_standard", 4000.0, 0.5, rng=1, band=(5.0, 50.0))
    spec = np.abs(np.fft.rfft(p.z - p.z.mean())) ** 2
    Om = 2 * math.pi * np.fft.rfftfreq(len(p.z), 0.5)
    outside = (Om < 0.5 * 2 * math.pi / 50) | (Om > 2.0 * 2 * math.pi / 5)
    assert spec[outside].sum() < 1e-3 * spec.sum()


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        ({"length": 0.0}, "length"),
        ({"length": -5.0}, "length"),
        ({"length": 0.5}, "length"),
        ({"ds": 0.0}, "ds"),
        ({"ds": 0.5}, "Nyquist"),
        ({"ds": float("nan")}, "ds"),
        ({"band": (200.0, 1.0)}, "band"),
        ({"band": (0.0, 200.0)}, "band"),
        ({"band": (1.0, float("inf"))}, "band"),
        ({"rng": "seed"}, "rng"),
        ({"rng": -1}, "rng"),
        ({"track": "fra9"}, "must be one of"),
    ],
)
def test_realize_bad_input(kwargs, pattern):
    args = {"track": "fra1", "length": 100.0, "ds": 0.25, "rng": 0, **kwargs}
    track = args.pop("track")
    with pytest.raises(ParameterError, match=pattern):
        tr.realize(track, **args)


# ---------------------------------------------------------------- bad input


def test_realize_band_checks_the_fft_size_not_only_the_length():
    # band (1, 1e9) m: the FFT period must be >= 8 x 1e9 m = 3.2e10 samples at 0.25 m
    # (119 GiB before this check); refused before any allocation, naming the band
    with pytest.raises(ParameterError, match=r"'band'.*8 x 1e\+09 m = 3.2e\+10 samples"):
        tr.realize(tr.fra(4), 100.0, 0.25, band=(1.0, 1e9))
    # just above the limit 8 longest / ds = MAX_SAMPLES (longest = 625 km at 0.25 m)
    longest = tr.MAX_SAMPLES * 0.25 / 8  # 625 km
    with pytest.raises(ParameterError, match="'band'"):
        tr.realize("seed_standard", 10.0, 0.25, band=(1.0, longest * (1 + 1e-9)))


@pytest.mark.parametrize("length, ds", [(100.0, 1e-310), (1e308, 1e-3), (1e9, 0.01)])
def test_realize_huge_sample_counts_are_parameter_errors(length, ds):
    # length / ds overflows to inf (first two) or exceeds MAX_SAMPLES: no OverflowError
    with pytest.raises(ParameterError, match="'length'.*samples"):
        tr.realize("seed_standard", length, ds)


def test_realize_names_its_track_parameter():
    with pytest.raises(ParameterError, match="parameter 'track'"):
        tr.realize(object(), 100.0, 0.25)


def test_non_utf8_csv_names_the_file_and_line(tmp_path):
    # Latin-1 e-acute (0xe9) in the header of line 1: not UTF-8
    path = tmp_path / "latin1.csv"
    path.write_bytes(b"s,z\n0,0\n1,1e-3 # mesur\xe9\n2,2e-3\n3,0\n")
    with pytest.raises(ParameterError, match=r"latin1\.csv: line 3 .*not UTF-8.*0xe9"):
        tr.load_profile(path)
    with pytest.raises(ParameterError, match=r"latin1\.csv: line 3 .*not UTF-8"):
        tr.TabulatedSpectrum.from_csv(path)


def test_heights_that_look_like_millimetres_warn(tmp_path):
    # a measured profile in mm (r.m.s. ~2 "m" read as metres): UnitWarning naming the
    # file and advising height_unit="mm"; the same file with height_unit="mm" is quiet
    path = tmp_path / "mm.csv"
    path.write_text("s,z\n0,1.5\n1,-2.0\n2,3.0\n3,0.5\n")
    with pytest.warns(tr.UnitWarning, match=r'mm\.csv.*height_unit="mm"'):
        p = tr.load_profile(path)
    assert p.z[2] == 3.0  # warned, not changed
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert tr.load_profile(path, height_unit="mm").z[2] == pytest.approx(3e-3, rel=1e-15)
    assert issubclass(tr.UnitWarning, UserWarning)


def _alternating(amplitude, n=100):
    return [amplitude * (-1) ** i for i in range(n)]


@pytest.mark.parametrize(
    "z, warns",
    [
        (_alternating(0.04), False),  # r.m.s. = peak = 0.04 m: plausible metres
        (_alternating(0.06), True),  # r.m.s. 0.06 m > MM_RMS_LIMIT = 0.05 m
        ([0.0] * 99 + [0.21], True),  # peak 0.21 m > MM_PEAK_LIMIT = 0.2 m, r.m.s. 0.021 m
        ([0.0] * 99 + [0.19], False),  # peak 0.19 m, r.m.s. 0.019 m: both below
    ],
)
def test_millimetre_thresholds(tmp_path, z, warns):
    # each limit alone triggers the warning (hand-computed r.m.s. and peak above)
    path = tmp_path / "p.csv"
    path.write_text("".join(f"{i},{v!r}\n" for i, v in enumerate(z)))
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        tr.load_profile(path)
    assert any(issubclass(w.category, tr.UnitWarning) for w in rec) == warns


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        ({"height_column": 0}, r"'height_column' = 0: must differ from position_column"),
        ({"position_column": 1}, r"'height_column' = 1: must differ from position_column"),
        ({"position_column": True}, "'position_column'"),
        ({"height_column": 1.0}, "'height_column'"),
        ({"delimiter": ""}, "'delimiter'"),
        ({"delimiter": 5}, "'delimiter'"),
        ({"height_unit": np.array(["m"])}, "'height_unit'"),
        ({"height_unit": "cm"}, "'height_unit'"),
    ],
)
def test_load_profile_bad_options(tmp_path, kwargs, pattern):
    path = tmp_path / "ok.csv"
    path.write_text("0,0\n1,1e-3\n2,2e-3\n3,0\n")
    with pytest.raises(ParameterError, match=pattern):
        tr.load_profile(path, **kwargs)


@pytest.mark.parametrize("path", [None, 5, b"track.csv"])
def test_load_profile_path_must_be_a_file_name(path):
    with pytest.raises(ParameterError, match="'path'"):
        tr.load_profile(path)


def test_file_with_no_data_rows(tmp_path):
    path = tmp_path / "empty.csv"
    path.write_text("# name: x\ns,z\n\n")
    with pytest.raises(ParameterError, match=r"empty\.csv.*has none"):
        tr.load_profile(path)


def test_to_csv_unwritable_path(tmp_path):
    with pytest.raises(ParameterError, match="cannot be written"):
        _cubic_profile().to_csv(tmp_path)  # a directory


@pytest.mark.parametrize("derivative", [True, 1.0, "1", np.array([1, 2]), None])
def test_at_derivative_must_be_an_integer(derivative):
    with pytest.raises(ParameterError, match="derivative"):
        _cubic_profile().at(1.0, derivative=derivative)


def test_profile_rejects_complex_heights():
    # numpy would drop the imaginary part with only a warning
    with pytest.raises(ParameterError, match="'z'"):
        tr.Profile([0, 1, 2, 3], np.array([0, 1j, 0, 0]))


def test_at_rejects_complex_positions():
    with pytest.raises(ParameterError, match="s_query"):
        _cubic_profile().at(np.array([1.0 + 1.0j]))
