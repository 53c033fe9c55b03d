"""quad_drake: fuzzy approximation adaptive control of quadruped robots on Drake.

An implementation of Li, Xiao, Ge, "Fuzzy Approximation Adaptive Control of
Quadruped Robots with Kinematics and Dynamics Uncertainties", as a Drake
systems-framework diagram. Subpackages, lowest layer first:

* ``conventions``: orderings and design values truth and belief share;
* ``plant``: the truth: the quadruped plant, its sensors, the push;
* ``estimation``: the belief's feet, contact flags and trunk state;
* ``control``: the belief (kinematics, nominal model, fuzzy systems) and one
  module per controller;
* ``forces``: the force-distribution QP, its neural network, the wrench, the
  QP balance controller;
* ``motion``: desired foot motions, chosen through ``motion.registry``;
* ``analysis``: metrics and figures of a run's log;
* ``signals``: the table of logged signals; ``controllers``: the
  controllers a scenario chooses by its config's type;
* ``scenario``: typed YAML scenarios;
* ``station``: the station diagram and the closed loop around it;
* ``simulation``: running a scenario and writing its outputs;
* ``comparison``, ``bench``: controllers side by side, benchmarks;
* ``cli``: the ``quad-drake`` command.
"""

__version__ = "0.1.0"
