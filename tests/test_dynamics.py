"""Dynamics (II.1)-(II.2), the path (V.1), trim (II.6)-(II.10) and the linear models."""

import math

import numpy as np
import pytest

from swqa_core.control.lq_bj import incremental_state
from swqa_core.model.dynamics import LongitudinalModel, rk4_hold, wrap_angle
from swqa_core.design.linear_model import input_matrix, linearize
from swqa_core.design.reference import PathConfig, ReferencePath, partition_times

TIMES = [0.0, 0.3, 1.2, 2.5, 3.1, 4.0, 4.7, 5.0]


def test_hover_balance(model):
    """Thrust m g straight up in still air at hover: no acceleration."""
    p = model.params
    d = model.derivative((0.0, 0.0, 0.0, 0.0, math.pi / 2, 0.0), p.weight, 0.0)
    assert d[2] == pytest.approx(0.0, abs=1e-12) and d[3] == pytest.approx(0.0, abs=1e-12)


def test_aerodynamics_by_hand(model):
    p = model.params
    lift, drag, moment = model.forces(15.0, math.radians(4.0))
    qs = 0.5 * p.air_density * 225.0 * p.wing_area
    assert lift == pytest.approx(qs * (0.1875 + 0.066 * 4.0))
    assert drag == pytest.approx(qs * (0.0212 + 0.0014 * 4.0 + 0.0004 * 16.0))
    assert moment == pytest.approx(qs * p.mean_chord * (-0.0134 + 0.0092 * 4.0))


def test_wrap_angle():
    assert wrap_angle(math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)


def test_partition_reading():
    """t_k = t_N (k/N)^(475/1918): t_1 = 2.83 s and t_9 = 4.87 s (reading 5)."""
    t = partition_times(PathConfig())
    assert t[0] == 0.0 and t[-1] == 5.0
    assert t[1] == pytest.approx(2.8269, abs=1e-4) and t[9] == pytest.approx(4.8712, abs=1e-4)


def test_path_end_points(paper_path):
    start, end = paper_path.sample(0.0), paper_path.sample(5.0)
    assert (start.speed, start.gamma) == (1.0, pytest.approx(math.pi / 2))
    assert end.speed == 15.0 and end.gamma == pytest.approx(0.0, abs=1e-15)
    assert start.Z_dot == pytest.approx(-1.0)


def test_positions_integrate_velocity(paper_path):
    """X-bar, Z-bar of (II.4) against a fine trapezoid of the velocities."""
    ts = np.linspace(0.0, 5.0, 200001)
    vel = np.array([paper_path._velocity(t) for t in ts])
    x = np.trapezoid(vel[:, 0], ts)
    z = np.trapezoid(vel[:, 1], ts)
    end = paper_path.sample(5.0)
    assert end.X == pytest.approx(x, abs=1e-8) and end.Z == pytest.approx(z, abs=1e-8)


@pytest.mark.parametrize("pitch_rate", ["paper", "exact"])
@pytest.mark.parametrize("t", TIMES)
def test_exact_trim_gives_reference_accelerations(model, t, pitch_rate):
    path = ReferencePath(model, PathConfig(trim="exact", pitch_rate=pitch_rate))
    r = path.sample(t)
    d = model.derivative((r.X, r.Z, r.X_dot, r.Z_dot, r.theta, r.theta_rate), r.thrust, r.moment)
    assert d[2] == pytest.approx(r.X_ddot, abs=1e-9)
    assert d[3] == pytest.approx(r.Z_ddot, abs=1e-9)
    assert d[5] == pytest.approx(r.theta_accel, abs=1e-9)


def test_small_angle_trim_is_close_but_not_exact(model):
    exact = ReferencePath(model, PathConfig(trim="exact")).sample(2.5)
    small = ReferencePath(model, PathConfig(trim="small_angle")).sample(2.5)
    assert small.alpha != exact.alpha
    assert small.alpha == pytest.approx(exact.alpha, abs=math.radians(0.05))


def _incremental_derivative(model, ref, frame, x, u):
    """dx/dt of the nonlinear model in incremental coordinates at the reference instant."""
    c, s = math.cos(frame), math.sin(frame)
    rot_t = np.array([[c, s], [-s, c]])           # earth error = R^T [x^, z^]
    pos = rot_t @ np.array([x[0], x[2]])
    vel = rot_t @ np.array([x[1], x[3]])
    state = (ref.X + pos[0], ref.Z + pos[1], ref.X_dot + vel[0], ref.Z_dot + vel[1],
             ref.theta + x[4], ref.theta_rate + x[5])
    d = model.derivative(state, ref.thrust + u[0], ref.moment + u[1])
    rot = np.array([[c, -s], [s, c]])
    vel_hat = rot @ np.array([d[0] - ref.X_dot, d[1] - ref.Z_dot])
    acc_hat = rot @ np.array([d[2] - ref.X_ddot, d[3] - ref.Z_ddot])
    return np.array([vel_hat[0], acc_hat[0], vel_hat[1], acc_hat[1],
                     d[4] - ref.theta_rate, d[5] - ref.theta_accel])


@pytest.mark.parametrize("t", [0.5, 2.83, 4.2, 5.0])
def test_jacobian_model_equals_finite_differences(model, t):
    path = ReferencePath(model, PathConfig(trim="exact"))
    ref = path.sample(t)
    frame = ref.theta
    a = linearize(model, ref, frame, "jacobian")
    b = input_matrix(model.params)
    h = 1e-6
    num_a = np.zeros((6, 6))
    for j in range(6):
        e = np.zeros(6)
        e[j] = h
        num_a[:, j] = (_incremental_derivative(model, ref, frame, e, (0, 0))
                       - _incremental_derivative(model, ref, frame, -e, (0, 0))) / (2 * h)
    num_b = np.zeros((6, 2))
    for j in range(2):
        e = np.zeros(2)
        e[j] = h
        num_b[:, j] = (_incremental_derivative(model, ref, frame, np.zeros(6), e)
                       - _incremental_derivative(model, ref, frame, np.zeros(6), -e)) / (2 * h)
    assert np.allclose(a, num_a, rtol=1e-6, atol=1e-6)
    assert np.allclose(b, num_b, rtol=1e-6, atol=1e-7)


def test_paper_model_differs_from_jacobian_only_in_pitch_row(paper_path):
    ref = paper_path.sample(5.0)
    a_paper = linearize(paper_path.model, ref, ref.theta, "paper")
    a_jac = linearize(paper_path.model, ref, ref.theta, "jacobian")
    assert np.array_equal(a_paper[:5], a_jac[:5])
    assert a_paper[5, 3] == pytest.approx(-5.6955, abs=1e-3)   # printed -5.621 (rho 1.2 vs 1.184)
    assert a_jac[5, 3] == pytest.approx(-0.4184, abs=1e-3)


def test_rk4_is_fourth_order(model):
    s0 = (0.0, 0.0, 3.0, -2.0, 1.2, 0.1)
    exact = rk4_hold(model, s0, 0.0, 18.0, 0.02, None, 1e-4, 10000)
    errors = []
    for h in (0.02, 0.01):
        s = rk4_hold(model, s0, 0.0, 18.0, 0.02, None, h, int(round(1.0 / h)))
        errors.append(max(abs(a - b) for a, b in zip(s, exact)))
    assert errors[0] / errors[1] == pytest.approx(16.0, rel=0.25)


def test_incremental_state_rotates_into_frame(paper_path):
    ref = paper_path.sample(1.0)
    state = (ref.X + 0.1, ref.Z - 0.2, ref.X_dot, ref.Z_dot, ref.theta, ref.theta_rate)
    x = incremental_state(state, ref)
    c, s = math.cos(ref.frame_angle), math.sin(ref.frame_angle)
    assert x[0] == pytest.approx(c * 0.1 + s * 0.2) and x[2] == pytest.approx(s * 0.1 - c * 0.2)
    assert np.hypot(x[0], x[2]) == pytest.approx(np.hypot(0.1, 0.2))
