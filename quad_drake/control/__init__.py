"""The belief and the controllers: kinematics linear in the link lengths, the
nominal model, fuzzy systems, and one module per controller."""
