"""Track models for train–track–bridge interaction (thesis §2.3): ballasted track on embankment
and bridge, or no track (the wheels on the bridge beam), and rail irregularity profiles."""

from eurocheck.track.ballasted import ZHAI_2004, BallastedTrack, build_ballasted_system
from eurocheck.track.profiles import LinearProfile, SplineProfile
from eurocheck.track.system import (
    RunningBeam,
    TrackBridgeSystem,
    bare_bridge_system,
    bridge_reference_frequencies,
    rayleigh_coefficients,
)

__all__ = [
    "ZHAI_2004",
    "BallastedTrack",
    "LinearProfile",
    "RunningBeam",
    "SplineProfile",
    "TrackBridgeSystem",
    "bare_bridge_system",
    "bridge_reference_frequencies",
    "build_ballasted_system",
    "rayleigh_coefficients",
]
