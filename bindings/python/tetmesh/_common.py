"""Errors, the checked array conversions and the handle base class of the binding."""

import ctypes
import numbers

import numpy as np

from . import _lib
from ._lib import lib


class Error(RuntimeError):
    """A failed tetmesh call: .status (negative tetmesh_status), .status_name, .message.

    .message is tetmesh_last_error(), naming the C function and the offending argument.
    """

    def __init__(self, status, message):
        self.status = int(status)
        self.status_name = lib.tetmesh_status_string(self.status).decode()
        self.message = message
        super().__init__("%s (%s, status %d)" % (message, self.status_name, self.status))


def _check(status):
    """Returns a status >= 0, raises Error for < 0 with the thread's last error message."""
    if status < 0:
        # Read the message right away: it is only valid until the next failing call.
        raise Error(status, lib.tetmesh_last_error().decode(errors="replace"))
    return status


def version():
    """Version of the loaded library as a string, e.g. "0.2.0" (tetmesh.__version__ is the
    package's)."""
    v = lib.tetmesh_version()
    return "%d.%d.%d" % (v // 10000, v // 100 % 100, v % 100)


def version_compatible(header_version=None):
    """True when the loaded library can serve this binding (or a program built against
    header_version, a TETMESH_VERSION_NUMBER): same major, same minor while major is 0, and
    the library not older."""
    v = _lib.VERSION_NUMBER if header_version is None else int(header_version)
    return lib.tetmesh_version_compatible(v) == 1


_LOG_NAMES = {value: name for name, value in _lib.LOG_LEVELS.items()}


class _LogSink:
    """The C thunk of a log callback, shared by a mesh and its clones (tetmesh_clone copies
    the C function pointer, so the thunk must live as long as any handle that holds it).
    Exceptions from the callback cannot unwind through C: they are kept in .raised and
    re-raised by optimize() once the run is over."""

    def __init__(self, callback):
        self.callback = callback
        self.raised = []

        def trampoline(level, message, _user):
            try:
                text = message.decode(errors="replace") if message else ""
                callback(_LOG_NAMES.get(level, str(level)), text)
            except BaseException as e:  # noqa: B902 - KeyboardInterrupt too
                self.raised.append(e)

        self.thunk = _lib.LOG_FN(trampoline)


def options():
    """The optimizer's options: {key: {"doc", "integer", "min", "max", "default"}}."""
    out = {}
    for i in range(lib.tetmesh_options_count()):
        key, doc, is_int = ctypes.c_char_p(), ctypes.c_char_p(), ctypes.c_int()
        _check(lib.tetmesh_options_info(i, ctypes.byref(key), ctypes.byref(doc), ctypes.byref(is_int)))
        lo, hi, default = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
        _check(lib.tetmesh_options_get_bounds(key.value, ctypes.byref(lo), ctypes.byref(hi),
                                              ctypes.byref(default)))
        out[key.value.decode()] = {"doc": doc.value.decode(), "integer": bool(is_int.value),
                                   "min": lo.value, "max": hi.value, "default": default.value}
    return out


def _checked_cast(a, dtype, name):
    """np.asarray(a) cast to dtype, refusing casts that would change ids silently
    (1.5 -> 1, 2**32 -> 0): numpy's astype truncates and wraps without a word."""
    src = np.asarray(a)
    if np.issubdtype(dtype, np.integer) and src.size:
        if src.dtype.kind not in "iu":
            raise TypeError("%s must hold integers, got dtype %s" % (name, src.dtype))
        info = np.iinfo(dtype)
        if src.min() < info.min or src.max() > info.max:
            raise ValueError("%s has values outside the %s range" % (name, np.dtype(dtype).name))
    return src.astype(dtype, copy=False)


def _as_c_array(a, dtype, cols, name):
    """`a` as a C-contiguous (k, cols) array of `dtype`; `a` itself when it already is one.

    Returning the very same object (no np.ascontiguousarray, no copy) matters for large
    meshes: the library copies the data anyway, a second copy here would be pure waste.
    """
    if (isinstance(a, np.ndarray) and a.dtype == dtype and a.ndim == 2 and a.shape[1] == cols
            and a.flags.c_contiguous):
        return a
    arr = np.ascontiguousarray(_checked_cast(a, dtype, name))
    if arr.ndim != 2 or arr.shape[1] != cols:
        raise ValueError("%s must have shape (k, %d), got %s" % (name, cols, arr.shape))
    return arr


def _as_c_vector(a, name):
    """`a` as a C-contiguous 1-D int32 array (itself when it already is one)."""
    if isinstance(a, np.ndarray) and a.dtype == np.int32 and a.ndim == 1 and a.flags.c_contiguous:
        return a
    arr = np.ascontiguousarray(_checked_cast(a, np.int32, name))
    if arr.ndim != 1:
        raise ValueError("%s must be 1-D, got shape %s" % (name, arr.shape))
    return arr


def _ptr(arr, ctype):
    """Pointer to an array's data for ctypes (NULL for None)."""
    return None if arr is None else arr.ctypes.data_as(ctypes.POINTER(ctype))


def _options_handle(options):
    """A new tetmesh_options_t holding `options` by key (caller destroys it)."""
    opts = _lib.handle_p()
    _check(lib.tetmesh_options_create(ctypes.byref(opts)))
    try:
        for key, value in options.items():
            k = key.encode()
            if isinstance(value, numbers.Integral):
                _check(lib.tetmesh_options_set_int(opts, k, int(value)))
            elif isinstance(value, numbers.Real):
                _check(lib.tetmesh_options_set_real(opts, k, float(value)))
            else:
                raise TypeError("option %r must be an int or a float, got %r" % (key, value))
    except BaseException:
        lib.tetmesh_options_destroy(opts)
        raise
    return opts


class _Handle:
    """The lifetime of one library handle: `_h` holds it, `_destroy_name` names the C function
    that frees it and `_what` names it in errors. close() frees it now (safe twice), the context
    manager frees it on exit, __del__ otherwise."""

    _destroy_name = None
    _what = "handle"

    @property
    def _handle(self):
        if getattr(self, "_h", None) is None:
            raise ValueError("the %s is closed" % self._what)
        return self._h

    def close(self):
        """Frees the handle now; later calls raise ValueError. Safe to call twice."""
        h, self._h = getattr(self, "_h", None), None
        if h is not None:
            getattr(lib, self._destroy_name)(h)

    def __del__(self):
        self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
