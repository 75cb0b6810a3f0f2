"""The fixed-wing altitude and airspeed hold of both baselines: a TECS-like energy law.

Specific energies (per unit mass) of height h = -Z [m] and airspeed V [m/s]: potential
g h, kinetic V^2/2. With setpoints from the reference path,

    dh_sp = clamp(k_ff dh_ff + (h_sp - h) / tau_h, -sink_max, climb_max)      [m/s]
    dV_sp = dV_ff + (V_sp - V) / tau_V                                        [m/s^2]

the total energy rate STE' = g dh + V dV is held by the thrust and the energy balance
rate SEB' = w_h g dh - w_V V dV (w_h = min(2 - w, 1), w_V = min(w, 1), speed weight
w in [0, 2]) by the pitch setpoint:

    F   = F_trim + (m / V) (STE'_sp + k_F (STE'_sp - STE')) + I_F,  I_F' = i_F (m / V) e_STE
    Th  = Th_0 + (SEB'_sp + k_Th (SEB'_sp - SEB') + I_Th) / (g V),  I_Th' = i_Th e_SEB

with e_STE = STE'_sp - STE' and e_SEB = SEB'_sp - SEB', clamped to [F_min, F_max] and
[Th_min, Th_max]; an integrator stops while its output is
at a limit its error pushes further. m / V turns an energy rate into a force along the
path (power F V = m STE' + drag power; F_trim stands for the drag); V is floored at 1 m/s.
dV, the measured airspeed rate, is the backward difference of V low-passed with time
constant ``speed_rate_tc`` (the autopilots filter an accelerometer; the baselines here
get the 6 measured states only).

This is the structure of PX4's and ArduPilot's TECS (both from Riseborough's TECS) in
our SI form, not their code: no underspeed protection, no height-demand filter, and
thrust in newtons in place of a normalized throttle.
"""

from dataclasses import dataclass

from .loops import clamp

__all__ = ["EnergyHoldGains", "EnergyHold", "MIN_SPEED", "AIRSPEED_TARGETS",
           "airspeed_setpoint"]

MIN_SPEED = 1.0     # [m/s] floor of V in m/V and g V
AIRSPEED_TARGETS = ("path", "final")


def airspeed_setpoint(policy, ref, final_speed):
    """(V_sp [m/s], dV_sp/dt feedforward [m/s^2]) of the hold: the path's ``ref.speed``
    and its rate (``path``), or the path's final speed VN [m/s] held (``final``)."""
    if policy == "path":
        return ref.speed, ref.speed_rate
    return final_speed, 0.0


@dataclass(frozen=True)
class EnergyHoldGains:
    """Gains and limits of ``EnergyHold`` (units as in the module docstring).

    height_tc, speed_tc : s. height_rate_ff : -, share of the path's climb rate fed forward.
    climb_max, sink_max : m/s. speed_weight : - in [0, 2] (0: pitch holds height only).
    throttle_damping : -; throttle_integ : 1/s; pitch_damping : -; pitch_integ : 1/s.
    thrust_trim, thrust_min, thrust_max : N. pitch_offset, pitch_min, pitch_max : rad.
    speed_rate_tc : s, low-pass of the measured airspeed rate.
    """

    height_tc: float
    height_rate_ff: float
    speed_tc: float
    climb_max: float
    sink_max: float
    speed_weight: float
    throttle_damping: float
    throttle_integ: float
    pitch_damping: float
    pitch_integ: float
    thrust_trim: float
    thrust_min: float
    thrust_max: float
    pitch_offset: float
    pitch_min: float
    pitch_max: float
    speed_rate_tc: float = 0.1


class EnergyHold:
    """The energy law of the module docstring, stepped at period ``dt`` [s]."""

    def __init__(self, gains, mass, gravity, dt):
        self.gains = gains
        self.mass = float(mass)
        self.gravity = float(gravity)
        self.dt = float(dt)
        self.reset()

    def reset(self):
        """Integrators zero, airspeed-rate filter empty."""
        self.thrust_integrator = 0.0
        self.pitch_integrator = 0.0
        self.previous_speed = None
        self.speed_rate = 0.0

    def step(self, altitude_setpoint, climb_feedforward, speed_setpoint, speed_rate_feedforward,
             altitude, climb, speed):
        """(F [N], F before its limits [N], Theta_sp [rad], dh_sp [m/s], dV_sp [m/s^2]).

        Setpoints: altitude [m], climb rate [m/s], airspeed [m/s], airspeed rate [m/s^2];
        measured: altitude [m], climb rate [m/s], airspeed [m/s].
        """
        g, grav = self.gains, self.gravity
        if self.previous_speed is not None:
            blend = self.dt / (self.dt + g.speed_rate_tc)
            raw = (speed - self.previous_speed) / self.dt
            self.speed_rate += blend * (raw - self.speed_rate)
        self.previous_speed = speed
        v = max(speed, MIN_SPEED)
        climb_sp = clamp(g.height_rate_ff * climb_feedforward
                         + (altitude_setpoint - altitude) / g.height_tc, -g.sink_max, g.climb_max)
        speed_rate_sp = speed_rate_feedforward + (speed_setpoint - speed) / g.speed_tc

        ste_rate_sp = grav * climb_sp + v * speed_rate_sp
        ste_error = ste_rate_sp - (grav * climb + v * self.speed_rate)
        per_force = self.mass / v
        thrust_unlimited = (g.thrust_trim + self.thrust_integrator
                            + per_force * (ste_rate_sp + g.throttle_damping * ste_error))
        thrust = clamp(thrust_unlimited, g.thrust_min, g.thrust_max)
        if not ((thrust_unlimited >= g.thrust_max and ste_error > 0.0)
                or (thrust_unlimited <= g.thrust_min and ste_error < 0.0)):
            self.thrust_integrator += g.throttle_integ * per_force * ste_error * self.dt

        w_height = min(2.0 - g.speed_weight, 1.0)
        w_speed = min(g.speed_weight, 1.0)
        seb_rate_sp = w_height * grav * climb_sp - w_speed * v * speed_rate_sp
        seb_error = seb_rate_sp - (w_height * grav * climb - w_speed * v * self.speed_rate)
        pitch_unlimited = g.pitch_offset + (seb_rate_sp + g.pitch_damping * seb_error
                                            + self.pitch_integrator) / (grav * v)
        pitch_sp = clamp(pitch_unlimited, g.pitch_min, g.pitch_max)
        if not ((pitch_unlimited >= g.pitch_max and seb_error > 0.0)
                or (pitch_unlimited <= g.pitch_min and seb_error < 0.0)):
            self.pitch_integrator += g.pitch_integ * seb_error * self.dt
        return thrust, thrust_unlimited, pitch_sp, climb_sp, speed_rate_sp
