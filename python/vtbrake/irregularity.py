"""Random vertical rail irregularity: the spectra of vtbrake.h and the
random-phase generator.

Spectra (``spectrum`` is a name, a :class:`vtbrake.Spectrum` or an int):
"german_low", "german_high" (German high-speed, low / high interference),
"fra_1" .. "fra_6" (US FRA track classes), "short_wave" (Sato).  Each is a
one-sided PSD S(W), m^2/(rad/m), of the spatial angular frequency W =
2 pi / wavelength (rad/m), normalised so that the profile's variance is the
integral of S over W from 0 to infinity.

These functions are pure and thread-safe.  Example::

    import numpy as np, vtbrake
    x = np.arange(0.0, 2000.0, 0.05)
    r = vtbrake.irregularity_generate("german_low", 1.0, 80.0, x0=0.0, dx=0.05,
                                      n=x.size, seed=42)
    track = vtbrake.Track("long", length=2400.0, irregularity=(x, r))
"""

import math
from ctypes import byref, c_double

from . import _arrays
from ._errors import make_error
from ._keys import Spectrum, resolve
from ._lib import L

__all__ = ["spectrum_psd", "spectrum_variance", "spectrum_rms", "irregularity_generate"]


def _spectrum(spectrum):
    return resolve(Spectrum, spectrum, "spectrum")


def _name(sp):
    return sp.name.lower() if isinstance(sp, Spectrum) else str(sp)


def spectrum_psd(spectrum, W):
    """One-sided PSD S(W), m^2/(rad/m), at spatial angular frequency W
    (rad/m, finite and > 0).  W may be a number (returns a float) or a
    sequence / numpy array (returns a numpy array)."""
    sp = _spectrum(spectrum)
    scalar = _arrays.is_number(W)
    n, _, values = _arrays.as_c_array([W] if scalar else W, "W")
    out = _arrays.OutArray(n)
    s_val = c_double()
    for i in range(n):
        w = float(values[i])
        s = L.vtb_spectrum_psd(sp, w, byref(s_val))
        if s != 0:
            raise make_error(s, "spectrum %s, W = %r rad/m (W must be finite and > 0)"
                             % (_name(sp), w), "vtb_spectrum_psd")
        out.ptr[i] = s_val.value
    res = out.result()
    return float(res[0]) if scalar else res


def spectrum_variance(spectrum, wavelength_min, wavelength_max):
    """Exact variance, m^2, of a spectrum over the wavelength window
    [wavelength_min, wavelength_max] (m, 0 < min < max): the RMS of
    irregularity_generate() over the same window is its square root."""
    sp = _spectrum(spectrum)
    v = c_double()
    s = L.vtb_spectrum_variance(sp, _arrays.real(wavelength_min, "wavelength_min"),
                                _arrays.real(wavelength_max, "wavelength_max"), byref(v))
    if s != 0:
        raise make_error(s, "spectrum %s, wavelengths %r .. %r m (need finite 0 < min < max)"
                         % (_name(sp), wavelength_min, wavelength_max), "vtb_spectrum_variance")
    return v.value


def spectrum_rms(spectrum, wavelength_min, wavelength_max):
    """sqrt(spectrum_variance(...)), m."""
    return math.sqrt(spectrum_variance(spectrum, wavelength_min, wavelength_max))


def irregularity_generate(spectrum, wavelength_min, wavelength_max, x0, dx, n, seed=0, *,
                          return_x=False):
    """A random vertical profile r[i] = r(x0 + i dx), m, i = 0..n-1, of a
    spectrum over a wavelength window (m), by the random-phase harmonic
    series of vtbrake.h (same arguments, same values; another seed, another
    profile; a later call at x0 + k dx continues an earlier one).

    dx (m) finite and > 0 (take dx <= wavelength_min / 10 to interpolate the
    samples linearly, as Track.set_irregularity does), n >= 1, seed an
    unsigned 64-bit int.  Returns a numpy array, or
    (x, r) with return_x=True.
    """
    sp = _spectrum(spectrum)
    n = int(n)
    if n < 1:
        raise ValueError("irregularity_generate: n must be >= 1, got %d" % n)
    seed = int(seed)
    if not 0 <= seed < 2**64:
        raise ValueError("irregularity_generate: seed must be in [0, 2**64), got %d" % seed)
    out = _arrays.OutArray(n)
    r = _arrays.real
    s = L.vtb_irregularity_generate(sp, r(wavelength_min, "wavelength_min"),
                                    r(wavelength_max, "wavelength_max"), r(x0, "x0"),
                                    r(dx, "dx"), n, seed, out.ptr)
    if s != 0:
        raise make_error(s, "spectrum %s, wavelengths %r .. %r m, x0 = %r m, dx = %r m, n = %d "
                         "(need finite 0 < min < max, dx > 0)"
                         % (_name(sp), wavelength_min, wavelength_max, x0, dx, n),
                         "vtb_irregularity_generate")
    r = out.result()
    if not return_x:
        return r
    x0, dx = float(x0), float(dx)
    x = _arrays.to_array([x0 + i * dx for i in range(n)])
    return x, r
