"""quad_drake: fuzzy approximation adaptive control of quadruped robots on Drake.

An implementation of Li, Xiao, Ge, "Fuzzy Approximation Adaptive Control of
Quadruped Robots with Kinematics and Dynamics Uncertainties", as a Drake
systems-framework diagram. Modules, one per concept:

* ``model``: the quadruped MultibodyPlant (truth) and its conventions;
* ``kinematics``: leg kinematics linear in the link lengths (belief-side);
* ``nominal_model``: what the controller believes about the robot;
* ``disturbance``: the external push ``DisturbanceSource``;
* ``sensors``: truth to measured signals;
* ``pd_gravity``: the baseline joint PD + gravity controller;
* ``scenario``: typed YAML scenarios;
* ``diagram``: wiring everything into one Diagram;
* ``simulation``: running a scenario and writing its outputs;
* ``cli``: the ``quad-drake`` command.
"""

__version__ = "0.1.0"
