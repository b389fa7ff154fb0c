"""Published reference values that several test files compare against (docs/contract/reference-values.md).

Only values used in more than one file live here; each test still names its source.
"""

# Goland wing flutter with Theodorsen strip theory at ρ = 1.225 kg/m³ ("exact", Patil,
# Hodges & Cesnik, J. Aircraft 2001, Table 2)
GOLAND_FLUTTER_SPEED = 137.2  # m/s
GOLAND_FLUTTER_FREQUENCY = 70.7  # rad/s
