"""First-order discrete filters of the 1 kHz loop, one implementation for every stage.

A signal's rate through a first-order low-pass of time constant ``tau``, sampled every
``dt`` (forward Euler, ``a = min(dt / tau, 1)``)::

    r_k = r_{k-1} + a ((x_k - x_{k-1}) / dt - r_{k-1})

It is the rate of the CoM error in the capture step (eq. C1 of
:mod:`eventwalk.phases.capture_step`) and in the DCM feedback (eq. X2 of
:mod:`eventwalk.control.dcm_feedback`), whose DCM error is then ``x + r / omega``.
"""

from __future__ import annotations


def filter_gain(dt: float, tau: float) -> float:
    """``a = min(dt / tau, 1)``: the weight of a new sample in a first-order low-pass."""
    return min(dt / tau, 1.0)


def filtered_rate(rate: float, x: float, last: float, a: float, dt: float) -> float:
    """One step of the filtered rate: ``rate + a ((x - last) / dt - rate)`` (module doc)."""
    return rate + a * ((x - last) / dt - rate)
