"""The walking state machine: one module per phase (DSP, SSP, impact, glide)."""
