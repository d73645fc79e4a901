"""The thrust the advice can count on: what a fuel-flow factor cannot see.

The perf factor (measured over modelled fuel flow) sees drag and TSFC as one number, and sees
no thrust at all: TSFC is per unit thrust, so an engine 5 % weak burns the same fuel at the
same drag and only holds less (issue 23: thrust -5 % leaves the factor at 1.014 where the sim
holds M 0.49 against the model's M 0.5045). The limits the advice chooses speeds within (Vmax,
the ceiling) are therefore computed twice: the model's, and the *assured* ones, with

    thrust available x (1 - unseen deficit) / max(perf factor, 1)  >=  drag,

i.e. the factor taken as all drag (the case that lowers the limits; a TSFC change does not)
and the live engine short by the deficit the factor cannot see. The optima are chosen below
the Vmax of the factor as drag (thrust available / factor = drag: what the fuel flow shows);
an altitude above the assured ceiling is flagged (DEGRADED), the assured figures published.
"""

from __future__ import annotations

import math

# The thrust shortfall the advice covers without seeing it: a design value, the size of the
# thrust perturbation of the perturbed-aircraft study (thrust -5 %; the 3 % engine-to-engine
# asymmetry lies inside it). README, "The advice on aircraft that are not the model".
UNSEEN_THRUST_DEFICIT_FRACTION = 0.05
# The scale is rounded down to this step, so that the assured limits are solved once per
# step and never assume more thrust than the exact scale would.
THRUST_SCALE_STEP = 0.005


def _rounded_down(scale: float) -> float:
    return round(math.floor(scale / THRUST_SCALE_STEP + 1e-9) * THRUST_SCALE_STEP, 6)


def _as_drag(perf_factor: float) -> float:
    """The factor as a drag ratio: at least 1 (a factor below 1 may be TSFC: it raises no
    limit); a factor that is not a finite positive number counts as 1 (the factor's own rules
    reject it)."""
    ok = math.isfinite(perf_factor) and perf_factor > 0
    return max(perf_factor, 1.0) if ok else 1.0


def factor_thrust_scale(perf_factor: float) -> float:
    """1 / max(factor, 1), rounded down: the thrust scale of the advice's Vmax (the factor
    taken as drag)."""
    return _rounded_down(1.0 / _as_drag(perf_factor))


def assured_thrust_scale(perf_factor: float,
                         deficit_fraction: float = UNSEEN_THRUST_DEFICIT_FRACTION) -> float:
    """(1 - deficit) / max(factor, 1), rounded down: the assured limits' thrust scale."""
    return _rounded_down((1.0 - deficit_fraction) / _as_drag(perf_factor))
