"""spinemech: Python bindings (ctypes) for libspinemech.

    import spinemech
    r = spinemech.analyze(trunk_flexion=20, hand_load=0, gravity_scale=0.3)
    print(r.disc("L5-S1").compression_N, r.compression_N)

``analyze(...)`` takes the options of ``spinemech analyze`` as keyword-only
arguments (degrees and newtons, as on the command line) and returns a
:class:`Result` whose numbers are those of the tool's ``--json``. A status
other than SM_OK raises a :class:`SpinemechError` subclass carrying the
library's message. The low-level classes (:class:`Spine`, :class:`Muscles`,
:class:`LoadCase`, :class:`Solver`, :class:`ResultHandle`) mirror the C handles
and are context managers.

``sweep(tasks)`` runs a table of tasks (list of dicts, dict of arrays or a
pandas DataFrame) with warm starts, error rows instead of exceptions, and
optionally on a Dask distributed client.

The shared library is the copy ``pip install`` built into the package, else
the one ``SPINEMECH_LIBRARY`` names (a path), else the copy installed beside
the package by ``cmake --install``, else the system's ``libspinemech.so.1``
(see ``spinemech._lib``). ``spinemech.__version__`` is the loaded library's
version.
"""

import math

from . import _lib
from .errors import (SpinemechError, InvalidArgumentError, UnavailableError,
                     OutOfMemoryError, InfeasibleError, NoConvergenceError,
                     SpinemechIOError, ParseError, BackendError)
from .handles import (Spine, Muscles, LoadCase, Solver, ResultHandle, LEVELS,
                      BODIES, METHODS, WRAP_MODES, BACKENDS, model_load, model_from_json,
                      model_to_json, model_save, strerror)
from .result import (Result, Record, Disc, Muscle, WrapContact, Pose, LevelResidual,
                     LevelValue, RiskLimit, Posture, Settings, Subject)
from .handles import risk_limits, param_bounds, param_ok, posture_resolve, param_keys
from .handles import generic_params, _generic_params, _generic_keys

__all__ = [
    "analyze", "version", "version_number", "library_path", "Result", "Record",
    "Spine", "Muscles", "LoadCase", "Solver", "ResultHandle", "model_load",
    "model_from_json", "model_to_json", "model_save",
    "SpinemechError", "InvalidArgumentError", "UnavailableError",
    "OutOfMemoryError", "InfeasibleError", "NoConvergenceError",
    "SpinemechIOError", "ParseError", "BackendError",
    "LEVELS", "BODIES", "DEFAULT_WRAP_REDUCTION", "strerror", "risk_limits",
    "Disc", "Muscle", "WrapContact", "Pose", "LevelResidual", "LevelValue", "RiskLimit",
    "Posture", "Settings", "Subject", "sweep", "param_bounds", "param_ok",
    "posture_resolve", "niosh", "NioshResult", "NioshPoint", "param_keys",
]


_RAD_PER_DEG = math.pi / 180.0  # as math.radians and the tool's deg_to_rad
_M_PER_MM = 1e-3
_M_PER_CM = 1e-2


def __getattr__(name):
    """DEFAULT_WRAP_REDUCTION: the library's default (sm_param_bounds);
    __version__: the loaded library's version (sm_version), which for a pip
    install is the bundled library built from the same sources, the
    version pip records. Read when first asked for, so that importing
    needs no library."""
    if name == "__version__":
        try:
            return version()
        except OSError:  # no library: what pip recorded, if installed
            import importlib.metadata
            try:
                return importlib.metadata.version("spinemech")
            except importlib.metadata.PackageNotFoundError:
                raise AttributeError("__version__: %s" % "no libspinemech could be "
                                     "loaded and the package is not installed") from None
    if name == "DEFAULT_WRAP_REDUCTION":
        return param_bounds("wrap_reduction", si=True)["default"]
    raise AttributeError("module %r has no attribute %r" % (__name__, name))


def version():
    """sm_version() of the loaded library, "MAJOR.MINOR.PATCH"."""
    return _lib.load().sm_version().decode()


def version_number():
    """sm_version_number(): MAJOR*10000 + MINOR*100 + PATCH."""
    return _lib.load().sm_version_number()


def library_path():
    """The path or name the shared library was loaded from."""
    _lib.load()
    return _lib.loaded_path()


def _bad(option, why):
    return InvalidArgumentError(1, strerror(1), why, option)


def _range_text(param, per_unit, unit):
    """The library's range of @p param in the option's units (as the tool
    writes it)."""
    b = param_bounds(param, si=True)
    low, high = b["min"] / per_unit, b["max"] / per_unit
    unit = " " + unit if unit else ""
    if b["min_open"] or b["max_open"]:
        return "%g %s value %s %g%s" % (low, "<" if b["min_open"] else "<=",
                                        "<" if b["max_open"] else "<=", high, unit)
    return "%g to %g%s" % (low, high, unit)


def _bounded(option, value, param, per_unit=1.0, unit=""):
    """A number given in the option's units (@p per_unit SI units each),
    checked against the library's bounds of @p param (sm_param_check)."""
    x = _number(option, value)
    if not param_ok(param, x * per_unit):
        raise _bad(option, "%g is out of range (%s)" % (x, _range_text(param, per_unit,
                                                                        unit)))
    return x


def _max_iter(value):
    """max_iter: a whole number within the library's bounds (sm_param_bounds
    of max_iter, 1 ... 10000; the tool's --max-iter)."""
    x = _number("max_iter", value)
    if x != int(x) or not param_ok("max_iter", x):
        raise _bad("max_iter", "%s is not a whole number within %s"
                   % (_short(value), _range_text("max_iter", 1.0, "")))
    return int(x)


def _number(option, value, low=None, high=None):
    if isinstance(value, bool):
        raise _bad(option, "%r is not a number" % (value,))
    try:
        x = float(value)
    except OverflowError:  # an int beyond the doubles, e.g. 10**400
        raise _bad(option, "%s is not a finite number" % (_short(value),)) from None
    except (TypeError, ValueError):
        raise _bad(option, "%s is not a number" % (_short(value),)) from None
    if not math.isfinite(x):
        raise _bad(option, "%r is not a finite number" % (value,))
    if (low is not None and x < low) or (high is not None and x > high):
        raise _bad(option, "%g is out of range (%g to %g)" % (x, low, high))
    # -0 is zero, as the tool reads it (src/cli/options.c): no "-0 N" echoed
    return 0.0 if x == 0.0 else x


def _short(value, limit=60):
    """repr(value), cut to @p limit characters for a message."""
    text = repr(value)
    return text if len(text) <= limit else text[:limit] + "... (%d characters)" % len(text)


_OPTIONS = ("trunk_flexion", "pelvis_rotation", "lumbar_rotation", "hand_load",
            "hand_load_kg", "hand_load_lb", "wrap",
            "wrap_reduction", "rigid_translation", "method", "cut", "abdominal_emg",
            "model", "backend", "gravity_scale", "emg", "lumbar_partition",
            "hand_position", "max_stress", "cost_exponent", "tolerance",
            "rotation_tolerance", "hand_distance", "body_mass", "body_height", "sex",
            "max_iter")


_OPTIONS_SET = frozenset(_OPTIONS)

_POSTURE_OPTIONS = (("trunk_flexion", "trunk"), ("pelvis_rotation", "pelvis"),
                    ("lumbar_rotation", "lumbar"))


def _posture_error(given, bad, value):
    """The InvalidArgumentError for a posture the library's rule refused
    (sm_posture_resolve): the given rotations passed their own bounds, so a
    pelvis or lumbar refused here was derived from the trunk."""
    deg = value / _RAD_PER_DEG
    rng = _range_text(bad, _RAD_PER_DEG, "deg") if bad else ""
    if bad == "trunk_alone":
        return _bad("trunk_flexion", "%g is out of range without pelvis_rotation or "
                    "lumbar_rotation (%s)" % (given["trunk_flexion"], rng))
    if bad in ("pelvis", "lumbar"):
        return _bad(bad + "_rotation", "%g deg is out of range (%s)" % (deg, rng))
    if bad == "trunk" and param_ok("trunk", value):  # in range: not the sum
        return _bad("trunk_flexion", "%g is not pelvis_rotation + lumbar_rotation "
                    "(%g + %g)" % (given["trunk_flexion"], given["pelvis_rotation"],
                                   given["lumbar_rotation"]))
    return _bad("trunk_flexion", "%g deg is out of range (%s)" % (deg, rng))


def _posture(lc, o):
    """The tool's posture options (docs/cli.md), degrees in, radians to C;
    the rule is the library's (sm_posture_resolve, sm_loadcase_set_def)."""
    given = {k: _bounded(k, o[k], param, _RAD_PER_DEG, "deg")
             for k, param in _POSTURE_OPTIONS if o.get(k) is not None}
    if not given:
        return
    rad = {param: given[k] * _RAD_PER_DEG for k, param in _POSTURE_OPTIONS if k in given}
    _, _, bad, value = posture_resolve(rad, rad.get("trunk", 0.0), rad.get("pelvis", 0.0),
                                       rad.get("lumbar", 0.0))
    if bad is not None or value is not None:
        raise _posture_error(given, bad, value)
    bits = {"trunk": 1, "pelvis": 2, "lumbar": 4}
    _set(lc, "/".join(k for k, _ in _POSTURE_OPTIONS if k in given), lc.set_definition,
         posture_given=sum(bits[p] for p in rad), trunk_rad=rad.get("trunk", 0.0),
         pelvis_rad=rad.get("pelvis", 0.0), lumbar_rad=rad.get("lumbar", 0.0))


def _pair(option, value, n):
    """An n-tuple option (hand_position, tolerance) as a list; the error
    names the option."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") \
            or len(value) != n:
        raise _bad(option, "expected %d values, got %r" % (n, value))
    return list(value)


def _flag(option, value):
    if isinstance(value, bool) or (isinstance(value, int) and value in (0, 1)) \
            or type(value).__name__ == "bool_":
        return bool(value)
    raise _bad(option, "%r is not True or False" % (value,))


def _set(handle, option, method, *args, **kwargs):
    """Calls a setter; a library error names the Python option too."""
    try:
        method(*args, **kwargs)
    except SpinemechError as exc:
        exc.function = option + " (" + exc.function + ")"
        exc.args = (exc._text(),)
        raise


def _open_model(model):
    """(spine, muscles, owned) for the model= option."""
    if model is None:
        return Spine(), Muscles(), True
    if isinstance(model, (tuple, list)) and len(model) == 2:
        spine, muscles = model
        if isinstance(spine, Spine) and isinstance(muscles, Muscles):
            return spine, muscles, False
    if isinstance(model, (str, bytes)) or hasattr(model, "__fspath__"):
        spine, muscles = model_load(model)
        return spine, muscles, True
    raise _bad("model", "expected a model file path or a (Spine, Muscles) pair, got %r"
               % (model,))


def analyze(*, trunk_flexion=None, pelvis_rotation=None, lumbar_rotation=None,
            hand_load=None, hand_load_kg=None, hand_load_lb=None, hand_distance=None,
            wrap=None, wrap_reduction=None,
            rigid_translation=False,
            method="kd", cut=None, abdominal_emg=None, model=None, backend="fast",
            gravity_scale=None, emg=None, lumbar_partition=None, hand_position=None,
            max_stress=None, cost_exponent=None, tolerance=None,
            rotation_tolerance=None, body_mass=None, body_height=None, sex=None,
            max_iter=None, **parameters):
    """Runs one analysis and returns a :class:`Result`.

    The options of ``spinemech analyze`` (docs/cli.md), in its units, with its
    defaults (the paper's lift: 46 deg = pelvis 16 + lumbar 30, 180 N). The
    ranges and defaults quoted below are the library's, which every check
    here reads (:func:`param_bounds`, :func:`posture_resolve`):

    :param trunk_flexion: trunk (T12) rotation, degrees, flexion +; alone,
        pelvis and lumbar follow the library's lumbopelvic rhythm (-30 … 90).
    :param pelvis_rotation: pelvis rotation, degrees (-90 … 90).
    :param lumbar_rotation: total lumbar rotation, degrees (-90 … 90). Two of
        the three give the third; one of pelvis or lumbar alone keeps the
        other's default; nothing: 46 = 16 + 30.
    :param hand_load: weight in the hands, N (0 … 5000); None: 180 N.
    :param hand_load_kg: the load as a mass, kg (× 9.80665 N/kg, standard
        gravity); ``hand_load_lb``: in pounds (0.45359237 kg each); one of
        the three at most. The unit is echoed (``settings.hand_load_input``).
    :param hand_distance: mm, the horizontal distance of the load's line of
        action anterior of the L5-S1 disc centre in the loaded posture
        (−500 … 1200); None: the model's hand placement. Not with
        hand_position.
    :param wrap: "straight", "wrap" (default) or "reduced".
    :param wrap_reduction: reduction of the critical lever arms, 0 ≤ f < 0.5
        (default 0.10); implies wrap="reduced".
    :param rigid_translation: True: axial and shear stiffness × 1000.
    :param method: "kd" (default), "slfbd" or "emg".
    :param cut: disc of the single-level comparator ("L5-S1" by default);
        slfbd and emg only.
    :param abdominal_emg: EMG of RA, EO and IO (0 … 1); emg only.
    :param model: a model-file path or a ``(Spine, Muscles)`` pair
        (borrowed); None: the embedded default model.
    :param backend: "fast" (default) or "ipopt".
    :param gravity_scale: factor on the upper-body gravity (0 … 5).
    :param emg: dict fascicle or group name → EMG fraction.
    :param lumbar_partition: 6 shares of the lumbar rotation, T12-L1 … L5-S1.
    :param hand_position: (anterior_m, below_m) of the hands from T3.
    :param max_stress: maximum active stress, Pa.
    :param cost_exponent: exponent of the load-sharing cost (2 … 10).
    :param tolerance: (force_N, moment_Nm, max_iter) of the KD iteration.
    :param max_iter: the cap of KD iterations alone (a whole number, 1 …
        10000; None: the library's default, 200), as the tool's
        ``--max-iter``; given with ``tolerance``, it replaces its third item.
    :param rotation_tolerance: the posture bound of a released vertebra,
        degrees (0 … 11.2; None: the library's default, 7.2; 0 never
        releases; docs/model.md section 8): each segment, the angle between
        a vertebra and the body below it, within it of its prescribed
        angle, and each vertebra within 11.2 / 7.2 of it (11.2 with the
        default) of its prescribed rotation relative to the pelvis.
    :param body_mass: the subject's body mass, kg (30 … 200); None: 74.
    :param body_height: the subject's body height, cm (120 … 220); None: 177.
    :param sex: "male" (default) or "female". The model is scaled from its
        reference subject (74 kg, 177 cm, male; docs/guide.md, The subject).
    :param parameters: any other parameter of the library under its key
        (``sm_param_key``, SI units), checked against the library's bounds:
        those of ``generic_params()``, the parameters the library has and
        the keywords above do not cover (none in this release), so a
        parameter added to the library is taken here without a change of
        this package. A key that is no parameter raises TypeError.
    :returns: a :class:`Result`, which states the posture
        (``result.posture``), the hand load applied (``result.hand_load_N``),
        where the hands were (``result.hand_distance_mm``) and the settings (``result.settings``) it used.
    :raises InvalidArgumentError: a bad value (the message names the option);
        UnavailableError when the library lacks the feature; InfeasibleError,
        NoConvergenceError, … from sm_solve with sm_solver_errmsg(). Every
        handle is freed before this returns or raises.
    """
    options = dict(trunk_flexion=trunk_flexion, pelvis_rotation=pelvis_rotation,
                   lumbar_rotation=lumbar_rotation, hand_load=hand_load,
                   hand_load_kg=hand_load_kg, hand_load_lb=hand_load_lb,
                   hand_distance=hand_distance, wrap=wrap,
                   wrap_reduction=wrap_reduction, rigid_translation=rigid_translation,
                   method=method, cut=cut, abdominal_emg=abdominal_emg, backend=backend,
                   gravity_scale=gravity_scale, emg=emg,
                   lumbar_partition=lumbar_partition, hand_position=hand_position,
                   max_stress=max_stress, cost_exponent=cost_exponent,
                   tolerance=tolerance, rotation_tolerance=rotation_tolerance,
                   body_mass=body_mass, body_height=body_height, sex=sex,
                   max_iter=max_iter, **parameters)
    spine, muscles, owned = _open_model(model)
    try:
        with Solver(spine, muscles) as solver:
            return _run(solver, options)
    finally:
        if owned:
            muscles.close()
            spine.close()


def _solver_options(o):
    """Checks the solver-side options; returns (method, cut, wrap,
    wrap_reduction, backend)."""
    method = o.get("method")
    method = "kd" if method is None else method
    method = method.lower() if isinstance(method, str) else None
    if method not in METHODS:
        raise _bad("method", "%r is not one of kd, slfbd, emg" % (o.get("method"),))
    if o.get("cut") is not None and method == "kd":
        raise _bad("cut", "needs method='slfbd' or 'emg'")
    if o.get("abdominal_emg") is not None and method != "emg":
        raise _bad("abdominal_emg", "needs method='emg'")
    wrap = o.get("wrap")
    wrap_reduction = param_bounds("wrap_reduction", si=True)["default"]
    if wrap is not None and not isinstance(wrap, str):
        raise _bad("wrap", "%r is not one of straight, wrap, reduced" % (wrap,))
    if wrap is not None and wrap.lower() not in WRAP_MODES:
        raise _bad("wrap", "%r is not one of straight, wrap, reduced" % (wrap,))
    if o.get("wrap_reduction") is not None:
        wrap_reduction = _bounded("wrap_reduction", o["wrap_reduction"], "wrap_reduction")
        if wrap is not None and str(wrap).lower() != "reduced":
            raise _bad("wrap_reduction", "needs wrap='reduced'")
        wrap = "reduced"
    wrap = str(wrap or "wrap").lower()
    backend = o.get("backend")
    backend = "fast" if backend is None else backend
    backend = backend.lower() if isinstance(backend, str) else None
    if backend not in BACKENDS:
        raise _bad("backend", "%r is not one of fast, ipopt" % (o.get("backend"),))
    cut = o.get("cut")  # 0 is T12-L1, "" is no level
    return method, "L5-S1" if cut is None else cut, wrap, wrap_reduction, backend


def _configure(solver, o, method, cut, wrap, wrap_reduction, backend):
    """Sets the solver options of @p o; an option not given keeps the
    library's default (a sweep makes a new solver when they change)."""
    _set(solver, "method/cut", solver.set_method, method, cut)
    _set(solver, "wrap", solver.set_wrap, wrap, wrap_reduction)
    _set(solver, "backend", solver.set_backend, backend)
    rigid = o.get("rigid_translation")
    _set(solver, "rigid_translation", solver.set_rigid_translation,
         False if rigid is None else _flag("rigid_translation", rigid))
    if o.get("max_stress") is not None:
        _set(solver, "max_stress", solver.set_max_stress,
             _number("max_stress", o["max_stress"]))
    if o.get("cost_exponent") is not None:
        _set(solver, "cost_exponent", solver.set_cost_exponent,
             _number("cost_exponent", o["cost_exponent"]))
    if o.get("tolerance") is not None:
        f, m, n = _pair("tolerance", o["tolerance"], 3)
        _set(solver, "tolerance", solver.set_tolerance, f, m, n)
    if o.get("max_iter") is not None:
        # the cap alone (the tool's --max-iter); over tolerance's third item
        _set(solver, "max_iter", solver.set_definition, max_iter=_max_iter(o["max_iter"]))
    if o.get("rotation_tolerance") is not None:
        _set(solver, "rotation_tolerance", solver.set_rotation_tolerance,
             _bounded("rotation_tolerance", o["rotation_tolerance"], "rotation_tolerance",
                      _RAD_PER_DEG, "deg") * _RAD_PER_DEG)
    # the library's parameters without a keyword of their own, every time
    # (a sweep reuses its solver): the value given, else the default
    for key, holder in _generic_params().items():
        if holder == "solver":
            value = (_bounded(key, o[key], key) if o.get(key) is not None
                     else param_bounds(key, si=True)["default"])
            _set(solver, key, solver.set_param, key, value)


# Options that _configure() sets only when given: a solver that served a
# task with other values of them is not reused (sweep).
SOLVER_DEFAULTED = ("max_stress", "cost_exponent", "tolerance", "rotation_tolerance",
                    "max_iter")


def _loadcase(o, lc=None):
    """A new LoadCase with every load-case option of @p o (the caller closes
    it); with @p lc, that load case (EMG inputs never set) set back to the
    defaults and given the options instead (sweep reuses one)."""
    owned = lc is None
    if owned:
        lc = LoadCase()
    else:
        lc.reset()
    try:
        if o.get("lumbar_partition") is not None:
            _set(lc, "lumbar_partition", lc.set_lumbar_partition, o["lumbar_partition"])
        _posture(lc, o)
        if o.get("hand_load") is not None:
            _set(lc, "hand_load", lc.set_hand_load,
                 _bounded("hand_load", o["hand_load"], "hand_load", 1.0, "N"))
        if o.get("hand_distance") is not None and o.get("hand_position") is not None:
            raise _bad("hand_distance", "give hand_distance or hand_position, not both")
        if o.get("hand_distance") is not None:
            _set(lc, "hand_distance", lc.set_hand_distance,
                 _bounded("hand_distance", o["hand_distance"], "hand_distance",
                          _M_PER_MM, "mm") / 1000.0)
        if o.get("hand_position") is not None:
            a, b = _pair("hand_position", o["hand_position"], 2)
            _set(lc, "hand_position", lc.set_hand_position,
                 _number("hand_position", a), _number("hand_position", b))
        if any(o.get(k) is not None for k in ("body_mass", "body_height", "sex")):
            mass = (_bounded("body_mass", o["body_mass"], "body_mass", 1.0, "kg")
                    if o.get("body_mass") is not None else param_bounds("body_mass", si=True)["default"])
            height = (_bounded("body_height", o["body_height"], "body_height", _M_PER_CM,
                               "cm") / 100.0
                      if o.get("body_height") is not None
                      else param_bounds("body_height", si=True)["default"])
            sex = o.get("sex") if o.get("sex") is not None else "male"
            if sex not in ("male", "female"):
                raise _bad("sex", "%r is not one of male, female" % (sex,))
            _set(lc, "subject", lc.set_subject, mass, height, sex)
        if o.get("gravity_scale") is not None:
            _set(lc, "gravity_scale", lc.scale_gravity,
                 _number("gravity_scale", o["gravity_scale"]))
        for key, holder in _generic_params().items():
            if holder == "loadcase" and o.get(key) is not None:
                _set(lc, key, lc.set_param, key, _bounded(key, o[key], key))
        emg = o.get("emg")
        if emg is not None and not hasattr(emg, "items"):
            raise _bad("emg", "expected a mapping of fascicle or group names to "
                       "fractions, got %r" % (emg,))
        for name, frac in (emg or {}).items():
            _set(lc, "emg[%s]" % (name,), lc.set_emg, name, _number("emg", frac))
        if o.get("abdominal_emg") is not None:
            f = _bounded("abdominal_emg", o["abdominal_emg"], "emg")
            for name in ("RA", "EO", "IO"):
                _set(lc, "abdominal_emg", lc.set_emg, name, f)
    except BaseException:
        if owned:
            lc.close()
        raise
    return lc


# N per unit of the hand-load options (as spinemech analyze --hand-load-kg/-lb):
# standard gravity 9.80665 N/kg (3rd CGPM, 1901), 1 lb = 0.45359237 kg (1959)
_HAND_LOAD_UNITS = (("hand_load", "N", 1.0), ("hand_load_kg", "kg", 9.80665),
                    ("hand_load_lb", "lb", 0.45359237 * 9.80665))


def _hand_load_in_newtons(o):
    """(options with hand_load in N, {"value", "unit"} as given or None);
    the load given in kg or lb is checked against the library's range shown
    in that unit."""
    if o.get("hand_load_kg") is None and o.get("hand_load_lb") is None:
        # the common case (newtons or no load), as the general one below
        if o.get("hand_load") is None:
            return o, None
        value = _bounded("hand_load", o["hand_load"], "hand_load", 1.0, "N")
        o = dict(o)
        o.pop("hand_load_kg", None)
        o.pop("hand_load_lb", None)
        o["hand_load"] = value * 1.0
        return o, {"value": value, "unit": "N"}
    given = [(k, unit, n) for k, unit, n in _HAND_LOAD_UNITS if o.get(k) is not None]
    if len(given) > 1:
        raise _bad(given[1][0], "give the hand load in one unit only, not %s and %s"
                   % (given[0][0], given[1][0]))
    key, unit, per_unit = given[0]
    value = _bounded(key, o[key], "hand_load", per_unit, unit)
    o = {k: v for k, v in o.items() if k not in ("hand_load_kg", "hand_load_lb")}
    o["hand_load"] = value * per_unit
    return o, {"value": value, "unit": unit}


def _check_known(o):
    """Raises TypeError naming the options of @p o that neither analyze()
    nor the library's parameter table knows (analyze() and sweep share it)."""
    generic = _generic_keys()
    if all(k in _OPTIONS_SET or k in generic for k in o):
        return
    known = _OPTIONS + generic
    unknown = sorted(set(o) - set(known))
    if unknown:
        raise TypeError("unknown option(s): %s (known: %s)"
                        % (", ".join(unknown), ", ".join(known)))


def _run(solver, o):
    """One analysis of the options @p o on @p solver; a Result or raises."""
    _check_known(o)
    o, load_input = _hand_load_in_newtons(o)
    method, cut, wrap, wrap_reduction, backend = _solver_options(o)
    with _loadcase(o) as lc:
        _configure(solver, o, method, cut, wrap, wrap_reduction, backend)
        with solver.solve(lc) as handle:
            settings = Settings(
                hand_load_N=(None if o.get("hand_load") is None
                             else _number("hand_load", o["hand_load"])),
                hand_load_applied_N=lc.hand_load(), hand_load_input=load_input, wrap=wrap,
                wrap_reduction=wrap_reduction if wrap == "reduced" else None,
                reference_subject=all(o.get(k) is None
                                      for k in ("body_mass", "body_height", "sex")),
                rigid_translation=bool(o.get("rigid_translation") or False),
                backend=backend,
                hand_placement=("distance" if o.get("hand_distance") is not None
                                else "default"),
                abdominal_emg=({k: lc.emg(k) for k in ("RA", "EO", "IO")}
                               if method == "emg" else None),
                max_iter=solver.definition()["max_iter"])
            return Result(handle, lc, settings)


from .sweep import sweep  # noqa: E402  (uses analyze's helpers above)
from .niosh import niosh, NioshResult, NioshPoint  # noqa: E402
