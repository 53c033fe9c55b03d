"""The desired motions a scenario can choose, by the type of its config.

Each motion config (named as its YAML tag, e.g. ``motion: !Sway {...}``) has
``validate()`` and ``make_motion(nominal) -> LeafSystem`` with an ``x_des``
output [x_d; ẋ_d; ẍ_d] (36) in the hip frames. Adding a motion is its
module and one line below.
"""

import typing

from quad_drake.motion.stance import Stance, Sway

# The first type is the scenario's default, as for the controllers.
MotionConfig = typing.Union[
    Stance,
    Sway,
]


def add_motion(builder, config: MotionConfig, nominal):
    """Adds the desired-motion system ``config`` selects, named "motion"."""
    return builder.AddNamedSystem("motion", config.make_motion(nominal))
