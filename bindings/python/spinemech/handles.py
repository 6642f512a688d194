"""The low-level object API: one Python class per C handle.

Each object owns exactly one C handle and frees it in ``close()``; every
class is a context manager, ``close()`` may be called any number of times,
and a closed object raises ``ValueError`` instead of passing NULL to C.
``__del__`` frees a handle that was never closed, as a safety net only: use
``with`` (or call ``close()``) for deterministic release.

Borrowing follows the C rules (include/spinemech.h): a Solver borrows its
Spine and Muscles, so the Solver keeps Python references to them and they are
freed only after it: ``close()`` of a borrowed Spine or Muscles (also leaving
its ``with`` block) closes the Python object at once but frees the C handle
only when its last Solver is closed. A Result owns its sm_result and stays
valid after its Solver is closed.

Arguments are checked before they reach ctypes (which would truncate or wrap
them silently): handles must be of the right class, integers must be ints in
range (not floats, not bools), strings must be str without NUL bytes, flags
must be bools; every failure raises InvalidArgumentError naming the argument.
"""

import contextlib
import ctypes
import math
import numbers
import threading

from . import _lib
from .errors import error_for, SpinemechError, UnavailableError

LEVELS = ("T12-L1", "L1-L2", "L2-L3", "L3-L4", "L4-L5", "L5-S1")
BODIES = ("S1", "L5", "L4", "L3", "L2", "L1", "T12")
METHODS = {"kd": 0, "slfbd": 1, "emg": 2}
WRAP_MODES = {"straight": 0, "wrap": 1, "reduced": 2}
BACKENDS = {"fast": 0, "ipopt": 1}


def _text(b):
    return b.decode("utf-8", "replace") if b is not None else ""


def strerror(status):
    return _text(_lib.load().sm_strerror(status))


def check(status, function, detail_fn=None):
    """Raises the exception for @p status (nothing for SM_OK)."""
    if status == 0:
        return
    detail = detail_fn() if detail_fn is not None else ""
    raise error_for(status, strerror(status), detail, function)


def _invalid(what, why):
    return error_for(1, strerror(1), why, what)


def int_arg(what, value, low=-2**31, high=2**31 - 1):
    """An integer argument: an int (numpy's too), not a bool or a float,
    within [low, high] (by default the range of a C int)."""
    if type(value) is int and low <= value <= high:  # the common case, at once
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise _invalid(what, "%r is not an integer" % (value,))
    value = int(value)
    if not low <= value <= high:
        raise _invalid(what, "%d is not within %d ... %d" % (value, low, high))
    return value


def float_arg(what, value):
    """A real-number argument (NaN and infinities pass: the library refuses
    them with its own message); not a bool, a string or None."""
    if type(value) is float:  # the common case, without the ABC check
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise _invalid(what, "%r is not a number" % (value,))
    return float(value)


def bool_arg(what, value):
    """A flag: True/False (numpy's too) or the ints 0 and 1; never a string."""
    if isinstance(value, (bool, numbers.Integral)) or type(value).__name__ == "bool_":
        if value in (0, 1):
            return bool(value)
    raise _invalid(what, "%r is not True or False" % (value,))


def text_arg(what, value):
    """A string argument as UTF-8 bytes; refuses NUL bytes (C would stop at
    the first) and anything that is not a str."""
    if not isinstance(value, str):
        raise _invalid(what, "%r is not a string" % (value,))
    if "\0" in value:
        at = value.index("\0")
        raise _invalid(what, "a NUL byte at character %d of %d (%r)"
                       % (at, len(value), value[max(0, at - 20):at + 5]))
    return value.encode("utf-8", "surrogateescape")


def handle_arg(what, value, cls):
    """The C pointer of a handle argument, which must be a @p cls."""
    if not isinstance(value, cls):
        raise _invalid(what, "expected a %s, got %s" % (cls.__name__, type(value).__name__))
    return value.ptr


def level_index(level):
    """0 … 5 for "T12-L1" … "L5-S1" (case-insensitive) or an int."""
    if isinstance(level, numbers.Integral) and not isinstance(level, bool):
        if 0 <= level < len(LEVELS):
            return int(level)
        raise error_for(1, strerror(1), "level %d is not within 0 ... 5" % level, "level")
    lib = _lib.load()
    out = ctypes.c_int()
    status = lib.sm_level_from_name(text_arg("level", level), ctypes.byref(out))
    if status != 0:
        raise error_for(status, strerror(status),
                        "'%s' is not a disc level (%s)" % (level, ", ".join(LEVELS)),
                        "level")
    return out.value


def body_index(body):
    if isinstance(body, numbers.Integral) and not isinstance(body, bool):
        if 0 <= body < len(BODIES):
            return int(body)
    elif isinstance(body, str) and body.upper() in BODIES:
        return BODIES.index(body.upper())
    raise error_for(1, strerror(1), "'%s' is not a body (%s)" % (body, ", ".join(BODIES)),
                    "body")


def _choice(table, value, what):
    key = value.lower() if isinstance(value, str) else None
    if key not in table:
        raise error_for(1, strerror(1), "'%s' is not one of %s" % (value, ", ".join(table)),
                        what)
    return table[key]


# ---- parameters: the library's defaults and bounds (sm_param_bounds) ----

# The analyze keyword of a parameter and the keyword's unit where it is
# not the library's SI unit: (keyword, unit, SI units per keyword unit).
_RAD_PER_DEG = 3.141592653589793 / 180.0
KEYWORDS = {
    "wrap_reduction": ("wrap_reduction", None, 1.0),
    "cost_exponent": ("cost_exponent", None, 1.0),
    "max_stress": ("max_stress", None, 1.0),
    "tol_force": ("tolerance", None, 1.0),      # tolerance[0], N
    "tol_moment": ("tolerance", None, 1.0),     # tolerance[1], N m
    "max_iter": ("tolerance", None, 1.0),       # tolerance[2]
    "warm_start": ("warm_start_deg", "deg", _RAD_PER_DEG),  # sweep's keyword
    "rotation_tolerance": ("rotation_tolerance", "deg", _RAD_PER_DEG),
    "pelvis": ("pelvis_rotation", "deg", _RAD_PER_DEG),
    "lumbar": ("lumbar_rotation", "deg", _RAD_PER_DEG),
    "trunk": ("trunk_flexion", "deg", _RAD_PER_DEG),
    "trunk_alone": ("trunk_flexion", "deg", _RAD_PER_DEG),  # without pelvis/lumbar
    "hand_load": ("hand_load", None, 1.0),
    "hand_anterior": ("hand_position", None, 1.0),  # hand_position[0], m
    "hand_below": ("hand_position", None, 1.0),     # hand_position[1], m
    "hand_distance": ("hand_distance", "mm", 1e-3),
    "body_mass": ("body_mass", None, 1.0),
    "body_height": ("body_height", "cm", 1e-2),
    "gravity_scale": ("gravity_scale", None, 1.0),
    "emg": ("abdominal_emg", None, 1.0),
}
# analyze keywords that are not a parameter's short name
_BY_KEYWORD = {"trunk_flexion": "trunk", "pelvis_rotation": "pelvis",
               "lumbar_rotation": "lumbar", "warm_start_deg": "warm_start",
               "abdominal_emg": "emg"}


_KEYS_CACHE = []


def param_keys():
    """The short names of the library's parameters in the order of sm_param
    (sm_param_key of 0, 1, … until the library has no more), read from the
    loaded library, so a parameter added there is listed here without a
    line of this package."""
    return _param_table()[0]


def _param_table():
    """(keys, holders) of the library's parameters, read once."""
    if not _KEYS_CACHE:
        lib, keys = _lib.load(), []
        while True:
            key = lib.sm_param_key(len(keys))
            if key is None:
                break
            keys.append(key.decode())
        holders = tuple(lib.sm_param_holder(i) for i in range(len(keys)))
        _KEYS_CACHE.append((tuple(keys), holders))
    return _KEYS_CACHE[0]


# sm_param_holder_kind
_HOLDERS = {1: "solver", 2: "loadcase"}


def generic_params():
    """{key: "solver" or "loadcase"} of the library's parameters that
    ``analyze`` and ``sweep`` take under their own key, in SI units: every
    one held by a definition (sm_param_holder) that has no keyword of this
    package (KEYWORDS). Empty while the package covers them all; a
    parameter added to the library appears here."""
    return dict(_generic_params())


def _generic_params():
    """generic_params() as read once (the package's hot paths: analyze()'s
    and sweep's option checks, several times a task); the caller does not
    change it. Read again when KEYWORDS changes size (a test takes a keyword
    away to play a parameter the package does not know)."""
    if _GENERIC_CACHE.get("size") != len(KEYWORDS):
        keys, holders = _param_table()
        _GENERIC_CACHE["params"] = {key: _HOLDERS[h] for key, h in zip(keys, holders)
                                    if key not in KEYWORDS and h in _HOLDERS}
        _GENERIC_CACHE["keys"] = tuple(_GENERIC_CACHE["params"])
        _GENERIC_CACHE["size"] = len(KEYWORDS)
    return _GENERIC_CACHE["params"]


def _generic_keys():
    """The keys of _generic_params(), as a tuple."""
    _generic_params()
    return _GENERIC_CACHE["keys"]


_GENERIC_CACHE = {}
_INDEX_CACHE = {}  # parameter key -> its sm_param id


def _param_index(name):
    index = _INDEX_CACHE.get(name)
    if index is not None:
        return index
    keys = param_keys()
    if name not in keys:
        raise _invalid("param", "%r is not one of %s" % (name, ", ".join(
            list(keys) + sorted(_BY_KEYWORD))))
    _INDEX_CACHE[name] = keys.index(name)
    return _INDEX_CACHE[name]


def param_bounds(name, si=False):
    """Default and bounds of a library parameter (sm_param_bounds), in the
    units of the ``analyze`` keyword that sets it: degrees for the
    rotations, mm for ``hand_distance``, cm for ``body_height`` (as
    ``analyze`` takes them); ``si=True``: the library's SI units.

    @p name: the short name of an sm_param ("max_stress", "hand_load",
    "trunk_alone", … :func:`param_keys`) or an analyze keyword that is one
    parameter ("trunk_flexion", "pelvis_rotation", "lumbar_rotation",
    "abdominal_emg"; sweep's "warm_start_deg"). A dict with ``name`` (the
    definition field), ``label``, ``keyword``, ``unit``, ``default``,
    ``min``, ``max``, ``min_open``, ``max_open``, ``integer``, and
    ``si_unit`` and ``si_per_unit`` (SI units in one ``unit``)."""
    name = _BY_KEYWORD.get(name, name)
    cached = _BOUNDS_CACHE.get((name, bool(si)))
    if cached is not None:  # the library's table does not change
        return dict(cached)
    b = _lib.Bounds()
    check(_lib.load().sm_param_bounds(_param_index(name), ctypes.byref(b)),
          "sm_param_bounds")
    keyword, unit, scale = KEYWORDS.get(name, (name, None, 1.0))
    if si:
        unit, scale = None, 1.0
    out = {"name": _text(b.name), "label": _text(b.label), "keyword": keyword,
           "unit": unit or _text(b.unit), "si_unit": _text(b.unit), "si_per_unit": scale,
           "default": b.default / scale, "min": b.min / scale, "max": b.max / scale,
           "min_open": bool(b.min_open), "max_open": bool(b.max_open),
           "integer": bool(b.integer)}
    _BOUNDS_CACHE[(name, bool(si))] = dict(out)
    return out


_BOUNDS_CACHE = {}  # (parameter, si) -> param_bounds' dict, read once


def param_ok(name, value):
    """True when the library accepts @p value (SI) for the parameter
    (sm_param_check)."""
    name = _BY_KEYWORD.get(name, name)
    return _lib.load().sm_param_check(_param_index(name), float(value)) == 0


def posture_resolve(given, trunk_rad=0.0, pelvis_rad=0.0, lumbar_rad=0.0):
    """The library's posture rule (sm_posture_resolve). @p given: a set of
    "trunk", "pelvis", "lumbar". Returns (pelvis_rad, lumbar_rad, None, None),
    or (None, None, bad, value) with the short name of the parameter refused
    and the value it refused (derived where it was derived)."""
    bits = {"trunk": _lib.POSTURE_TRUNK, "pelvis": _lib.POSTURE_PELVIS,
            "lumbar": _lib.POSTURE_LUMBAR}
    mask = sum(bits[g] for g in given)
    p, l, v = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
    bad = ctypes.c_int()
    status = _lib.load().sm_posture_resolve(mask, float(trunk_rad), float(pelvis_rad),
                                            float(lumbar_rad), ctypes.byref(p),
                                            ctypes.byref(l), ctypes.byref(bad),
                                            ctypes.byref(v))
    if status != 0:
        keys = param_keys()
        name = keys[bad.value] if 0 <= bad.value < len(keys) else None
        return None, None, name, v.value
    return p.value, l.value, None, None


def _struct_dict(st):
    out = {}
    for field, _ in st._fields_:
        value = getattr(st, field)
        out[field] = list(value) if field == "lumbar_partition" else value
    return out


_FIELD_NAMES = {}  # definition struct type -> its field names but version


def _struct_update(st, what, changes):
    names = _FIELD_NAMES.get(type(st))
    if names is None:
        names = _FIELD_NAMES[type(st)] = [f for f, _ in st._fields_ if f != "version"]
    for key, value in changes.items():
        if key not in names:
            raise _invalid(what, "%r is not a field (%s)" % (key, ", ".join(names)))
        if key == "lumbar_partition":
            st.lumbar_partition = (ctypes.c_double * 6)(
                *[float_arg(key, x) for x in value])
        elif isinstance(getattr(st, key), float):
            setattr(st, key, float_arg(key, value))
        else:
            setattr(st, key, int_arg(key, value, 0, 2**32 - 1 if key == "posture_given"
                                     else 2**31 - 1))


class _Guard:
    """The thread rule of docs/threading.md for one handle, enforced by
    waiting: ``exclusive()`` (a setter, a solve on a Solver, close) has the
    handle alone; ``shared()`` (a solve reading a Spine, Muscles or LoadCase)
    may overlap other shared uses but never an exclusive one. Re-entrant for
    the thread that holds it exclusively."""

    def __init__(self):
        self._cond = threading.Condition(threading.Lock())
        self._readers = 0
        self._owner = None
        self._depth = 0

    @contextlib.contextmanager
    def exclusive(self):
        me = threading.get_ident()
        with self._cond:
            if self._owner != me:
                while self._owner is not None or self._readers:
                    self._cond.wait()
                self._owner = me
            self._depth += 1
        try:
            yield
        finally:
            with self._cond:
                self._depth -= 1
                if self._depth == 0:
                    self._owner = None
                    self._cond.notify_all()

    @contextlib.contextmanager
    def shared(self):
        me = threading.get_ident()
        with self._cond:
            if self._owner != me:
                while self._owner is not None:
                    self._cond.wait()
            self._readers += 1
        try:
            yield
        finally:
            with self._cond:
                self._readers -= 1
                if self._readers == 0:
                    self._cond.notify_all()

    def count(self, handle, step):
        """handle._borrowers += step, atomically."""
        with self._cond:
            handle._borrowers += step
            return handle._borrowers


class _Handle:
    """Owns one C handle. Subclasses set _free (the C free function name).

    Every call into C on the handle goes through its _Guard: two threads
    that use one Solver are serialised (one solve after the other, each
    with its own error message), and a setter or close() of a Spine,
    Muscles or LoadCase waits until no solve is reading it."""

    _free = None
    _errmsg = None

    def __init__(self, ptr):
        self._ptr = ctypes.c_void_p(ptr) if not isinstance(ptr, ctypes.c_void_p) else ptr
        self._borrowers = 0     # Solvers whose C handle borrows this one
        self._deferred = None   # the C pointer close() left to the last of them
        self._guard = _Guard()

    @property
    def closed(self):
        return not self._ptr

    @property
    def ptr(self):
        """The C pointer (ctypes.c_void_p); InvalidArgumentError (a
        ValueError) once closed."""
        if not self._ptr:
            raise _invalid(type(self).__name__, "%s is closed" % type(self).__name__)
        return self._ptr

    def close(self):
        """Frees the C handle (later, if a Solver still borrows it). Safe to
        call twice."""
        guard = getattr(self, "_guard", None)
        if guard is None:  # __init__ failed before the guard existed
            return
        with guard.exclusive():
            ptr, self._ptr = self._ptr, None
            if not ptr or self._free is None:
                return
            if guard.count(self, 0) > 0:
                self._deferred = ptr
            else:
                getattr(_lib.load(), self._free)(ptr)

    def _borrow(self):
        self.ptr  # refuse a closed handle
        self._guard.count(self, 1)

    def _unborrow(self):
        with self._guard.exclusive():
            if self._guard.count(self, -1) == 0 and self._deferred is not None:
                ptr, self._deferred = self._deferred, None
                getattr(_lib.load(), self._free)(ptr)

    def __enter__(self):
        self.ptr  # refuse a closed handle
        return self

    def __reduce_ex__(self, protocol):
        # a C pointer means nothing in another process; ctypes' own error
        # ("ctypes objects containing pointers cannot be pickled") does not
        # say what to send instead
        raise TypeError("a %s is a handle to C memory of this process and cannot be "
                        "pickled; send what makes it instead (a model-file path or "
                        "model_to_json text, the analyze options)" % type(self).__name__)

    def __exit__(self, *exc):
        self.close()
        return False

    def __del__(self):
        try:
            self.close()
        except Exception:  # interpreter shutdown
            pass

    def errmsg(self):
        """The handle's last detailed message ("" if none or closed)."""
        if not self._ptr or self._errmsg is None:
            return ""
        return _text(getattr(_lib.load(), self._errmsg)(self._ptr))

    _def = None  # (ctypes struct, get function, set function) of a definition

    def definition(self):
        """The handle as its definition (sm_loadcase_get_def,
        sm_solver_get_def): a dict of the struct's fields, SI units, enums
        as ints."""
        struct, get, _ = self._def
        d = struct()
        self._call(get, ctypes.byref(d))
        return _struct_dict(d)

    def set_definition(self, **changes):
        """Changes fields of the definition and sets it whole
        (sm_loadcase_set_def, sm_solver_set_def): all or nothing, the
        message names the bad field."""
        struct, get, put = self._def
        d = struct()
        with self._guard.exclusive():  # no other thread's change in between
            self._call(get, ctypes.byref(d))
            _struct_update(d, type(self).__name__ + " definition", changes)
            self._call(put, ctypes.byref(d))

    _param = None  # (set function, get function) of a parameter by id

    def set_param(self, key, value):
        """Sets one parameter by its key (:func:`param_keys`; SI units)
        through the handle's whole definition (sm_solver_set_param,
        sm_loadcase_set_param): all or nothing, the message names the
        field."""
        self._call(self._param[0], _param_index(key), float(value))

    def param(self, key):
        """One parameter by its key, SI units (sm_solver_get_param,
        sm_loadcase_get_param)."""
        out = ctypes.c_double()
        self._call(self._param[1], _param_index(key), ctypes.byref(out))
        return out.value

    def _call(self, name, *args):
        """Calls lib.<name>(handle, *args) and raises on failure, the handle
        held exclusively (its message is read before another thread can
        replace it)."""
        with self._guard.exclusive():
            status = getattr(_lib.load(), name)(self.ptr, *args)
            check(status, name, self.errmsg)

    def _clone(self, fn_name):
        with self._guard.shared():
            return _create(fn_name, self.ptr)


def _create(fn_name, *args):
    out = ctypes.c_void_p()
    status = getattr(_lib.load(), fn_name)(*args, ctypes.byref(out))
    check(status, fn_name)
    return out


class Spine(_Handle):
    """sm_spine: vertebrae, motion segments, wrap points.

    ``Spine()`` is the embedded default model (sm_spine_create_default)."""

    _free = "sm_spine_free"
    _errmsg = "sm_spine_errmsg"

    def __init__(self, _ptr=None):
        super().__init__(_ptr if _ptr is not None else _create("sm_spine_create_default"))

    def clone(self):
        return Spine(self._clone("sm_spine_clone"))

    def body_position(self, body):
        """Upright reference position (x, z) of a body's node, metres."""
        x, z = ctypes.c_double(), ctypes.c_double()
        self._call("sm_spine_body_position", body_index(body), ctypes.byref(x),
                   ctypes.byref(z))
        return x.value, z.value

    def scale_segment(self, level, axial, shear, moment):
        self._call("sm_spine_scale_segment", level_index(level),
                   float_arg("axial", axial), float_arg("shear", shear),
                   float_arg("moment", moment))


class Muscles(_Handle):
    """sm_muscles: the fascicles. ``Muscles()`` is the default set (docs/model.md §5)."""

    _free = "sm_muscles_free"
    _errmsg = "sm_muscles_errmsg"

    def __init__(self, _ptr=None):
        super().__init__(_ptr if _ptr is not None else _create("sm_muscles_create_default"))

    def clone(self):
        return Muscles(self._clone("sm_muscles_clone"))

    def __len__(self):
        return _lib.load().sm_muscles_count(self.ptr)

    def names(self):
        lib = _lib.load()
        return [_text(lib.sm_muscles_name(self.ptr, i)) for i in range(len(self))]

    def find(self, name):
        out = ctypes.c_int()
        self._call("sm_muscles_find", text_arg("name", name), ctypes.byref(out))
        return out.value

    def _index(self, index_or_name):
        if isinstance(index_or_name, str):
            return self.find(index_or_name)
        return int_arg("index", index_or_name)

    def get(self, index_or_name):
        """(PCSA of one side in m², rest length in m)."""
        index = self._index(index_or_name)
        pcsa, rest = ctypes.c_double(), ctypes.c_double()
        self._call("sm_muscles_get", index, ctypes.byref(pcsa), ctypes.byref(rest))
        return pcsa.value, rest.value

    def set_pcsa(self, index_or_name, pcsa_m2):
        self._call("sm_muscles_set_pcsa", self._index(index_or_name),
                   float_arg("pcsa_m2", pcsa_m2))


class LoadCase(_Handle):
    """sm_loadcase: posture, loads, EMG. ``LoadCase()`` is the paper's
    reference lift (46°, 180 N); angles here are radians, as in C."""

    _free = "sm_loadcase_free"
    _errmsg = "sm_loadcase_errmsg"
    _param = ("sm_loadcase_set_param", "sm_loadcase_get_param")

    def __init__(self, _ptr=None):
        super().__init__(_ptr if _ptr is not None else _create("sm_loadcase_create"))

    def clone(self):
        return LoadCase(self._clone("sm_loadcase_clone"))

    _def = (_lib.LoadcaseDef, "sm_loadcase_get_def", "sm_loadcase_set_def")

    def reset(self):
        """Every field of the definition back to sm_loadcase_create()'s
        (sm_loadcase_def_default, then sm_loadcase_set_def); EMG inputs are
        not part of it and stay as they are."""
        if LoadCase._default is None:
            d = _lib.LoadcaseDef()
            check(_lib.load().sm_loadcase_def_default(ctypes.byref(d)),
                  "sm_loadcase_def_default")
            LoadCase._default = d
        self._call("sm_loadcase_set_def", ctypes.byref(LoadCase._default))

    _default = None  # sm_loadcase_def_default's, read once

    def set_posture(self, pelvis_rad, lumbar_rad):
        self._call("sm_loadcase_set_posture", float_arg("pelvis_rad", pelvis_rad),
                   float_arg("lumbar_rad", lumbar_rad))

    def set_trunk_flexion(self, trunk_rad):
        self._call("sm_loadcase_set_trunk_flexion", float_arg("trunk_rad", trunk_rad))

    def posture(self):
        """(pelvis, lumbar, trunk) rotations in radians."""
        p, l, t = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
        self._call("sm_loadcase_get_posture", ctypes.byref(p), ctypes.byref(l),
                   ctypes.byref(t))
        return p.value, l.value, t.value

    def set_lumbar_partition(self, shares):
        if isinstance(shares, (str, bytes)) or not hasattr(shares, "__len__"):
            raise _invalid("lumbar_partition", "%r is not a sequence of 6 shares" % (shares,))
        shares = [float_arg("lumbar_partition", s) for s in shares]
        if len(shares) != 6:
            raise error_for(1, strerror(1), "needs 6 shares, got %d" % len(shares),
                            "lumbar_partition")
        self._call("sm_loadcase_set_lumbar_partition", (ctypes.c_double * 6)(*shares))

    def set_hand_load(self, newtons):
        self._call("sm_loadcase_set_hand_load", float_arg("hand_load", newtons))

    def hand_load(self):
        """The weight in the hands (N), as set or the default 180."""
        out = ctypes.c_double()
        self._call("sm_loadcase_get_hand_load", ctypes.byref(out))
        return out.value

    def set_subject(self, body_mass_kg, body_height_m, sex="male"):
        """The subject (sm_loadcase_set_subject): kg, m, "male"/"female"."""
        code = {"male": 0, "female": 1}.get(sex) if isinstance(sex, str) else None
        if code is None:
            raise error_for(1, strerror(1), "%r is not one of male, female" % (sex,), "sex")
        self._call("sm_loadcase_set_subject", float(body_mass_kg), float(body_height_m),
                   code)

    def subject(self):
        """(body mass kg, body height m, "male" or "female")."""
        m, h, s = ctypes.c_double(), ctypes.c_double(), ctypes.c_int()
        self._call("sm_loadcase_get_subject", ctypes.byref(m), ctypes.byref(h),
                   ctypes.byref(s))
        return m.value, h.value, "female" if s.value == 1 else "male"

    def set_hand_position(self, anterior_m, below_m):
        self._call("sm_loadcase_set_hand_position", float_arg("anterior_m", anterior_m),
                   float_arg("below_m", below_m))

    def set_hand_distance(self, metres):
        """Hands' line of action this far (m) anterior of the L5-S1 disc
        centre in the loaded posture (sm_loadcase_set_hand_distance)."""
        self._call("sm_loadcase_set_hand_distance", float_arg("hand_distance", metres))

    def hand_distance(self):
        """The hand distance set (m), or None when the hands are placed by
        the model's default rule or by set_hand_position."""
        given, out = ctypes.c_int(), ctypes.c_double()
        self._call("sm_loadcase_get_hand_distance", ctypes.byref(given),
                   ctypes.byref(out))
        return out.value if given.value else None

    def reset_hand_position(self):
        """Back to the model's default hand placement."""
        self._call("sm_loadcase_reset_hand_position")

    def scale_gravity(self, factor):
        self._call("sm_loadcase_scale_gravity", float_arg("gravity_scale", factor))

    def set_emg(self, muscle, fraction):
        self._call("sm_loadcase_set_emg", text_arg("emg name", muscle),
                   float_arg("emg", fraction))

    def emg(self, muscle):
        out = ctypes.c_double()
        self._call("sm_loadcase_get_emg", text_arg("emg name", muscle), ctypes.byref(out))
        return out.value


class Solver(_Handle):
    """sm_solver for a Spine and a Muscles (both borrowed: the solver keeps
    them alive). Options are set with the methods below; ``solve(lc)``
    returns a ResultHandle."""

    _free = "sm_solver_free"
    _errmsg = "sm_solver_errmsg"
    _param = ("sm_solver_set_param", "sm_solver_get_param")

    def __init__(self, spine, muscles):
        sp = handle_arg("spine", spine, Spine)
        mu = handle_arg("muscles", muscles, Muscles)
        self._spine = self._muscles = None  # for close() if creation fails
        with spine._guard.shared(), muscles._guard.shared():
            ptr = _create("sm_solver_create", sp, mu)
        super().__init__(ptr)
        # borrowed by C: kept alive (and their C handles unfreed) until close()
        spine._borrow()
        muscles._borrow()
        self._spine, self._muscles = spine, muscles

    def close(self):
        """Frees the solver, then lets go of its Spine and Muscles (freeing
        them if they were closed meanwhile)."""
        had = bool(self._ptr)
        super().close()
        if had and self._spine is not None:
            self._spine._unborrow()
            self._muscles._unborrow()

    _def = (_lib.SolverDef, "sm_solver_get_def", "sm_solver_set_def")

    def set_method(self, method="kd", cut="L5-S1"):
        self._call("sm_solver_set_method", _choice(METHODS, method, "method"),
                   level_index(cut))

    def set_wrap(self, mode="wrap", reduction=None):
        """Wrapping mode and reduction (None: the library's default)."""
        if reduction is None:
            reduction = param_bounds("wrap_reduction", si=True)["default"]
        self._call("sm_solver_set_wrap", _choice(WRAP_MODES, mode, "wrap"),
                   float(reduction))

    def set_backend(self, backend="fast"):
        self._call("sm_solver_set_backend", _choice(BACKENDS, backend, "backend"))

    def set_rigid_translation(self, on=True):
        self._call("sm_solver_set_rigid_translation",
                   1 if bool_arg("rigid_translation", on) else 0)

    def set_cost_exponent(self, p):
        self._call("sm_solver_set_cost_exponent", float_arg("cost_exponent", p))

    def set_max_stress(self, pa):
        self._call("sm_solver_set_max_stress", float_arg("max_stress", pa))

    def set_tolerance(self, force_n, moment_nm, max_iter):
        self._call("sm_solver_set_tolerance", float_arg("force_n", force_n),
                   float_arg("moment_nm", moment_nm), int_arg("max_iter", max_iter))

    def set_warm_start(self, max_angle_rad):
        """Warm start for sweeps (sm_solver_set_warm_start): when every body
        rotation of the next load case lies within @p max_angle_rad of the
        last converged analysis (same options), the KD iteration starts from
        it. Results agree with a cold start to the KD tolerance, not bit for
        bit. 0 (the default) disables it."""
        self._call("sm_solver_set_warm_start", float_arg("max_angle_rad", max_angle_rad))

    def set_rotation_tolerance(self, max_rad):
        """The posture bound of released vertebrae, rad
        (sm_solver_set_rotation_tolerance; docs/model.md section 8): each
        segment, the angle between a vertebra and the body below it, within
        max_rad of its prescribed angle, each vertebra within max_rad *
        11.2 / 7.2 of its prescribed rotation relative to the pelvis; 0
        never releases."""
        self._call("sm_solver_set_rotation_tolerance", float_arg("max_rad", max_rad))

    def solve(self, loadcase):
        """Runs sm_solve; returns a ResultHandle or raises (InfeasibleError,
        NoConvergenceError, …) with sm_solver_errmsg()."""
        handle_arg("loadcase", loadcase, LoadCase)
        out = ctypes.c_void_p()
        # one solve at a time on this solver (docs/threading.md: a solver
        # is one thread's at a time); its spine, muscles and the load case
        # are only read, so other solvers may read them at once
        with self._guard.exclusive(), self._spine._guard.shared(), \
                self._muscles._guard.shared(), loadcase._guard.shared():
            status = _lib.load().sm_solve(self.ptr, loadcase.ptr, ctypes.byref(out))
            if status != 0:
                _lib.load().sm_result_free(out)  # NULL by contract; harmless
                try:
                    check(status, "sm_solve", self.errmsg)
                except SpinemechError as exc:
                    self._describe_failure(exc)
                    raise
        return ResultHandle(out)

    def _describe_failure(self, exc):
        """Sets exc's error_code, reason, level, strength_demand_percent,
        strength_demand_level, external_moment_Nm, posture_departure_deg and
        posture_bound_deg from the solver's failure record
        (sm_solver_failure_*; docs/cli.md, "Errors a program can act on")."""
        lib = _lib.load()
        exc.error_code = _text(lib.sm_failure_code_name(lib.sm_solver_failure_code(self.ptr)))
        exc.reason = _text(lib.sm_solver_failure_reason(self.ptr)) or None
        body, demand = ctypes.c_int(), ctypes.c_double()
        if lib.sm_solver_failure_level(self.ptr, ctypes.byref(body), ctypes.byref(demand)) == 0:
            exc.level = BODIES[body.value]
        if lib.sm_solver_failure_strength_demand(self.ptr, ctypes.byref(demand),
                                                 ctypes.byref(body)) == 0:
            exc.strength_demand_percent = 100.0 * demand.value
            exc.strength_demand_level = BODIES[body.value]
        moment = ctypes.c_double()
        if lib.sm_solver_failure_external_moment(self.ptr, ctypes.byref(moment)) == 0:
            exc.external_moment_Nm = moment.value
        departure, bound = ctypes.c_double(), ctypes.c_double()
        if lib.sm_solver_failure_posture(self.ptr, ctypes.byref(departure), ctypes.byref(bound),
                                         None) == 0:
            exc.posture_departure_deg = math.degrees(departure.value)
            exc.posture_bound_deg = math.degrees(bound.value)


class ResultHandle(_Handle):
    """sm_result: read by the accessors below (SI units, C names)."""

    _free = "sm_result_free"

    def _get(self, name, *args):
        status = getattr(_lib.load(), name)(self.ptr, *args)
        check(status, name, lambda: "")
        return status

    def method(self):
        m = _lib.load().sm_result_method(self.ptr)
        return {v: k for k, v in METHODS.items()}.get(m, str(m))

    def cut(self):
        """Cut level name, or None for a KD result."""
        if self.method() == "kd":
            return None
        out = ctypes.c_int()
        self._get("sm_result_cut", ctypes.byref(out))
        return LEVELS[out.value]

    def iterations(self):
        return _lib.load().sm_result_iterations(self.ptr)

    def converged(self):
        return bool(_lib.load().sm_result_converged(self.ptr))

    def residual(self):
        """(max residual moment N·m, max residual force N)."""
        m, f = ctypes.c_double(), ctypes.c_double()
        self._get("sm_result_residual", ctypes.byref(m), ctypes.byref(f))
        return m.value, f.value

    def disc(self, level):
        d = _lib.DiscLoad()
        self._get("sm_result_disc", level_index(level), ctypes.byref(d))
        return d.compression_n, d.shear_n, d.moment_nm

    def muscle_count(self):
        return _lib.load().sm_result_muscle_count(self.ptr)

    def muscle(self, index):
        m = _lib.MuscleForce()
        self._get("sm_result_muscle", int_arg("index", index), ctypes.byref(m))
        return {"name": _text(m.name), "insertion": _text(m.insertion),
                "force_N": m.force_n, "active_N": m.active_n,
                "passive_N": m.passive_n, "length_m": m.length_m,
                "at_lower_bound": bool(m.at_lower_bound)}

    def wrap_count(self):
        return _lib.load().sm_result_wrap_count(self.ptr)

    def wrap_contact(self, index):
        c = _lib.WrapContact()
        self._get("sm_result_wrap_contact", int_arg("index", index), ctypes.byref(c))
        return {"muscle": _text(c.muscle), "level": _text(c.level),
                "fx_N": c.fx_n, "fz_N": c.fz_n}

    def pose(self, body):
        p = _lib.Pose()
        self._get("sm_result_pose", body_index(body), ctypes.byref(p))
        dev = ctypes.c_double()
        self._get("sm_result_rotation_deviation", body_index(body), ctypes.byref(dev))
        return {"x_m": p.x_m, "z_m": p.z_m, "theta_rad": p.theta_rad,
                "dx_m": p.dx_m, "dz_m": p.dz_m, "rotation_deviation_rad": dev.value}

    def hand_distance(self):
        """Hands anterior of the L5-S1 disc centre in the final
        configuration, m."""
        out = ctypes.c_double()
        self._get("sm_result_hand_distance", ctypes.byref(out))
        return out.value

    def external_moment(self, level):
        """Net moment of gravity and hand load above the disc about its
        centre, N·m, flexion +."""
        out = ctypes.c_double()
        self._get("sm_result_external_moment", level_index(level), ctypes.byref(out))
        return out.value

    def _index(self, name, level):
        """A comparator index, or None where the library says it is
        undefined (no external moment / own compression at that level)."""
        index = level_index(level)
        if self.method() == "kd":
            self._get(name, index, ctypes.byref(ctypes.c_double()))  # raises
        out = ctypes.c_double()
        status = getattr(_lib.load(), name)(self.ptr, index, ctypes.byref(out))
        return out.value if status == 0 else None

    def iev(self, level):
        """IEV (%) at a level; None where undefined (include/spinemech.h)."""
        return self._index("sm_result_iev", level)

    def compression_error(self, level):
        """Compression error (%) at a level; None where undefined."""
        return self._index("sm_result_compression_error", level)

    def level_residual(self, body):
        """(moment N·m, force N) still acting at a body after the final FE
        solve (sm_result_level_residual)."""
        m, f = ctypes.c_double(), ctypes.c_double()
        self._get("sm_result_level_residual", body_index(body), ctypes.byref(m),
                  ctypes.byref(f))
        return m.value, f.value

    def posture_departure(self):
        """(rad, body) of the largest departure from the prescribed rotation,
        relative to the pelvis, which keeps its own
        (sm_result_posture_departure); body None when none departs."""
        rad, body = ctypes.c_double(), ctypes.c_int()
        self._get("sm_result_posture_departure", ctypes.byref(rad), ctypes.byref(body))
        return rad.value, (BODIES[body.value] if body.value != 0 else None)

    def strength_demand(self):
        """(fraction 0 ... 1, body) of the largest strength demand over the
        levels (sm_result_strength_demand); body None when every level's is 0."""
        frac, body = ctypes.c_double(), ctypes.c_int()
        self._get("sm_result_strength_demand", ctypes.byref(frac), ctypes.byref(body))
        return frac.value, (BODIES[body.value] if body.value != 0 else None)

    def level_strength_demand(self, body):
        """The strength demand (fraction 0 ... 1) of a body's fascicles."""
        out = ctypes.c_double()
        self._get("sm_result_level_strength_demand", body_index(body), ctypes.byref(out))
        return out.value

    def gain(self):
        """EMG gain in Pa (EMG results only)."""
        out = ctypes.c_double()
        self._get("sm_result_gain", ctypes.byref(out))
        return out.value

    def time(self):
        return _lib.load().sm_result_time(self.ptr)


LIMIT_COUNT = 4


def risk_limits():
    """The published limits of the library (sm_risk_limit_get), in order:
    a list of dicts with ``name``, ``load`` ("compression" or "shear"),
    ``limit_N`` and ``source``."""
    lib = _lib.load()
    out = []
    for k in range(LIMIT_COUNT):
        l = _lib.RiskLimit()
        check(lib.sm_risk_limit_get(k, ctypes.byref(l)), "sm_risk_limit_get")
        out.append({"name": _text(l.name),
                    "load": "shear" if l.load == 1 else "compression",
                    "limit_N": l.limit_n, "source": _text(l.source)})
    return out


def risk_fractions(compression_n, shear_n, moment_nm=0.0):
    """{"<limit name>_fraction": value} of one disc load (sm_risk_fraction)."""
    lib = _lib.load()
    d = _lib.DiscLoad(float(compression_n), float(shear_n), float(moment_nm))
    out = {}
    for k, l in enumerate(risk_limits()):
        f = ctypes.c_double()
        check(lib.sm_risk_fraction(ctypes.byref(d), k, ctypes.byref(f)),
              "sm_risk_fraction")
        out[l["name"] + "_fraction"] = f.value
    return out


_ERRLEN = 1024


def _need(name):
    if not _lib.has(name):
        raise UnavailableError(1, strerror(1), "model files are not supported by this "
                               "library build (no %s)" % name, "model")
    return getattr(_lib.load(), name)


def _model_read(fn_name, arg):
    fn = _need(fn_name)
    spine, muscles = ctypes.c_void_p(), ctypes.c_void_p()
    buf = ctypes.create_string_buffer(_ERRLEN)
    status = fn(arg, ctypes.byref(spine), ctypes.byref(muscles), buf, _ERRLEN)
    if status != 0:
        _lib.load().sm_spine_free(spine)
        _lib.load().sm_muscles_free(muscles)
        check(status, fn_name, lambda: _text(buf.value))
    return Spine(spine), Muscles(muscles)


def _path_arg(path):
    """A file path (str, bytes or os.PathLike) as bytes for C."""
    import os
    if isinstance(path, (str, bytes)) or hasattr(path, "__fspath__"):
        raw = os.fsencode(path)
        if b"\0" in raw:
            raise _invalid("path", "%r contains a NUL byte" % (path,))
        return raw
    raise _invalid("path", "%r is not a file path" % (path,))


def model_load(path):
    """Reads a model file (docs/model-format.md) into a new (Spine, Muscles)
    pair, both the caller's (use them in ``with``). Raises UnavailableError
    when the library has no model-file support, SpinemechIOError /
    ParseError with the library's message (path, field) otherwise."""
    return _model_read("sm_model_load", _path_arg(path))


def model_from_json(text):
    """Like model_load(), from JSON text (str, or UTF-8 bytes)."""
    if isinstance(text, (bytes, bytearray)):
        if b"\0" in text:
            raise _invalid("text", "the JSON text contains a NUL byte")
        return _model_read("sm_model_from_json", bytes(text))
    return _model_read("sm_model_from_json", text_arg("text", text))


def model_to_json(spine, muscles):
    """The model-file JSON text of a (Spine, Muscles) pair."""
    fn = _need("sm_model_to_json")
    out = ctypes.c_void_p()
    buf = ctypes.create_string_buffer(_ERRLEN)
    status = fn(handle_arg("spine", spine, Spine), handle_arg("muscles", muscles, Muscles),
                ctypes.byref(out), buf, _ERRLEN)
    check(status, "sm_model_to_json", lambda: _text(buf.value))
    try:
        return ctypes.string_at(out).decode("utf-8")
    finally:
        _lib.load().sm_model_json_free(out)


def model_save(path, spine, muscles):
    """Writes a model file."""
    fn = _need("sm_model_save")
    buf = ctypes.create_string_buffer(_ERRLEN)
    status = fn(_path_arg(path), handle_arg("spine", spine, Spine),
                handle_arg("muscles", muscles, Muscles), buf, _ERRLEN)
    check(status, "sm_model_save", lambda: _text(buf.value))

