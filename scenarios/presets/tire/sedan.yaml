# The `sedan` tire preset: a good dry-road passenger-car tire (docs/vehicles.md):
# longitudinal peak 1.0 at s = 0.16, locked F(1) = 0.80 of the peak; lateral peak
# 1.0 at 8.9 degrees, 0.92 of it at 57 degrees. `tire: {preset: sedan}` names it;
# the section's other keys override single keys.
tire:
  model: magic_formula
  B: 10
  C: 1.9
  D: 1.0
  E: 0.9
  mu0: 1.0
  similarity: pacejka
  lateral: {B: 12, C: 1.3, D: 1.0, E: -1.0}
  combined: friction_ellipse
