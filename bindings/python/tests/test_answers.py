"""What a result and a refusal tell an ergonomist, in Python (issue 21 items 3-6):
the largest posture departure, the strength demand, ``max_iter=``, and the exception's
``error_code``, reason, level, demand and external moment, each against the tool's JSON."""
import json
import math
import pickle
import subprocess

import pytest

REFUSED = dict(trunk_flexion=0, hand_load=1000, hand_distance=600)  # beyond any strength


def tool_json(tool, **options):
    args = [tool, "analyze", "--json"]
    for k, v in options.items():
        args += ["--" + k.replace("_", "-"), str(v)]
    p = subprocess.run(args, capture_output=True, text=True)
    return p.returncode, json.loads(p.stdout) if p.stdout else None


@pytest.mark.parametrize("options", [dict(trunk_flexion=20, hand_load=0),
                                     dict(trunk_flexion=0, hand_load=100, hand_distance=450),
                                     dict(trunk_flexion=45, hand_load=150, hand_distance=300)])
def test_answers_equal_the_tools(spinemech, tool, options):
    code, doc = tool_json(tool, **options)
    if code != 0:
        pytest.skip("not answered by this model: %s" % doc.get("error_code"))
    r = spinemech.analyze(**options)
    for key in ("posture_departure_deg", "posture_departure_level",
                "strength_demand_percent", "strength_demand_level"):
        # cJSON prints 15 digits when they read back within its epsilon
        assert getattr(r, key) == pytest.approx(doc[key], rel=1e-14), key
        assert r.to_dict()[key] == pytest.approx(doc[key], rel=1e-14)
    assert r.settings.max_iter == doc["max_iter"] == 200
    assert [x.strength_demand_percent for x in r.level_residuals] == pytest.approx(
        [x["strength_demand_percent"] for x in doc["level_residuals"]], rel=1e-14)
    assert 0.0 <= r.strength_demand_percent <= 100.0
    assert r.strength_demand_percent == max(x.strength_demand_percent
                                            for x in r.level_residuals)
    worst = max((x.rotation_deviation_deg for x in r.level_residuals), key=abs)
    assert r.posture_departure_deg == worst


def test_refusal_attributes_equal_the_tools(spinemech, tool):
    code, doc = tool_json(tool, **REFUSED)
    assert code == 1 and doc["status"] == "error"
    with pytest.raises(spinemech.InfeasibleError) as info:
        spinemech.analyze(**REFUSED)
    exc = info.value
    assert exc.error_code == doc["error_code"]
    assert exc.error_code in ("beyond_strength", "posture_bound")
    assert exc.level == doc["level"] and exc.level in ("L5", "L4", "L3", "L2", "L1", "T12")
    assert exc.strength_demand_percent == pytest.approx(doc["strength_demand_percent"],
                                                        rel=1e-14)
    assert exc.strength_demand_percent > 100.0
    assert exc.external_moment_Nm == pytest.approx(doc["external_moment_Nm"], rel=1e-14)
    assert exc.external_moment_Nm > 1000 * 0.6 * 0.99
    assert exc.reason == doc["reason"] and exc.detail.startswith(exc.reason)
    # pickling (Dask workers) keeps them
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is type(exc)
    assert (back.error_code, back.level, back.external_moment_Nm) == \
        (exc.error_code, exc.level, exc.external_moment_Nm)


# Upright, 60 N held 400 mm out, a 0.5 deg bound: L3 lacks a flexion no fascicle inserted
# there gives (its required over capacity is infinite); the refusal still names a finite
# demand (that of the muscles carrying the task) and the departure it needed (issue 21's
# done-when: level, demand in %, external moment, error_code for every refusal).
NO_DIRECTION = dict(trunk_flexion=0, hand_load=60, hand_distance=400, rotation_tolerance=0.5)


def test_refusal_without_a_direction_has_a_finite_demand(spinemech):
    with pytest.raises(spinemech.InfeasibleError) as info:
        spinemech.analyze(**NO_DIRECTION)
    exc = info.value
    assert exc.error_code == "posture_bound" and exc.level in ("L1", "L2", "L3")
    assert math.isfinite(exc.strength_demand_percent)
    assert 0.0 < exc.strength_demand_percent <= 100.0
    assert exc.strength_demand_level in ("L5", "L4", "L3", "L2", "L1", "T12")
    # the posture bound (docs/model.md section 8): a segment's is the tolerance, a
    # vertebra's relative to the pelvis 11.2 / 7.2 of it; the reason names which
    assert exc.posture_bound_deg in (pytest.approx(0.5, rel=1e-12),
                                     pytest.approx(0.5 * 11.2 / 7.2, rel=1e-12))
    assert exc.posture_departure_deg < -exc.posture_bound_deg  # short of flexion: extends
    assert exc.external_moment_Nm > 60 * 0.4
    assert (exc.reason.startswith("the spine would have to turn %s " % exc.level)
            or exc.reason.startswith("the spine would have to bend the "))
    assert " %.0f %% " % exc.strength_demand_percent in exc.reason
    back = pickle.loads(pickle.dumps(exc))
    assert (back.strength_demand_percent, back.strength_demand_level,
            back.posture_departure_deg, back.posture_bound_deg) == \
        (exc.strength_demand_percent, exc.strength_demand_level,
         exc.posture_departure_deg, exc.posture_bound_deg)
    rows = spinemech.sweep([dict(NO_DIRECTION)])
    assert rows["error_strength_demand_percent"][0] == exc.strength_demand_percent
    assert rows["error_strength_demand_level"][0] == exc.strength_demand_level
    assert rows["error_posture_departure_deg"][0] == exc.posture_departure_deg
    assert rows["error_posture_bound_deg"][0] == exc.posture_bound_deg


def test_max_iter(spinemech):
    r = spinemech.analyze(trunk_flexion=20, hand_load=0, max_iter=60)
    assert r.settings.max_iter == 60 and r.to_dict()["max_iter"] == 60
    with pytest.raises(spinemech.NoConvergenceError) as info:
        spinemech.analyze(trunk_flexion=20, hand_load=50, max_iter=2)
    assert info.value.error_code == "no_convergence"
    assert info.value.level is None and info.value.external_moment_Nm > 0
    b = spinemech.param_bounds("max_iter")
    for bad in (0, b["max"] + 1, 2.5, "x", True):
        with pytest.raises(spinemech.InvalidArgumentError) as info:
            spinemech.analyze(trunk_flexion=20, hand_load=0, max_iter=bad)
        assert info.value.error_code == "invalid_input"


def test_exception_codes_of_every_class(spinemech):
    for cls, code in ((spinemech.InvalidArgumentError, "invalid_input"),
                      (spinemech.InfeasibleError, "beyond_strength"),
                      (spinemech.NoConvergenceError, "no_convergence"),
                      (spinemech.ParseError, "parse_error")):
        assert cls.error_code == code


def test_sweep_columns(spinemech):
    rows = spinemech.sweep([dict(trunk_flexion=20, hand_load=0),
                            dict(REFUSED), dict(trunk_flexion=20, hand_load=0, max_iter=0)])
    assert list(rows["status"]) == ["ok", "error", "error"]
    assert rows["error_code"][0] is None
    assert rows["error_code"][1] in ("beyond_strength", "posture_bound")
    assert rows["error_strength_demand_percent"][1] > 100
    assert rows["error_code"][2] == "invalid_input"
    assert 0 < rows["strength_demand_percent"][0] <= 100
    assert math.isnan(rows["strength_demand_percent"][1])
