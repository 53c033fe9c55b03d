# How wrong the link lengths may be: L1 and L3 too long by e and L2 too
# short by e on every leg (per link, not a uniform scale), e from −30 % to
# +30 %. 4 s of `paper`.
base:
  scenario_name: paper
  scenario_text: "{duration: 4.0}"
controllers: compared
grid:
  kinematic_error: [[-0.3, 0.3, -0.3], [-0.15, 0.15, -0.15], [0.0, 0.0, 0.0],
                    [0.15, -0.15, 0.15], [0.3, -0.3, 0.3]]
