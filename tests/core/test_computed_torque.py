"""Paper 1's Table 3 (mmlab.control.computed_torque): the printed gains with K_p and K_d swapped are exactly a pole
placement at -1, -9.48 and -9.5 rad/s; as printed they leave a lightly damped pair.  The polynomial is expanded
here by hand, independently of numpy.roots."""
import numpy as np
import pytest

from mmlab.control.computed_torque import PAPER1_GAINS, PAPER1_GAINS_AS_PRINTED, closed_loop_poles, natural_pair


def test_the_swapped_gains_are_the_pole_placement_exactly():
    a, b, c = 1.0, 9.48, 9.5  # (s + a)(s + b)(s + c) = s^3 + (a+b+c) s^2 + (ab+bc+ca) s + abc
    assert PAPER1_GAINS["kd"] == pytest.approx(a + b + c, abs=1e-12)
    assert PAPER1_GAINS["kp"] == pytest.approx(a * b + b * c + c * a, abs=1e-12)
    assert PAPER1_GAINS["ki"] == pytest.approx(a * b * c, abs=1e-12)
    assert np.allclose(np.sort(closed_loop_poles(**PAPER1_GAINS).real), [-9.5, -9.48, -1.0], atol=1e-9)
    assert natural_pair(**PAPER1_GAINS) is None
    # the printed table is the same three numbers with K_p and K_d exchanged
    assert PAPER1_GAINS_AS_PRINTED == dict(PAPER1_GAINS, kp=PAPER1_GAINS["kd"], kd=PAPER1_GAINS["kp"])


def test_the_printed_gains_leave_a_slow_lightly_damped_pair():
    pair = natural_pair(**PAPER1_GAINS_AS_PRINTED)
    assert pair["frequency"] == pytest.approx(0.91, abs=0.005)
    assert pair["damping"] == pytest.approx(0.097, abs=0.0005)
    poles = closed_loop_poles(**PAPER1_GAINS_AS_PRINTED)
    assert np.all(poles.real < 0.0)
    # stable, but the pair decays at 0.088 1/s: a time constant of about 11 s, against 1 s for the placement's
    # slowest pole (paper 1's models agree within 5 s)
    assert max(poles.real) == pytest.approx(-pair["damping"] * pair["frequency"], rel=1e-9)
    assert 1.0 / -max(poles.real) == pytest.approx(11.3, abs=0.1)
