"""Localization of our robots: a particle filter per robot, run as a consumer of the log.

- ``particle_filter``: the filter's step functions and ``ParticleFilterConfig``.
- ``odom_history``: recent odometry, to move delayed observations to the present.
- ``recovery``: augmented MCL (w_slow/w_fast) and sensor resetting from the camera's marker
  pose, with a camera innovation gate: the filter finds its robot again after slip or a kidnapping.
- ``consumer``: ``LocalizationConsumer`` (odometry + LiDAR beacons + camera markers ->
  ``/{robot}/pose_estimate`` and its covariance at 40 Hz).
- ``dead_reckoning``: ``DeadReckoningConsumer``, the odometry-only estimate from the start pose: the
  baseline the filter must beat, and a small exact consumer for replay tests.
"""
