r"""Steady-state handling of the linear yaw-plane model: understeer gradient, gains, characteristic speeds.

The steady turn of radius ``R`` at lateral acceleration ``a_y`` obeys

.. math:: \delta = \frac{L_\mathrm{eff}}{R} + K a_y,

with the effective wheelbase ``L_eff`` [m] and the understeer gradient ``K`` [rad/(m/s^2)]. For a single unit
with axles ``i`` (position ``x_i``, cornering stiffness ``C_i``, steer gain ``s_i``), eliminating the side slip
from the two steady equilibrium equations gives (derivation in ``docs/linear.md``)

.. math:: L_\mathrm{eff} = \frac{C_0 C_2 - C_1^2}{C_0 B_1 - C_1 B_0}, \qquad
          K = \frac{-m C_1}{C_0 B_1 - C_1 B_0},

with ``C_n = sum C_i x_i^n`` and ``B_n = sum C_i s_i x_i^n``; for two axles with front steer these reduce to the
wheelbase and ``K = m (b/C_f - a/C_r)/L`` (Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 6, there
in rad per g). The stability factor is ``K/L_eff`` [s^2/m^2]; the yaw-rate gain is
``u / (L_eff + K u^2)``, so ``sqrt(L_eff/K)`` is the characteristic speed (``K/L_eff > 0``) and
``sqrt(-L_eff/K)`` the critical speed (``K/L_eff < 0``). For a combination the same holds for the lead unit
with its trailers attached, computed by :meth:`YawPlaneModel.steady_state_coefficients`.
"""

from dataclasses import dataclass

import numpy as np

from vdyn.linear.system import yaw_plane_model
from vdyn.units import rad_per_mps2_to_deg_per_g

#: Stability factors below this magnitude [s^2/m^2] count as neutral steer (|K u^2| < 1e-8 L at 100 m/s).
NEUTRAL_STEER_TOLERANCE = 1e-12


@dataclass(frozen=True)
class SteadyStateHandling:
    """Steady-state handling figures of a vehicle (see module docstring for the equations).

    Attributes
    ----------
    effective_wheelbase : float
        ``L_eff`` [m].
    understeer_gradient : float
        ``K`` [rad/(m/s^2)], positive for understeer.
    stability_factor : float
        ``K / L_eff`` [s^2/m^2].
    characteristic_speed : float or None
        ``sqrt(L_eff/K)`` [m/s] for an understeering vehicle, else None.
    critical_speed : float or None
        ``sqrt(-L_eff/K)`` [m/s] for an oversteering vehicle, else None.
    neutral_steer_point : float or None
        Position of the neutral steer point relative to the CG, positive forward [m]: where a lateral force
        produces side slip without yaw, ``(sum C_i x_i - sum C_M,i) / sum C_i``. Single units only.
    static_margin : float or None
        ``-neutral_steer_point / L_eff`` [-], positive when the neutral steer point lies behind the CG.
    unit_wheelbase, unit_understeer : tuple of float
        Per unit, its effective wheelbase [m] and understeer coefficient [rad/(m/s^2)] in the steady turn: for
        the lead unit ``L_eff`` and ``K``; for a trailing unit the coefficients of its front hitch point's side
        slip, the angle that steers it (``gamma = L_j/R + K_j a_y``).
    articulation_geometric, articulation_coefficient : tuple of float
        Per hitch, ``theta_k = theta_R/R + theta_a a_y`` [m per rad, rad/(m/s^2)].
    sideslip_geometric, sideslip_coefficient : float
        Side slip of the lead unit, ``beta = beta_R/R + beta_a a_y`` [m per rad, rad/(m/s^2)].
    """

    effective_wheelbase: float
    understeer_gradient: float
    stability_factor: float
    characteristic_speed: float | None
    critical_speed: float | None
    neutral_steer_point: float | None
    static_margin: float | None
    unit_wheelbase: tuple
    unit_understeer: tuple
    articulation_geometric: tuple
    articulation_coefficient: tuple
    sideslip_geometric: float
    sideslip_coefficient: float

    @property
    def understeer_gradient_deg_per_g(self) -> float:
        """Understeer gradient [deg/g] with g = 9.80665 m/s^2."""
        return rad_per_mps2_to_deg_per_g(self.understeer_gradient)

    def gains(self, speed) -> dict:
        """Steady-state gains per rad of steer input at forward speed ``speed`` [m/s] (scalar or array).

        Returns a dict with ``yaw_rate`` [1/s], ``lateral_acceleration`` [m/s^2/rad], ``curvature`` [1/(m rad)],
        ``sideslip`` [-] and ``articulation`` (one array per hitch) [-]. At the critical speed the gains are
        infinite; above it they describe an unstable equilibrium.
        """
        u = np.asarray(speed, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            curvature = 1.0 / (self.effective_wheelbase + self.understeer_gradient * u**2)
            return {
                "yaw_rate": u * curvature,
                "lateral_acceleration": u**2 * curvature,
                "curvature": curvature,
                "sideslip": (self.sideslip_geometric + self.sideslip_coefficient * u**2) * curvature,
                "articulation": [
                    (geometric + coefficient * u**2) * curvature
                    for geometric, coefficient in zip(
                        self.articulation_geometric, self.articulation_coefficient, strict=True
                    )
                ],
            }


def steady_state_handling(vehicle) -> SteadyStateHandling:
    """Steady-state handling figures of a vehicle or :class:`YawPlaneModel`.

    Raises :class:`~vdyn.errors.ModelError` when the steer input cannot hold a steady turn.
    """
    model = yaw_plane_model(vehicle)
    coefficients = model.steady_state_coefficients()
    wheelbase, gradient = coefficients.steer
    neutral = abs(gradient / wheelbase) < NEUTRAL_STEER_TOLERANCE
    if neutral:  # rounding residue of an exactly neutral vehicle
        gradient = 0.0
    factor = gradient / wheelbase
    neutral_point = static_margin = None
    if model.n_units == 1:
        stiffness = model.tire_stiffness
        neutral_point = float(stiffness[1, 0] / stiffness[0, 0])  # yaw moment / lateral force per side slip
        static_margin = -neutral_point / wheelbase
    return SteadyStateHandling(
        effective_wheelbase=wheelbase,
        understeer_gradient=gradient,
        stability_factor=factor,
        characteristic_speed=float(np.sqrt(1.0 / factor)) if factor > 0 else None,
        critical_speed=float(np.sqrt(-1.0 / factor)) if factor < 0 else None,
        neutral_steer_point=neutral_point,
        static_margin=static_margin,
        unit_wheelbase=(wheelbase, *coefficients.hitch_sideslip[0].tolist()),
        unit_understeer=(gradient, *coefficients.hitch_sideslip[1].tolist()),
        articulation_geometric=tuple(coefficients.articulation[0].tolist()),
        articulation_coefficient=tuple(coefficients.articulation[1].tolist()),
        sideslip_geometric=float(coefficients.sideslip[0][0]),
        sideslip_coefficient=float(coefficients.sideslip[1][0]),
    )
