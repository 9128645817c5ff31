"""Track models for train–track–bridge interaction (thesis §2.3): ballasted track on embankment
and bridge, or no track (the wheels on the bridge beam), and rail irregularity profiles."""

from eurocheck.track.ballasted import ZHAI_2004, BallastedTrack, build_ballasted_system
from eurocheck.track.profiles import LinearProfile, SplineProfile
from eurocheck.track.slab import (
    SLAB_PAPER_V,
    SlabTrack,
    build_slab_system,
    calibrate_bed_stiffness,
    loaded_track_frequency_hz,
    static_track_stiffness_n_m,
)
from eurocheck.track.system import (
    RunningBeam,
    TrackBridgeSystem,
    bare_bridge_system,
    bridge_reference_frequencies,
    rayleigh_coefficients,
)

__all__ = [
    "SLAB_PAPER_V",
    "ZHAI_2004",
    "BallastedTrack",
    "LinearProfile",
    "RunningBeam",
    "SlabTrack",
    "SplineProfile",
    "TrackBridgeSystem",
    "bare_bridge_system",
    "bridge_reference_frequencies",
    "build_ballasted_system",
    "build_slab_system",
    "calibrate_bed_stiffness",
    "loaded_track_frequency_hz",
    "rayleigh_coefficients",
    "static_track_stiffness_n_m",
]
