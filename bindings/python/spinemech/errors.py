"""Exceptions: one class per sm_status, all derived from SpinemechError."""

# sm_status values (include/spinemech.h); new codes are only added at the end.
OK = 0
E_INVALID = 1
E_NOMEM = 2
E_INFEASIBLE = 3
E_NOCONVERGE = 4
E_IO = 5
E_PARSE = 6
E_BACKEND = 7


class SpinemechError(Exception):
    """A libspinemech call returned a status other than SM_OK.

    Attributes: ``status`` (the sm_status integer), ``strerror`` (the
    library's generic text, sm_strerror), ``detail`` (the handle's detailed
    message, e.g. sm_solver_errmsg; may be ""), ``function`` (the C function
    or Python argument that failed). ``str(exc)`` is
    "<function>: <strerror>: <detail>" (the function named once, also when
    the library's detail opens with it). Pickling keeps the class and every
    attribute (a Dask worker's error arrives as the same class).

    What a program can act on (docs/cli.md, "Errors a program can act on"):
    ``error_code``, the stable code of the failure ("invalid_input",
    "beyond_strength", "posture_bound", "no_convergence", …: the tool's
    ``error_code``, sm_solver_failure_code); for a refused analysis also
    ``reason`` (the plain reason the message opens with), ``level`` (the
    body whose muscles lacked moment, "L5" … "T12"),
    ``strength_demand_percent`` and ``strength_demand_level`` (the
    refusal's strength demand, %, and where: the moment required at
    ``level`` over the capacity that way, > 100; where no muscle there gives
    that way, the largest demand of a level in the state the analysis ended
    in), ``external_moment_Nm`` (the task's net external moment at L5-S1
    in its prescribed posture: every body at its prescribed rotation, the
    passive spine undeformed), and for "posture_bound"
    ``posture_departure_deg`` and ``posture_bound_deg`` (the departure
    that passes the posture bound, flexion +, signed as the iteration
    found it: how far ``level`` would have had to turn from its prescribed
    rotation relative to the pelvis, or how far the segment the reason
    names ("bend the L1-L2 segment ...") would have had to bend from its
    prescribed angle; and
    that bound: the rotation tolerance for a segment, 11.2 / 7.2 of it for
    a vertebra relative to the pelvis; docs/cli.md); None where not
    known.
    """

    status = None
    error_code = None  # each class: the code of its status (CODE_OF_STATUS)
    reason = None
    level = None
    strength_demand_percent = None
    strength_demand_level = None
    external_moment_Nm = None
    posture_departure_deg = None
    posture_bound_deg = None

    def __init__(self, status, strerror, detail="", function=""):
        self.status = status
        self.strerror = strerror
        self.detail = detail or ""
        self.function = function
        super().__init__(self._text())

    def _text(self):
        detail = self.detail
        # the library's message may open with the function's name: say it once
        for name in (self.function, self.function.split(" (")[-1].rstrip(")")):
            if name and detail.startswith(name + ": "):
                detail = detail[len(name) + 2:]
        return ": ".join(p for p in (self.function, self.strerror, detail) if p)

    def __reduce__(self):
        # Exception's own pickling calls cls(*self.args) with the one message
        # string, which this __init__ does not take: a Dask or multiprocessing
        # worker's error would arrive as a plain Exception (or fail to
        # unpickle). Rebuild the same class from its four fields instead.
        return (_rebuild, (type(self), self.status, self.strerror, self.detail,
                           self.function, self.args), dict(self.__dict__))


class InvalidArgumentError(SpinemechError, ValueError):
    """SM_E_INVALID: an argument is NULL, not finite or out of range."""
    status = E_INVALID
    error_code = "invalid_input"


class UnavailableError(InvalidArgumentError):
    """The loaded library does not provide the feature (a comparator not yet
    implemented, model files not supported by this build). Raised when the
    library answers SM_E_INVALID with a message saying so, or when a C
    function is missing from the library."""


class OutOfMemoryError(SpinemechError, MemoryError):
    """SM_E_NOMEM."""
    status = E_NOMEM
    error_code = "out_of_memory"


class InfeasibleError(SpinemechError):
    """SM_E_INFEASIBLE: a required moment exceeds the muscles' capacity. The
    message opens with a plain reason, then the net external moment and the
    detail naming the level and both moments; ``error_code`` is
    "beyond_strength" or "posture_bound"."""
    status = E_INFEASIBLE
    error_code = "beyond_strength"


class NoConvergenceError(SpinemechError):
    """SM_E_NOCONVERGE: an iteration did not reach its tolerance."""
    status = E_NOCONVERGE
    error_code = "no_convergence"


class SpinemechIOError(SpinemechError, OSError):
    """SM_E_IO: a file could not be read or written."""
    status = E_IO
    error_code = "io_error"


class ParseError(SpinemechError):
    """SM_E_PARSE: a model file is malformed."""
    status = E_PARSE
    error_code = "parse_error"


class BackendError(SpinemechError):
    """SM_E_BACKEND: the optimisation backend failed."""
    status = E_BACKEND
    error_code = "backend_failure"


def _rebuild(cls, status, strerror, detail, function, args):
    """The unpickling side of SpinemechError.__reduce__."""
    exc = cls(status, strerror, detail, function)
    exc.status = status
    exc.args = args
    return exc


BY_STATUS = {
    E_INVALID: InvalidArgumentError,
    E_NOMEM: OutOfMemoryError,
    E_INFEASIBLE: InfeasibleError,
    E_NOCONVERGE: NoConvergenceError,
    E_IO: SpinemechIOError,
    E_PARSE: ParseError,
    E_BACKEND: BackendError,
}

# Phrases by which the library says a feature is missing rather than an
# argument wrong (lib/slfbd.c: "single-level comparators are not available yet").
_UNAVAILABLE_PHRASES = ("not available", "not supported", "not implemented",
                        "unavailable")


def is_unavailable_message(text):
    text = (text or "").lower()
    return any(p in text for p in _UNAVAILABLE_PHRASES)


def error_for(status, strerror, detail, function):
    """The exception object for a failed call."""
    cls = BY_STATUS.get(status, SpinemechError)
    if cls is InvalidArgumentError and is_unavailable_message(detail):
        cls = UnavailableError
    exc = cls(status, strerror, detail, function)
    if cls is SpinemechError:
        exc.status = status
    return exc
