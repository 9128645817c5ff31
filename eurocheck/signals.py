"""Signal processing shared by the solvers and the checks (a neutral, bottom-layer module)."""

from __future__ import annotations

import numpy as np

__all__ = ["lowpass"]


def lowpass(t_s: np.ndarray, x: np.ndarray, f_c_hz: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass filter of a uniformly sampled signal.

    The filter type and order are choices of this tool (EN 14363's exact filter is not
    encoded: it is recalled, uncertain); zero phase keeps the peaks in place. A 2-D ``x`` is
    filtered along its first axis (time), column by column.

    Parameters
    ----------
    t_s
        Time [s], uniformly spaced.
    x
        Signal, any unit: ``(n_t,)`` or ``(n_t, n)``.
    f_c_hz
        Cut-off frequency [Hz].
    order
        Butterworth order (applied forwards and backwards).
    """
    t = np.asarray(t_s, dtype=float)
    dt = float(np.mean(np.diff(t)))
    fs = 1.0 / dt
    x = np.asarray(x, dtype=float)
    if f_c_hz >= fs / 2:
        return x.copy()
    from scipy import signal  # 1 s to import: only when a signal is filtered

    sos = signal.butter(order, f_c_hz, btype="lowpass", fs=fs, output="sos")
    return signal.sosfiltfilt(sos, x, axis=0)
