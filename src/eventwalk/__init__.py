"""eventwalk: event-based ZMP walking control (Wahrmann et al., robot Lola) in MuJoCo."""

__version__ = "0.1.0"
