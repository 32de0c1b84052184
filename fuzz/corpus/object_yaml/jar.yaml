# A user-defined cylinder: a glass jar of jam standing upright. Units: metres, kilograms; μ dimensionless.
name: jar
shape: cylinder
radius_m: 0.04
height_m: 0.15
mass_kg: 0.5
com_height_m: 0.06        # optional; the jam sits low (default: half the height)
mu_table: {static: 0.40, kinetic: 0.32}
mu_finger: {static: 0.60, kinetic: 0.50}
