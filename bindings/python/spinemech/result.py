"""Result: a plain-Python copy of everything in an sm_result, and of what
was analysed (posture, hand load, settings).

The names and units are those of the tool's JSON (docs/cli.md): forces in N
per side, moments in N·m, the gain in MPa; the records keep poses in metres
and radians (``to_dict()`` gives the JSON's millimetres and degrees). The
records are dataclasses; each can also be read like a mapping
(``disc["compression_N"]``, ``dict(disc)``).
"""

import dataclasses
import math
from dataclasses import dataclass
from typing import Optional

import numpy as np  # required: the array properties are numpy arrays

from .handles import LEVELS, BODIES, risk_limits, risk_fractions


class _Fields:
    """Mapping-style access to a dataclass's fields."""

    def keys(self):
        return [f.name for f in dataclasses.fields(self)]

    def __getitem__(self, key):
        if key not in self.keys():
            raise KeyError(key)
        return getattr(self, key)

    def __contains__(self, key):
        return key in self.keys()

    def __iter__(self):
        return iter(self.keys())

    def get(self, key, default=None):
        return getattr(self, key) if key in self.keys() else default

    def items(self):
        return [(k, getattr(self, k)) for k in self.keys()]

    def to_dict(self):
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class Disc(_Fields):
    """Loads of one disc in its local frame at mid-height, and their
    fractions of the published limits (docs/guide.md, Risk limits)."""
    level: str
    compression_N: float        # positive compressive
    shear_N: float              # anterior +
    moment_Nm: float            # flexion +: the passive moment the segment carries
    external_moment_Nm: float   # net moment of gravity and hand load above, flexion +
    compression_action_limit_fraction: float               # C / 3400 N
    compression_maximum_permissible_limit_fraction: float  # C / 6400 N
    shear_frequent_limit_fraction: float                   # |S| / 700 N
    shear_occasional_limit_fraction: float                 # |S| / 1000 N


@dataclass(frozen=True)
class Muscle(_Fields):
    """Force of one fascicle, one side."""
    name: str
    insertion: str
    force_N: float
    active_N: float
    passive_N: float
    length_m: float
    at_lower_bound: bool


@dataclass(frozen=True)
class WrapContact(_Fields):
    """Contact force of a wrapping global muscle on a vertebra, one side,
    global frame (x anterior, z superior)."""
    muscle: str
    level: str
    fx_N: float
    fz_N: float


@dataclass(frozen=True)
class Pose(_Fields):
    """Deformed pose of one body; rotation_deviation_rad is non-zero only
    for a vertebra the KD iteration released."""
    body: str
    x_m: float
    z_m: float
    theta_rad: float
    dx_m: float
    dz_m: float
    rotation_deviation_rad: float


@dataclass(frozen=True)
class LevelResidual(_Fields):
    """KD equilibrium residual at one body (sm_result_level_residual)."""
    body: str
    moment_Nm: float
    force_N: float
    rotation_deviation_deg: float
    strength_demand_percent: float = 0.0  # of its fascicles' capacity (docs/model.md section 9)


@dataclass(frozen=True)
class LevelValue(_Fields):
    """A per-level comparator value (IEV or compression error, percent);
    None where the index is undefined (no external moment / no own
    compression at that level), as the tool's JSON null."""
    level: str
    value: Optional[float]


@dataclass(frozen=True)
class RiskLimit(_Fields):
    """A published limit as the library holds it (sm_risk_limit_get)."""
    name: str
    load: str      # "compression" or "shear"
    limit_N: float
    source: str


@dataclass(frozen=True)
class Posture(_Fields):
    """The posture analysed, as read back from the load case, degrees."""
    trunk_deg: float
    pelvis_deg: float
    lumbar_deg: float


@dataclass(frozen=True)
class Subject(_Fields):
    """The subject analysed, as read back from the load case."""
    body_mass_kg: float
    body_height_cm: float
    sex: str         # "male" or "female"
    reference: bool  # True: the model's reference subject, never set


@dataclass(frozen=True)
class Settings(_Fields):
    """What the analysis was asked for beyond the posture."""
    hand_load_N: Optional[float]   # as given; None: the library's default
    hand_load_applied_N: float     # the load the library applied
    wrap: str
    wrap_reduction: Optional[float]  # None unless wrap == "reduced"
    rigid_translation: bool
    backend: str
    hand_placement: str              # "distance" (hand_distance given) or "default"
    abdominal_emg: Optional[dict]    # {"RA", "EO", "IO"} for method "emg"
    reference_subject: bool = True   # no body_mass/body_height/sex given
    max_iter: Optional[int] = None   # the cap of KD iterations the solver used
    hand_load_input: Optional[dict] = None  # {"value", "unit": "N"/"kg"/"lb"} as given


class Result:
    """What one analysis computed, and what was analysed. Attributes:

    - ``method`` ("kd", "slfbd", "emg"), ``cut`` (level name or None),
      ``converged`` (bool), ``iterations`` (int),
      ``max_residual_moment_Nm``, ``max_residual_force_N``, ``solve_time_s``;
    - ``posture_departure_deg`` and ``posture_departure_level`` (the largest
      departure of a vertebra from its prescribed rotation, relative to the
      pelvis, and where; 0 and None when none departs), ``strength_demand_percent`` and
      ``strength_demand_level`` (the largest share of a level's muscle
      capacity the task uses, and where; docs/model.md section 9), as the
      tool's JSON keys;
    - ``posture`` (:class:`Posture`: trunk, pelvis, lumbar in degrees),
      ``subject`` (:class:`Subject`: body mass kg, height cm, sex),
      ``hand_load_N`` (the load applied, N), ``hand_distance_mm`` (the
      hands anterior of the L5-S1 disc centre in the final configuration),
      ``settings`` (:class:`Settings`);
    - ``discs``: 6 :class:`Disc` T12-L1 … L5-S1 with ``compression_N``
      (positive compressive), ``shear_N`` (anterior +), ``moment_Nm``
      (flexion +, the passive moment the segment carries) in each disc's
      local frame at mid-height, ``external_moment_Nm`` (the net moment of
      gravity and hand load above the disc about its centre, flexion +;
      the "L5/S1 moment" of 3DSSPP/NIOSH at L5-S1), and the load
      as a fraction of each published limit:
      ``compression_action_limit_fraction`` (C / 3400 N),
      ``compression_maximum_permissible_limit_fraction`` (C / 6400 N),
      ``shear_frequent_limit_fraction`` (|S| / 700 N),
      ``shear_occasional_limit_fraction`` (|S| / 1000 N);
    - ``risk_limits``: the four :class:`RiskLimit` (``name``, ``load``,
      ``limit_N``, ``source``) as the library holds them;
    - ``muscles``: one :class:`Muscle` per fascicle (one side);
    - ``wrap_contacts``: :class:`WrapContact` (global frame, one side);
    - ``iev_percent``, ``compression_error_percent``: :class:`LevelValue` at
      every level but the cut (empty for KD; the latter SLFBD only);
    - ``gain_MPa`` (EMG only, else None);
    - ``poses``: one :class:`Pose` per body S1 … T12 (metres, radians);
      ``level_residuals``: :class:`LevelResidual` T12 … L5;
    - numpy arrays: ``compression_N``, ``shear_N``, ``moment_Nm`` (6,),
      ``external_moment_Nm`` (6,), ``force_N``, ``active_N``, ``passive_N``
      (fascicles,), ``iev`` (6,),
      NaN where not defined), ``pose_xz_m`` (7, 2), ``pose_theta_rad`` (7,),
      ``risk_fraction`` (6, 4: levels × limits).
    """

    def __init__(self, handle, loadcase=None, settings=None):
        self.method = handle.method()
        self.cut = handle.cut()
        self.converged = handle.converged()
        self.iterations = handle.iterations()
        self.max_residual_moment_Nm, self.max_residual_force_N = handle.residual()
        self.solve_time_s = handle.time()
        self.risk_limits = [RiskLimit(**l) for l in risk_limits()]
        self.discs = []
        for i, level in enumerate(LEVELS):
            c, s, m = handle.disc(i)
            self.discs.append(Disc(level=level, compression_N=c, shear_N=s, moment_Nm=m,
                                   external_moment_Nm=handle.external_moment(i),
                                   **risk_fractions(c, s, m)))
        # where the hands were in the final configuration, whichever rule
        # placed them (mm anterior of the L5-S1 disc centre)
        self.hand_distance_mm = handle.hand_distance() * 1000.0
        self.muscles = [Muscle(**handle.muscle(i)) for i in range(handle.muscle_count())]
        self.wrap_contacts = [WrapContact(**handle.wrap_contact(i))
                              for i in range(handle.wrap_count())]
        self.poses = [Pose(body=body, **handle.pose(i)) for i, body in enumerate(BODIES)]
        self.level_residuals = []
        for b in range(len(BODIES) - 1, 0, -1):  # T12 ... L5, as the JSON
            m, f = handle.level_residual(b)
            self.level_residuals.append(LevelResidual(
                body=BODIES[b], moment_Nm=m, force_N=f,
                rotation_deviation_deg=math.degrees(self.poses[b].rotation_deviation_rad),
                strength_demand_percent=100.0 * handle.level_strength_demand(b)))
        # what an ergonomist reads first (docs/model.md section 9)
        rad, self.posture_departure_level = handle.posture_departure()
        self.posture_departure_deg = math.degrees(rad)
        demand, self.strength_demand_level = handle.strength_demand()
        self.strength_demand_percent = 100.0 * demand
        self.iev_percent = []
        self.compression_error_percent = []
        if self.method != "kd":
            for i, level in enumerate(LEVELS):
                if level == self.cut:
                    continue
                self.iev_percent.append(LevelValue(level=level, value=handle.iev(i)))
                if self.method == "slfbd":
                    self.compression_error_percent.append(
                        LevelValue(level=level, value=handle.compression_error(i)))
        self.gain_MPa = handle.gain() / 1.0e6 if self.method == "emg" else None
        self.posture = None
        self.hand_load_N = None
        self.subject = None
        if loadcase is not None:
            p, l, t = loadcase.posture()
            self.posture = Posture(trunk_deg=math.degrees(t), pelvis_deg=math.degrees(p),
                                   lumbar_deg=math.degrees(l))
            self.hand_load_N = loadcase.hand_load()
            mass, height, sex = loadcase.subject()
            self.subject = Subject(body_mass_kg=mass, body_height_cm=height * 100.0, sex=sex,
                                   reference=settings.reference_subject
                                   if settings is not None else True)
        self.settings = settings

    # ---- arrays -----------------------------------------------------------
    @property
    def levels(self):
        return list(LEVELS)

    def _array(self, records, key):
        return np.asarray([getattr(r, key) for r in records], dtype=float)

    @property
    def compression_N(self):
        return self._array(self.discs, "compression_N")

    @property
    def shear_N(self):
        return self._array(self.discs, "shear_N")

    @property
    def moment_Nm(self):
        return self._array(self.discs, "moment_Nm")

    @property
    def external_moment_Nm(self):
        return self._array(self.discs, "external_moment_Nm")

    @property
    def risk_fraction(self):
        """(6, 4): each level's load over each limit, in risk_limits order."""
        return np.asarray([[getattr(d, l.name + "_fraction") for l in self.risk_limits]
                           for d in self.discs], dtype=float)

    @property
    def muscle_names(self):
        return [m.name for m in self.muscles]

    @property
    def force_N(self):
        return self._array(self.muscles, "force_N")

    @property
    def active_N(self):
        return self._array(self.muscles, "active_N")

    @property
    def passive_N(self):
        return self._array(self.muscles, "passive_N")

    @property
    def iev(self):
        by_level = {r.level: r.value for r in self.iev_percent}
        values = (by_level.get(level) for level in LEVELS)
        return np.asarray([math.nan if v is None else v for v in values], dtype=float)

    @property
    def pose_xz_m(self):
        return np.asarray([[p.x_m, p.z_m] for p in self.poses], dtype=float)

    @property
    def pose_theta_rad(self):
        return self._array(self.poses, "theta_rad")

    # ---- tables (pandas) ---------------------------------------------------
    def to_frame(self):
        """A pandas DataFrame with one row per disc, T12-L1 … L5-S1 (the
        index is the level): ``compression_N``, ``shear_N``, ``moment_Nm``,
        ``external_moment_Nm`` and the four ``<limit>_fraction`` columns of
        :class:`Disc`."""
        import pandas as pd
        frame = pd.DataFrame([d.to_dict() for d in self.discs])
        return frame.set_index("level")

    def muscles_frame(self):
        """A pandas DataFrame with one row per fascicle (one side; the index
        is the name): ``insertion``, ``force_N``, ``active_N``,
        ``passive_N``, ``length_m``, ``at_lower_bound`` (bool)."""
        import pandas as pd
        columns = [f.name for f in dataclasses.fields(Muscle)]
        frame = pd.DataFrame([m.to_dict() for m in self.muscles], columns=columns)
        return frame.astype({"at_lower_bound": bool}).set_index("name")

    # ---- look-ups ---------------------------------------------------------
    def disc(self, level):
        for d in self.discs:
            if d.level.lower() == str(level).lower():
                return d
        raise KeyError(level)

    def muscle(self, name):
        for m in self.muscles:
            if m.name == name:
                return m
        raise KeyError(name)

    def to_dict(self):
        """The keys and numbers of the tool's ``analyze --json`` for the same
        options, except the timing (``solve_time_s``, which differs from run
        to run), ``version`` and the vertebra-frame components of the wrap
        contacts (the tool's own geometry)."""
        out = {
            "method": self.method,
            "cut": self.cut,
            "converged": self.converged,
            "iterations": self.iterations,
            "max_residual_moment_Nm": self.max_residual_moment_Nm,
            "max_residual_force_N": self.max_residual_force_N,
            "level_residuals": [r.to_dict() for r in self.level_residuals],
            "posture_departure_deg": self.posture_departure_deg,
            "posture_departure_level": self.posture_departure_level,
            "strength_demand_percent": self.strength_demand_percent,
            "strength_demand_level": self.strength_demand_level,
            "discs": [d.to_dict() for d in self.discs],
            "risk_limits": [l.to_dict() for l in self.risk_limits],
            "hand_distance_mm": self.hand_distance_mm,
            "muscles": [{"name": m.name, "insertion": m.insertion, "force_N": m.force_N,
                         "active_N": m.active_N, "passive_N": m.passive_N,
                         "at_lower_bound": m.at_lower_bound,
                         "length_mm": m.length_m * 1000.0} for m in self.muscles],
            "wrap_contacts": [c.to_dict() for c in self.wrap_contacts],
            "iev_percent": [r.to_dict() for r in self.iev_percent],
            "gain_MPa": self.gain_MPa,
            "poses": [{"body": p.body, "x_mm": p.x_m * 1000.0, "z_mm": p.z_m * 1000.0,
                       "theta_deg": math.degrees(p.theta_rad), "dx_mm": p.dx_m * 1000.0,
                       "dz_mm": p.dz_m * 1000.0} for p in self.poses],
        }
        if self.method == "slfbd":
            out["compression_error_percent"] = [r.to_dict()
                                                for r in self.compression_error_percent]
        if self.posture is not None:
            out["posture"] = self.posture.to_dict()
            out["hand_load_applied_N"] = self.hand_load_N
            out["subject"] = self.subject.to_dict()
        if self.settings is not None:
            s = self.settings
            out["hand_load_N"] = s.hand_load_N
            out["hand_load_input"] = (None if s.hand_load_input is None
                                      else dict(s.hand_load_input))
            out["wrap"] = s.wrap
            out["wrap_reduction"] = s.wrap_reduction
            out["rigid_translation"] = s.rigid_translation
            out["backend"] = s.backend
            out["hand_placement"] = s.hand_placement
            if s.max_iter is not None:
                out["max_iter"] = s.max_iter
            if s.abdominal_emg is not None:
                out["abdominal_emg"] = dict(s.abdominal_emg)
        return out

    def __repr__(self):
        where = ""
        if self.posture is not None:
            where = " trunk %.1f deg, %.0f N" % (self.posture.trunk_deg, self.hand_load_N)
        return ("<spinemech.Result %s%s%s converged=%s iterations=%d "
                "L5-S1 compression %.1f N>" % (
                    self.method, " cut " + self.cut if self.cut else "", where,
                    self.converged, self.iterations, self.discs[-1].compression_N))


class Record(dict):
    """Kept for older code: a dict whose keys are also attributes."""

    def __getattr__(self, key):
        try:
            return self[key]
        except KeyError:
            raise AttributeError(key) from None

    def __repr__(self):
        return "Record(%s)" % ", ".join("%s=%r" % kv for kv in self.items())
