# A user-defined object: a paperback lying flat. Units: metres, kilograms; μ dimensionless.
name: book
shape: box
dimensions_m: [0.24, 0.17, 0.04]
mass_kg: 0.8
mu_table: {static: 0.35, kinetic: 0.30}
mu_finger: {static: 0.70, kinetic: 0.60}
