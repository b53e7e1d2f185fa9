"""The Lola-like humanoid: parameters and the MuJoCo model built from them."""
