"""The IMU's accelerometer (truth to measurement).

The gyro is part of ``QuadrupedSensors`` (ω_B from the state, with its
noise and bias). The accelerometer needs the plant's accelerations, which
depend on the actuation: read directly it would close an algebraic loop
through any controller that uses it, as a real IMU's sampling breaks it.
``SampledAccelerometer`` holds Drake's ``Accelerometer`` reading once per
plant step, with its own seeded noise source, so that adding it changes no
other noise sequence.
"""

import numpy as np
from pydrake.common import RandomDistribution
from pydrake.math import RigidTransform
from pydrake.systems.primitives import RandomSource
from pydrake.systems.sensors import Accelerometer

from quad_drake.framework import WitnessFreeLeafSystem


class SampledAccelerometer(WitnessFreeLeafSystem):
    """Sample-and-hold of a specific force, every ``period`` s and at
    initialization, with additive noise.

    Input ports:
      specific_force (m/s², 3): Drake's ``Accelerometer`` measurement
        R_BW (a_WS − g_W), the sensor frame S at the trunk frame B.
      noise (3, only with ``accel_std`` > 0): standard-normal samples.
    Output ports:
      accel_B (m/s², 3): the held reading plus ``accel_std`` × noise; a
        state output (no direct feedthrough).
    """

    def __init__(self, period, accel_std=0.0):
        super().__init__()
        self._accel_std = float(accel_std)
        self.specific_force_input = self.DeclareVectorInputPort("specific_force", 3)
        self.noise_input = (self.DeclareVectorInputPort("noise", 3)
                            if self._accel_std > 0 else None)
        state = self.DeclareDiscreteState(3)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._update)
        self.accel_output = self.DeclareStateOutputPort("accel_B", state)

    def _update(self, context, discrete_state):
        reading = self.specific_force_input.Eval(context)
        if self.noise_input is not None:
            reading = reading + self._accel_std * self.noise_input.Eval(context)
        discrete_state.set_value(reading)


def add_accelerometer(builder, handles, trunk, period, accel_std=0.0):
    """Adds Drake's ``Accelerometer`` at the origin of ``trunk`` (the trunk
    frame B), "accelerometer", its sampler "imu_accelerometer" and, with
    noise, its own RandomSource "imu_noise"; returns the sampler."""
    plant = handles.plant
    sensor = builder.AddNamedSystem("accelerometer", Accelerometer(
        trunk, RigidTransform(), plant.gravity_field().gravity_vector()))
    builder.Connect(plant.get_body_poses_output_port(), sensor.get_body_poses_input_port())
    builder.Connect(plant.get_body_spatial_velocities_output_port(),
                    sensor.get_body_velocities_input_port())
    builder.Connect(plant.get_body_spatial_accelerations_output_port(),
                    sensor.get_body_accelerations_input_port())
    sampler = builder.AddNamedSystem("imu_accelerometer",
                                     SampledAccelerometer(period, accel_std))
    builder.Connect(sensor.get_measurement_output_port(), sampler.specific_force_input)
    if sampler.noise_input is not None:
        noise = builder.AddNamedSystem("imu_noise", RandomSource(
            RandomDistribution.kGaussian, 3, period))
        builder.Connect(noise.get_output_port(), sampler.noise_input)
    return sampler
