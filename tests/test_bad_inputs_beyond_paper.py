"""Bad input to the calibration, controller comparison, chatter study, linear analysis and robust design:
a ValueError naming the parameter, before any expensive work, never a traceback from deep inside."""
import pytest

from npid_lib.experiments import calibration as cal
from npid_lib.experiments import chatter, controllers
from npid_lib.theory import linear_high_gain as lhg
from npid_lib.theory import robust
from npid_lib.theory.design import paper_design


@pytest.mark.parametrize("call, name", [
    (lambda: cal.Model(noise_lsb="a"), "noise_lsb"),
    (lambda: cal.Model(coulomb_scale=float("nan")), "coulomb_scale"),
    (lambda: cal.Model(static_ratio=-1.0), "static_ratio"),
    (lambda: cal.Model("units"), "readings"),
    (lambda: cal.Model((("units",),)), "readings"),
    (lambda: controllers.matched_error_gain(bracket=[1.0, 2.0], xtol=0.0), "xtol"),
    (lambda: controllers.matched_error_gain(bracket=(1.0,)), "bracket"),
    (lambda: controllers.run_controller("linear_pid", freq="fast"), "freq"),
    (lambda: controllers.run_controller("linear_pid", freq=(0.0,)), "freq"),
    (lambda: chatter.chatter_study(max_error_price=float("nan")), "max_error_price"),
    (lambda: lhg.loop_transfer_function(paper_design().K0, a0="x"), "a0"),
    (lambda: lhg.analyse_gain(1.0, 1e-3, 1e-2, b=-1.0), "b"),
    (lambda: lhg.disturbance_response(paper_design().K0, dt_s="x"), "dt_s"),
    (lambda: robust.certified_scale(paper_design().P, tol=0.0), "tol"),
    (lambda: robust.certified_scale(paper_design().P, box="x"), "box"),
    (lambda: robust.lmi_feasible_scale(solver="MOSEKX"), "solver"),
    (lambda: robust.lmi_feasible_scale(box=None), "box"),
])
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=rf"^{name}:"):
        call()
