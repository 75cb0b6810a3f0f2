"""LQ design (IV.3)-(IV.5), the stability condition (IV.4), the Beard-Jones filter."""

import numpy as np
import pytest

from swqa_core.design.beard_jones import coefficients_from_poles, design_beard_jones
from swqa_core.design.controller_design import DesignConfig, FilterConfig, design_controller
from swqa_core.errors import DesignError
from swqa_core.design.linear_model import input_matrix, model_matrices
from swqa_core.design.lq_design import lq_design, stability_margins
from swqa_core.paper_values import ABAR_V2, EIG_V5, F_V4, TABLE_I

Q0 = np.diag([1, 1, 1, 1, 2, 2.0])
R = np.diag([1 / 20, 1.0])


@pytest.fixture(scope="module")
def printed(model):
    return lq_design(ABAR_V2, input_matrix(model.params), Q0, R)


def test_scalar_lqr_by_hand():
    """dx/dt = a x + b u: P = (a + sqrt(a^2 + b^2 q / r)) r / b^2, K = b P / r."""
    a, b, q, r = 0.5, 2.0, 3.0, 0.7
    d = lq_design([[a]], [[b]], [[q]], [[r]])
    p = (a + np.sqrt(a * a + b * b * q / r)) * r / b ** 2
    assert d.p0[0, 0] == pytest.approx(p) and d.gain[0, 0] == pytest.approx(b * p / r)


def test_riccati_residual(printed):
    assert printed.riccati_residual <= 1e-9


def test_gain_reproduces_v4(printed):
    assert np.all(np.abs(printed.gain - F_V4) <= 1e-3 * np.abs(F_V4))


def test_eigenvalues_reproduce_v5(printed):
    eig = printed.closed_loop_eigenvalues
    assert eig.real.max() < 0.0
    for expected in EIG_V5:
        assert np.min(np.abs(eig - expected)) <= 0.01


def test_table_i_with_paper_model(paper_path, model):
    models = model_matrices(paper_path, "paper")
    design = lq_design(models[10], input_matrix(model.params), Q0, R)
    margins = stability_margins(design, models[1:])
    assert np.all(np.abs(margins - TABLE_I) <= 0.02)
    assert margins[-1] == pytest.approx(1.0)   # A-bar = A_q10: (IV.4) reduces to lambda_min(Q0)


def test_stability_check_names_the_failing_k(paper_path):
    """With the paper's model, lambda_1* is -0.0011: (IV.4) fails at k = 1 (docs/)."""
    with pytest.raises(DesignError, match=r"k=1 \(lambda_k\*=-0.00"):
        design_controller(paper_path, DesignConfig(abar="paper"))
    loose = design_controller(paper_path, DesignConfig(abar="paper"), enforce=False)
    assert loose.margins[1] < 0 < loose.margins[2]


def test_default_design_passes_on_the_jacobian_model(paper_path):
    d = design_controller(paper_path, DesignConfig(abar="printed", check_model="jacobian"))
    assert np.all(d.margins[1:] > 0) and d.margins[0] < 0   # hover t_0: not in (IV.4)


def test_coefficients_from_poles():
    g = coefficients_from_poles(4.25, 5.51, 6.0)
    assert (g.k11, g.k12) == pytest.approx((8.5, 18.0625))
    assert (g.k21, g.k22, g.k23, g.k24) == pytest.approx((77.14, 1851.9661, 14051.8687,
                                                          33182.4842), rel=1e-7)


@pytest.mark.parametrize("abar", ["printed", "jacobian"])
def test_filter_places_the_designed_poles(paper_path, model, printed, abar):
    b = input_matrix(model.params)
    if abar == "printed":
        base, gain = ABAR_V2, printed.gain
    else:
        a = model_matrices(paper_path, "jacobian")[10]
        base, gain = a, lq_design(a, b, Q0, R).gain
    f = design_beard_jones(base, b, gain, coefficients_from_poles(4.25, 5.51, 6.0))
    expected = np.array([-33.06, -33.06, -5.51, -5.51, -4.25, -4.25])
    assert np.allclose(np.sort(f.eigenvalues.real), expected, atol=1e-6)
    assert np.allclose(f.eigenvalues.imag, 0.0, atol=1e-6)
    h = -f.k_o[:0]  # shapes only
    assert f.k_o.shape == (6, 2) and f.h_left.shape == (2, 2) and h.shape == (0, 2)


def test_printed_filter_gains_are_an_option(paper_path):
    d = design_controller(paper_path, filter_config=FilterConfig(enabled=True, gains="printed"))
    assert d.bj_filter.gains.k12 == 18.06
    assert np.all(d.bj_filter.eigenvalues.real < 0)


def test_filter_check_catches_wrong_coefficients(model, printed):
    from swqa_core.design.beard_jones import BeardJonesGains, designed_poles
    from swqa_core.errors import DesignError
    b = input_matrix(model.params)
    wrong = BeardJonesGains(k11=8.5, k12=18.0625, k21=77.14, k22=1851.97, k23=14051.87, k24=30000.0)
    with pytest.raises(DesignError, match="misses the designed poles"):
        design_beard_jones(ABAR_V2, b, printed.gain, wrong, poles=designed_poles(4.25, 5.51, 6.0))
