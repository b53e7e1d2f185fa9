"""The MuJoCo simulation: model compilation, sensors, terrain, the closed loop, rendering."""
