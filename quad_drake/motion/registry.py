"""The desired motions a scenario can choose, by the type of its config.

Each motion config (named as its YAML tag, e.g. ``motion: !Sway {...}``) has
``validate()`` and ``make_motion(nominal, period) -> MotionSource`` (x_des, the
planned contact and load, the trunk's planned acceleration). Adding a motion is its
module and one line below.
"""

import typing

from quad_drake.motion.crawl import Crawl
from quad_drake.motion.gait import Gait
from quad_drake.motion.stance import Stance, Sway
from quad_drake.wiring import connect_inputs

# The first type is the scenario's default, as for the controllers.
MotionConfig = typing.Union[
    Stance,
    Sway,
    Crawl,
    Gait,
]


def add_motion(builder, config: MotionConfig, nominal, signals: dict, period):
    """Adds the desired-motion system ``config`` selects, named "motion",
    its inputs (if any, e.g. the crawl's measured ``contact``) wired from
    ``signals``; a motion with feedback samples it every ``period`` s (the
    plant step)."""
    motion = builder.AddNamedSystem("motion", config.make_motion(nominal, period))
    connect_inputs(builder, motion, signals)
    return motion
