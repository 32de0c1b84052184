# An elongated box of our own (issue: control): a 0.24 × 0.06 m base, e.g. a boxed chocolate bar multipack.
# Units: metres, kilograms; μ dimensionless.
name: bar
shape: box
dimensions_m: [0.24, 0.06, 0.08]
mass_kg: 0.30
mu_table: {static: 0.33, kinetic: 0.28}
mu_finger: {static: 0.90, kinetic: 0.70}
