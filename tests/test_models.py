"""The plant's models (docs/models.md): stall aerodynamics, wind, actuators,
sensors and seeds. Hand values are computed here from the printed formulas, not with the
functions under test."""

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.signal import welch

from swqa_core.analysis.docblocks import stale_blocks
from swqa_core.analysis.metrics import scenario_metrics
from swqa_core.control.base import Controller
from swqa_core.control.factory import make_controller
from swqa_core.model.aero import AeroConfig, stall_blend, stall_coefficients
from swqa_core.model.dynamics import LongitudinalModel
from swqa_core.model.noise import BlockNormals, random_stream
from swqa_core.model.params import AircraftParams
from swqa_core.model.sensors import SensorConfig, Sensors
from swqa_core.model.wind import DrydenConfig, DrydenTurbulence, Wind, WindConfig, GustConfig
from swqa_core.scenario import load_scenario
from swqa_core.sim.plant import PlantSimulator
from swqa_core.sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[1]
NEW_SCENARIOS = ("S2_stall", "S2_gust", "S2_turbulence", "S2_actuators", "S2_sensors", "S2_real")
A0 = math.radians(12.0)
M = 50.0
XCP = 0.25
COEF = AircraftParams().aero.per_radian()     # the paper's, per radian
STALL = (COEF, A0, M, XCP)


def printed_sigma(a, a0=A0, m=M):
    """Beard & McLain eq. 4.10 as printed."""
    p, q = math.exp(-m * (a - a0)), math.exp(m * (a + a0))
    return (1.0 + p + q) / ((1.0 + p) * (1.0 + q))


def hand_coefficients(a):
    cl0, cl1, cd0, cd1, cd2, cm0, cm1 = COEF
    s = printed_sigma(a)
    return ((1 - s) * (cl0 + cl1 * a) + s * 2 * math.sin(a) * math.cos(a),
            (1 - s) * (cd0 + cd1 * a + cd2 * a * a) + s * 2 * math.sin(a) ** 2,
            (1 - s) * (cm0 + cm1 * a) - s * 2 * XCP * math.sin(a))


# -- aerodynamics --------------------------------------------------------------------
@pytest.mark.parametrize("deg", [0.0, 12.0, -12.0, 90.0, -90.0, 180.0])
def test_stall_coefficients_by_hand(deg):
    a = math.radians(deg)
    assert stall_blend(a, A0, M) == pytest.approx(printed_sigma(a), rel=1e-12, abs=1e-15)
    assert stall_coefficients(a, STALL) == pytest.approx(hand_coefficients(a), rel=1e-12,
                                                          abs=1e-15)


def test_stall_values_at_the_landmarks():
    e = math.exp(M * A0)                                     # e^(M a0) = 35 000
    assert stall_blend(0.0, A0, M) == pytest.approx((1 + 2 * e) / (1 + e) ** 2, rel=1e-9)
    assert stall_blend(0.0, A0, M) < 6e-5                    # attached flow
    half = (2 + e ** 2) / (2 * (1 + e ** 2))                 # = 1/2 + 1/(2 (1 + e^(2 M a0)))
    assert stall_blend(A0, A0, M) == pytest.approx(half, rel=1e-12)
    assert stall_blend(-A0, A0, M) == pytest.approx(half, rel=1e-12)
    cl0, cl1, cd0, cd1, cd2, cm0, cm1 = COEF
    assert stall_coefficients(0.0, STALL) == pytest.approx(
        ((1 - 2 / e) * cl0, (1 - 2 / e) * cd0, (1 - 2 / e) * cm0), rel=2e-8)
    cl, cd, cm = stall_coefficients(A0, STALL)                # half attached, half plate
    assert cl == pytest.approx((1 - half) * (cl0 + cl1 * A0) + half * math.sin(2 * A0),
                               rel=1e-12)
    assert cd == pytest.approx((1 - half) * (cd0 + cd1 * A0 + cd2 * A0 ** 2)
                               + half * 2 * math.sin(A0) ** 2, rel=1e-12)
    assert cm == pytest.approx((1 - half) * (cm0 + cm1 * A0) - half * 2 * XCP * math.sin(A0),
                               rel=1e-9)
    # +-90 deg: a flat plate broadside, C_D = 2, C_M = -+2 x_cp; 180 deg: edge-on, all 0.
    for sign in (1, -1):
        cl, cd, cm = stall_coefficients(sign * math.pi / 2, STALL)
        assert (cl, cd, cm) == pytest.approx((0.0, 2.0, -sign * 2 * XCP), abs=1e-15)
    assert stall_coefficients(math.pi, STALL) == pytest.approx((0.0, 0.0, 0.0), abs=1e-15)


def test_blend_identity_and_no_overflow():
    for a in np.linspace(-math.pi, math.pi, 2001):
        assert stall_blend(a, A0, M) == pytest.approx(printed_sigma(a), abs=1e-14)
    for a in (-math.pi, -1.0, 0.0, 1.0, math.pi):         # M = 200: the key's upper bound
        s = stall_blend(a, math.radians(1.0), 200.0)         # printed form: e^(200 (pi + a0))
        assert 0.0 <= s <= 1.0
    assert stall_blend(math.pi, math.radians(1.0), 200.0) == 1.0
    with pytest.raises(Exception, match="aero.M"):
        load_scenario("S2", {"aero.M": 201.0})


def test_coefficients_are_continuous_and_periodic():
    a = np.linspace(-math.pi, math.pi, 200001)
    c = np.array([stall_coefficients(x, STALL) for x in a])
    step = a[1] - a[0]
    slope = np.abs(np.diff(c, axis=0)).max(axis=0) / step
    assert np.all(slope < 6.0)      # [1/rad]: no jump; C_L1 = 3.78/rad, the blend adds 0.7
    assert c[0] == pytest.approx(c[-1], abs=1e-12)      # -pi and pi: the same flat plate


def test_flat_plate_and_paper_limits():
    for deg in np.linspace(30.0, 180.0, 61):
        for a in (math.radians(deg), -math.radians(deg)):
            expected = (2 * math.sin(a) * math.cos(a), 2 * math.sin(a) ** 2,
                        -2 * XCP * math.sin(a))
            assert stall_coefficients(a, STALL) == pytest.approx(expected, abs=1e-5)
    cl0, cl1, cd0, cd1, cd2, cm0, cm1 = COEF
    for a in np.radians(np.linspace(-5.0, 5.0, 21)):
        # attached: s < 2.3e-3 and |flat plate - paper| < 0.4 for |a| <= 5 deg
        paper = (cl0 + cl1 * a, cd0 + cd1 * a + cd2 * a * a, cm0 + cm1 * a)
        assert stall_coefficients(a, STALL) == pytest.approx(paper, abs=1e-3)


@pytest.mark.parametrize("deg", [-147.0, -60.0, 5.0, 90.0])
def test_the_arm_transfers_the_normal_force_in_stall_and_the_lift_in_the_paper(deg):
    """(II.2) moves the lift alone through c(h - h0); the stall model, at any alpha, the
    aerodynamic force's component normal to the chord, L cos(a) + D sin(a)."""
    theta = math.radians(deg)                 # level velocity: alpha = theta
    state = (0.0, 0.0, 6.0, 0.0, theta, 0.0)
    thrust, moment = 3.0, 0.01
    for aero in ("paper", "stall"):
        model = LongitudinalModel(AircraftParams(), AeroConfig(model=aero))
        p = model.params
        air = model.air_data(state)
        assert air.alpha == pytest.approx(theta, abs=1e-15)
        normal = air.lift if aero == "paper" else (air.lift * math.cos(theta)
                                                   + air.drag * math.sin(theta))
        arm = p.mean_chord * (p.cg_location - p.aero_center)
        expected = (moment + air.moment + arm * normal) / p.inertia_y
        assert model.derivative(state, thrust, moment)[5] == pytest.approx(expected,
                                                                           rel=1e-13)
    lift_only = (moment + air.moment + arm * air.lift) / p.inertia_y
    if abs(deg) > 30:                         # the drag's part: not small past the stall
        assert abs(expected - lift_only) * p.inertia_y > 1e-3
    if deg == -147.0:                         # larger than the wing's own moment there
        assert abs(expected - lift_only) * p.inertia_y > abs(air.moment)


@pytest.mark.parametrize("aero", ["paper", "stall"])
def test_wind_equal_to_the_velocity_gives_no_aerodynamic_force(aero):
    model = LongitudinalModel(AircraftParams(), AeroConfig(model=aero))
    p = model.params
    state = (1.0, -2.0, 7.0, -3.0, 0.6, 0.2)
    thrust, moment = 12.0, 0.05
    d = model.derivative(state, thrust, moment, 0.0, 0.0, 7.0, -3.0)
    assert d[2] == pytest.approx(thrust * math.cos(0.6) / p.mass, abs=1e-12)
    assert d[3] == pytest.approx(p.gravity - thrust * math.sin(0.6) / p.mass, abs=1e-12)
    assert d[5] == pytest.approx(moment / p.inertia_y, abs=1e-12)
    air = model.air_data(state, (7.0, -3.0))
    assert (air.speed, air.lift, air.drag, air.moment) == (0.0, 0.0, 0.0, 0.0)


@pytest.mark.parametrize("aero", ["paper", "stall"])
def test_wind_acts_through_the_air_relative_velocity(aero):
    """Forces in a wind w are those of still air at velocity v - w (Galilean)."""
    model = LongitudinalModel(AircraftParams(), AeroConfig(model=aero))
    state = (0.0, 0.0, 9.0, -2.0, 0.4, 0.1)
    windy = model.derivative(state, 14.0, 0.02, 0.0, 0.0, -3.0, 1.5)
    still = model.derivative((0.0, 0.0, 12.0, -3.5, 0.4, 0.1), 14.0, 0.02)
    assert windy[2:] == pytest.approx(still[2:], rel=1e-13)
    air = model.air_data(state, (-3.0, 1.5))
    assert air.speed == pytest.approx(math.hypot(12.0, -3.5))
    assert air.flight_path == pytest.approx(math.atan2(3.5, 12.0))
    assert air.alpha == pytest.approx(0.4 - math.atan2(3.5, 12.0))


# -- wind --------------------------------------------------------------------------
def test_one_minus_cosine_gust():
    config = WindConfig(gust=GustConfig(amplitude=(-3.0, 1.5), start=2.0, length=1.0))
    wind = Wind(config, 1e-3, 0)
    assert wind.at(1.999) == (0.0, 0.0) and wind.at(3.001) == (0.0, 0.0)
    assert wind.at(2.0) == pytest.approx((0.0, 0.0), abs=1e-15)
    assert wind.at(2.25) == pytest.approx((-1.5, 0.75))          # (A/2)(1 - cos(pi/2))
    assert wind.at(2.5) == pytest.approx((-3.0, 1.5))            # the peak, A
    assert wind.at(3.0) == pytest.approx((0.0, 0.0), abs=1e-15)
    stages = wind.stages(2.5, 2)                 # (start, middle, end) of two RK4 steps
    times = [(2.5, 2.5005, 2.501), (2.501, 2.5015, 2.502)]
    for winds, ts in zip(stages, times):
        expected = sum((wind.at(t) for t in ts), ())
        assert winds == pytest.approx(expected, rel=1e-12)
    steady = Wind(WindConfig(constant=(2.0, -0.5)), 1e-3, 0)
    assert steady.at(0.0) == (2.0, -0.5) and steady.stages(0.0, 1) == [(2.0, -0.5) * 3]


def _dryden(dt, seed=0):
    return DrydenTurbulence(DrydenConfig(enabled=True), dt, random_stream(seed, "dryden"))


def test_dryden_defaults_are_light_turbulence_at_10_m():
    h_ft = 10.0 / 0.3048
    w20 = 15.0 * 1852.0 / 3600.0                                 # 15 kt [m/s]
    c = DrydenConfig()
    assert c.sigma_w == pytest.approx(0.1 * w20, abs=0.005)
    assert c.sigma_u == pytest.approx(0.1 * w20 / (0.177 + 0.000823 * h_ft) ** 0.4, abs=0.005)
    assert c.L_w == pytest.approx(10.0)
    assert c.L_u == pytest.approx(h_ft / (0.177 + 0.000823 * h_ft) ** 1.2 * 0.3048, abs=0.5)


@pytest.mark.parametrize("dt", [1e-3, 0.05])
def test_dryden_variance_is_sigma_squared(dt):
    """The discrete process's stationary variance C P C^T is sigma^2 exactly: unit white
    noise of the forms has intensity pi (one-sided PSD 1 per rad/s)."""
    assert _dryden(dt).stationary_std() == pytest.approx((1.46, 0.77), rel=1e-9)


def test_dryden_std_over_1000_s_at_the_plant_rate():
    """1000 s at 1 kHz, seed 0. The standard error of a sample std over T is about
    sqrt(tau / 2T) for correlation time tau: 1.8 % for w (within 5 %), but 5.7 % for u
    (tau = L_u/V = 6.7 s), so u is held to three standard errors here and to 5 % over a
    long run below. Means within three standard errors, sqrt(pi Phi(0) / T): 0.17 m/s
    (u), 0.024 m/s (w)."""
    x = np.array(_dryden(1e-3).samples(1_000_000))
    std = x.std(axis=0)
    assert std[1] == pytest.approx(0.77, rel=0.05)
    assert std[0] == pytest.approx(1.46, rel=3 * 0.057)
    mean = x.mean(axis=0)
    assert abs(mean[0]) < 3 * 1.46 * math.sqrt(2 * 6.7 / 1000) and abs(mean[1]) < 3 * 0.024


def test_dryden_std_over_a_long_run():
    """40 000 s at a 50 ms step (the discretisation is exact at any step): standard
    errors 0.9 % (u) and 0.3 % (w)."""
    x = np.array(_dryden(0.05).samples(800_000))
    assert x.std(axis=0) == pytest.approx((1.46, 0.77), rel=0.05)


def _form_u(w, c=DrydenConfig()):
    return c.sigma_u ** 2 * 2 * c.L_u / (math.pi * c.airspeed) / (1 + (c.L_u * w / c.airspeed) ** 2)


def _form_w(w, c=DrydenConfig()):
    a = (c.L_w * w / c.airspeed) ** 2
    return c.sigma_w ** 2 * c.L_w / (math.pi * c.airspeed) * (1 + 3 * a) / (1 + a) ** 2


@pytest.mark.parametrize("channel, dt, duration, nperseg, form, corner", [
    (0, 0.5, 400_000.0, 8192, _form_u, 10.0 / 67.0),      # 97 segments of 4096 s
    (1, 0.05, 40_000.0, 4096, _form_w, 10.0 / 10.0),      # 195 segments of 205 s
])
def test_dryden_spectrum_over_the_decade_below_the_break(channel, dt, duration, nperseg,
                                                          form, corner):
    """Welch's one-sided PSD [per Hz] against 2 pi Phi(2 pi f) of the printed form, every
    bin of [corner/10, corner] rad/s within 1.5 dB (seed 0; per-bin spread about 0.3 dB).
    A coarse step makes the long series cheap; aliasing there is below 0.01 dB."""
    x = np.array(_dryden(dt).samples(int(duration / dt)))[:, channel]
    f, psd = welch(x, fs=1.0 / dt, nperseg=nperseg)
    omega = 2 * np.pi * f
    band = (omega >= corner / 10) & (omega <= corner)
    assert band.sum() >= 20
    error_db = 10 * np.log10(psd[band] / (2 * np.pi * form(omega[band])))
    assert np.abs(error_db).max() < 1.5


def test_block_draws_do_not_depend_on_the_block_size():
    one = BlockNormals(random_stream(3, "sensors"), block=7)
    other = BlockNormals(random_stream(3, "sensors"), block=4096)
    a = sum((one.take(k) for k in (1, 6, 13, 2, 30)), [])
    assert a == other.take(len(a))
    assert a == random_stream(3, "sensors").standard_normal(len(a)).tolist()


# -- actuators -----------------------------------------------------------------------
def _hover_plant(**actuators):
    overrides = {f"actuators.{k}": v for k, v in actuators.items()}
    sc = load_scenario("S1", overrides)
    return sc, PlantSimulator(sc, (0.0, 0.0, 0.0, 0.0, math.pi / 2, 0.0))


def test_lag_reaches_63_percent_in_one_time_constant():
    sc, plant = _hover_plant(tau_thrust=0.05)           # 10 control periods of 5 ms
    plant.advance(0.0, 10.0, 0.0)                       # steady state at the first command
    assert plant.actuator_state == (10.0, 0.0)
    for n in range(1, 11):
        report = plant.advance(n * 0.005, 20.0, 0.01)
    assert report.thrust == 20.0 and report.commanded_thrust == 20.0
    assert report.actual_thrust == pytest.approx(10.0 + 10.0 * (1 - math.exp(-1)), rel=1e-8)
    assert report.actual_moment == 0.01                 # tau_moment = 0: instantaneous
    assert len(plant.state) == 6


def test_rate_limit_and_limits_report_what_acted():
    sc, plant = _hover_plant(thrust_rate_max=100.0, thrust_max=14.0, moment_max=0.5)
    first = plant.advance(0.0, 10.0, 2.0)               # 0.5 N per 5 ms period
    assert (first.thrust, first.moment, first.moment_clipped, first.limited) == \
        (10.0, 0.5, True, True)
    held = [plant.advance(n * 0.005, 20.0, 0.0) for n in range(1, 12)]
    assert [r.thrust for r in held] == pytest.approx(
        [10.5, 11.0, 11.5, 12.0, 12.5, 13.0, 13.5, 14.0, 14.0, 14.0, 14.0])
    assert all(r.thrust_clipped for r in held)          # 20 N > thrust_max
    assert [r.thrust_rate_limited for r in held] == [True] * 7 + [False] * 4
    assert all(r.actual_thrust == r.thrust for r in held)   # no lag: actual = held
    assert all(not r.moment_rate_limited for r in held)


# -- sensors -------------------------------------------------------------------------
def test_sensor_delay_is_exact_in_ticks():
    states = [tuple(float(10 * n + i) for i in range(6)) for n in range(8)]
    bias = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
    sensors = Sensors(SensorConfig(bias=bias, delay_ticks=3), states[0], seed=0)
    seen = [sensors.measure(n, s) for n, s in enumerate(states)]
    for n in range(8):
        source = states[max(n - 3, 0)]
        assert seen[n] == pytest.approx(tuple(s + b for s, b in zip(source, bias)), abs=1e-12)
    with pytest.raises(ValueError, match="tick 9"):
        sensors.measure(9, states[0])


def test_sensor_noise_mean_and_std():
    """200 000 ticks: the mean within 4 sigma/sqrt(N) of the bias, the std within
    4 sigma/sqrt(2N) of sigma."""
    sigma = (0.02, 0.02, 0.05, 0.05, 0.005, 0.01)
    bias = (0.0, 0.0, 0.0, 0.0, 0.0035, 0.002)
    truth = (1.0, -2.0, 3.0, -4.0, 0.5, 0.1)
    sensors = Sensors(SensorConfig(noise=sigma, bias=bias), truth, seed=0)
    n = 200_000
    error = np.array([sensors.measure(k, truth) for k in range(n)]) - np.array(truth)
    sigma, bias = np.array(sigma), np.array(bias)
    assert np.all(np.abs(error.mean(axis=0) - bias) < 4 * sigma / math.sqrt(n))
    assert np.all(np.abs(error.std(axis=0) - sigma) < 4 * sigma / math.sqrt(2 * n))


def test_ideal_sensors_return_the_true_state_itself():
    truth = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
    assert Sensors(SensorConfig(), truth, 0).measure(0, truth) is truth


# -- flights -----------------------------------------------------------------------
@pytest.fixture(scope="module")
def flights():
    out = {}
    for name in NEW_SCENARIOS:
        sc = load_scenario(name)
        out[name] = (sc, simulate(sc))
    return out


@pytest.mark.parametrize("name", NEW_SCENARIOS)
def test_new_scenarios_fly_to_the_end(flights, name):
    sc, res = flights[name]
    r = res.record
    assert r.state.shape == (sc.simulation.control_steps + 1, 6)
    assert np.all(np.isfinite(r.state)) and np.all(np.isfinite(res.measured))
    m = scenario_metrics(r, sc)
    assert m["outcome"] == "success" and math.isnan(m["diverged_at"])
    # NaN means "not crossed" for the criteria's crossing times and "no ground" for its
    # margin; every other number is finite.
    numbers = {k: v for k, v in m.items() if isinstance(v, float)
               and not k.endswith("_at") and k != "ground_margin"}
    assert all(math.isfinite(v) for v in numbers.values()), numbers
    assert m["duration"] == sc.simulation.duration


def test_models_act_where_expected(flights):
    assert not flights["S2_real"][0].actuators.ideal
    _, res = flights["S2_actuators"]
    assert res.record.thrust[:-1].min() >= 0.0
    assert res.record.actual_thrust is not None and res.clipped.any()
    _, res = flights["S2_sensors"]
    assert not np.array_equal(res.measured, res.record.state)
    assert res.record.wind is None
    _, res = flights["S2_gust"]
    assert res.record.wind[:, 0].min() == pytest.approx(-3.0, abs=1e-3)
    assert not np.array_equal(flights["S2_stall"][1].record.state,
                              simulate(load_scenario("S2")).record.state)


# The true states of the paper's scenarios as revision 5bfd733 (the last before the plant
# models) flew them: tests/data/make_paper_flights.py regenerates the file.
PAPER_FLIGHTS = Path(__file__).resolve().parent / "data" / "paper_flights_5bfd733.npz"
# Tolerance of the comparison: each state column's largest deviation over the flight,
# relative to the column's largest magnitude. Another CPU or libm changes the last bit of
# sin, cos, exp, atan2 and hypot, and another LAPACK the last bits of the design: both,
# emulated below (1 ulp at random on every libm call; the gains and filter matrices
# perturbed by 4e-16 relative), move these flights by at most 1.4e-14 (measured on S1-S3).
# A default that changes the flight (CL1 by 1e-9 relative) moves it by 6.7e-11 or more.
# 1e-12 lies 70 times above the first and 67 times below the second.
PAPER_FLIGHT_RTOL = 1e-12


def deviation_from_paper_flight(name, state):
    """max over columns of max_t |state - reference| / max_t |reference| (see above)."""
    reference = np.load(PAPER_FLIGHTS)[name]
    assert state.shape == reference.shape
    return float((np.abs(state - reference).max(axis=0) / np.abs(reference).max(axis=0)).max())


@pytest.mark.parametrize("name", ["S1", "S2", "S3"])
def test_defaults_fly_the_paper_plant(name):
    res = simulate(load_scenario(name))
    state = np.ascontiguousarray(res.record.state)
    assert deviation_from_paper_flight(name, state) <= PAPER_FLIGHT_RTOL
    assert res.measured.tolist() == state.tolist()      # the controller read the truth
    assert res.record.wind is None and res.record.actual_thrust is None


def _one_ulp_off(function, rng):
    def nudged(*args):
        value = function(*args)
        step = rng.integers(-1, 2)
        return float(np.nextafter(value, math.copysign(math.inf, step))) if step else value
    return nudged


def fly_with_another_libm(name, lapack):
    """The deviation of flight ``name`` from its paper flight with every call of sin,
    cos, exp, atan2 and hypot 1 ulp off at random, and with ``lapack`` the design's
    matrices 4e-16 off too. Run it where the kernels run as the Python they are
    (NUMBA_DISABLE_JIT=1): then they call the patched math module."""
    rng = np.random.default_rng(7)
    for fn in ("sin", "cos", "exp", "atan2", "hypot"):
        setattr(math, fn, _one_ulp_off(getattr(math, fn), rng))
    sc = load_scenario(name)
    design = sc.controller_design()
    if lapack:
        off = lambda a: a * (1.0 + 4e-16 * rng.standard_normal(a.shape))  # noqa: E731
        object.__setattr__(design.design, "gain", off(design.gain))
        for key, value in vars(design.bj_filter).items():
            if isinstance(value, np.ndarray) and value.dtype == float:
                object.__setattr__(design.bj_filter, key, off(value))
    return deviation_from_paper_flight(name, simulate(sc, design=design).record.state)


@pytest.mark.parametrize("name", ["S1", "S2", "S3"])
def test_another_libm_stays_within_the_tolerance(name):
    """A libm that rounds differently (each call 1 ulp off at random), alone and with a
    LAPACK that does (the design's matrices 4e-16 off), keeps the flight within
    PAPER_FLIGHT_RTOL, with room to spare (the tolerance is safe on any x86-64). The
    kernels run as Python in a process of their own (NUMBA_DISABLE_JIT=1), so that the
    nudged functions are the ones they call; both deviations are nonzero."""
    code = (f"import sys; sys.path.insert(0, {str(Path(__file__).parent)!r}); "
            f"import test_models as t; "
            f"print(t.fly_with_another_libm({name!r}, False), "
            f"t.fly_with_another_libm({name!r}, True))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "NUMBA_DISABLE_JIT": "1"}, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    libm, both = (float(v) for v in out.stdout.split())
    assert 0.0 < libm <= PAPER_FLIGHT_RTOL / 10
    assert 0.0 < both <= PAPER_FLIGHT_RTOL / 10


@pytest.mark.parametrize("name", ["S1", "S2", "S3"])
def test_a_changed_default_leaves_the_tolerance(name):
    """The comparison can fail: C_L1 one part in 1e9 off moves the flight beyond it."""
    sc = load_scenario(name)
    changed = sc.with_values({"aircraft.aero.CL1": sc.aircraft.aero.CL1 * (1.0 + 1e-9)})
    state = simulate(changed).record.state
    assert deviation_from_paper_flight(name, state) > 10 * PAPER_FLIGHT_RTOL


def test_seeded_flights_repeat_and_differ_by_seed(flights):
    sc, res = flights["S2_real"]
    again = simulate(sc)
    assert np.array_equal(again.record.state, res.record.state)
    assert np.array_equal(again.measured, res.measured)
    other = simulate(load_scenario("S2_real", {"simulation.seed": 1}))
    assert not np.array_equal(other.record.state, res.record.state)


def test_random_streams_do_not_depend_on_the_flight_length(flights):
    sc, res = flights["S2_real"]
    half = simulate(load_scenario("S2_real", {"simulation.duration": 2.5}))
    k = len(half.record.t)
    assert np.array_equal(half.record.state, res.record.state[:k])
    assert np.array_equal(half.measured, res.measured[:k])


def test_the_plant_alone_replays_the_flight(flights):
    """The randomness is the plant's own: the commands of the flight, replayed on a new
    PlantSimulator in the order the plant node calls it, give the same states."""
    sc, res = flights["S2_real"]
    plant = PlantSimulator(sc, tuple(res.record.state[0]))
    for n, out in enumerate(res.outputs[:-1]):
        assert plant.measure(n) == tuple(res.measured[n])
        plant.advance(sc.simulation.tick_time(n), out.thrust, out.moment)
    assert plant.state == tuple(res.record.state[-1])


class PerTick(Controller):
    """A compiled law stepped from Python tick by tick, as the controller node steps it
    (simulate then flies the loop tick by tick too, as the plant node calls the plant)."""

    def __init__(self, law):
        self.law, self.control_period = law, law.control_period

    def reset(self):
        self.law.reset()

    def step(self, t, measured_state, ref):
        return self.law.step(t, measured_state, ref)


@pytest.mark.parametrize("name, law", [("S2_real", "lq"), ("S2", "lq"), ("S2_real", "trim"),
                                       ("S2_sensors", "lq"), ("S2_gust", "lq")])
def test_the_nodes_calls_fly_the_compiled_flight_bit_for_bit(name, law):
    """The compiled closed loop of simulate and the per-tick calls of the nodes
    (PlantSimulator.measure/advance, law.step) fly the same flight, bit for bit."""
    sc = load_scenario(name, {"controller.law": law})
    compiled = simulate(sc)
    stepped = simulate(sc, law=PerTick(make_controller(sc)))
    for field in ("state", "thrust", "moment", "wind", "commanded_thrust", "actual_thrust",
                  "alpha"):
        a, b = getattr(compiled.record, field), getattr(stepped.record, field)
        assert (a is None) == (b is None), field
        assert a is None or np.array_equal(a, b), field
    assert np.array_equal(compiled.measured, stepped.measured)
    assert np.array_equal(compiled.clipped, stepped.clipped)
    assert [(c.thrust, c.moment, c.parts, c.phase) for c in compiled.outputs] == \
        [(c.thrust, c.moment, c.parts, c.phase) for c in stepped.outputs]
    assert list(compiled.periods) == list(stepped.periods)


# -- docs ---------------------------------------------------------------------------
def test_models_doc_blocks_are_current():
    from swqa_core.analysis.models_report import blocks, compute
    doc = ROOT / "docs" / "models.md"
    stale = stale_blocks(doc, blocks(compute()))
    assert not stale, (f"docs/models.md blocks {stale} are stale: run python -m "
                       f"swqa_core.analysis.models_report --update-doc docs/models.md "
                       f"--figures docs/figures")
    for name in re.findall(r"figures/(models_\w+\.png)", doc.read_text()):
        assert (ROOT / "docs" / "figures" / name).is_file(), name
