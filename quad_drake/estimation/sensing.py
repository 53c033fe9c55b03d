"""The belief's estimators in a diagram: what the robot makes of its sensors."""

from quad_drake.estimation.contact import ContactDetection, ContactEstimator
from quad_drake.estimation.feet import make_foot_estimator
from quad_drake.estimation.trunk import TrunkEstimator, TrunkStateEstimator
from quad_drake.wiring import connect_inputs

# The trunk estimator's outputs a controller may read.
TRUNK_ESTIMATE = ("p_WB_est", "v_WB_est", "rpy_WB_est", "omega_B_est")


def add_estimators(builder, signals: dict, foot_sensing: str, theta_belief,
                   contact_detection: ContactDetection, plant_step,
                   torque_sensing, force_std, nominal,
                   trunk_estimator: TrunkEstimator = TrunkEstimator()) -> dict:
    """Adds "foot_estimator" (``foot_sensing``'s x_foot, xdot_foot, from the
    believed lengths ``theta_belief`` (4, 3), m), "contact_estimator"
    (the contact flags from the measured forces, updated every
    ``plant_step`` s, thresholds set for the force noise ``force_std``, N)
    and "trunk_estimator" (``TrunkStateEstimator``: the trunk's pose and
    velocity from the IMU and those feet, with the ``nominal`` model's foot
    radius and gravity), their inputs from ``signals`` (the station's measured
    ports, name -> OutputPort); returns the signals the belief reads: the
    measured ones with x_foot, xdot_foot, contact and the trunk estimate
    (p_WB_est, v_WB_est, rpy_WB_est, omega_B_est) added, and without
    tau_contact when ``torque_sensing`` is "none". With ``adapted`` feet the
    foot estimator's ``theta_hat`` input is left for the caller to connect
    to the controller (``connect_adapted_feet``)."""
    feet = builder.AddNamedSystem("foot_estimator",
                                  make_foot_estimator(foot_sensing, theta_belief))
    for i in range(feet.num_input_ports()):
        port = feet.get_input_port(i)
        if port.get_name() != "theta_hat":
            builder.Connect(signals[port.get_name()], port)
    contact = builder.AddNamedSystem(
        "contact_estimator", ContactEstimator(plant_step, contact_detection, force_std))
    connect_inputs(builder, contact, signals)
    belief = dict(signals, x_foot=feet.GetOutputPort("x_foot"),
                  xdot_foot=feet.GetOutputPort("xdot_foot"), contact=contact.contact_output)
    trunk = builder.AddNamedSystem("trunk_estimator", TrunkStateEstimator(
        trunk_estimator, plant_step, nominal))
    connect_inputs(builder, trunk, belief)
    belief.update({name: trunk.GetOutputPort(name) for name in TRUNK_ESTIMATE})
    if torque_sensing == "none":
        del belief["tau_contact"]
    return belief


def connect_adapted_feet(builder, controller):
    """Connects the controller's θ̂ to the foot estimator of ``adapted`` feet
    (a state output of the controller: no algebraic loop); nothing to do
    for the other choices."""
    feet = builder.GetSubsystemByName("foot_estimator")
    if feet.HasInputPort("theta_hat"):
        builder.Connect(controller.GetOutputPort("theta_hat"), feet.GetInputPort("theta_hat"))
