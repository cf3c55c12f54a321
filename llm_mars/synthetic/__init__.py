"""Synthetic match data whose every value is known by construction, for tests, benches and QA data.

None of it runs the simulator; each generator draws from ``default_rng([seed, STAGE_ID])`` of its
own, so the same seed and config give the same records (and, written to a log, the same bytes).

events.py     what they share: the Timeline that puts their events in log order, and the run
              start, truth pose, odometry and LiDAR scan events more than one of them writes
sensors.py    robots driving waypoints, with noisy odometry, LiDAR and camera marker poses
              (SyntheticConfig, generate): localization tests and the localization bench
qa_match.py   a hand-built match as Records, every fact known (synthetic_match): QA tests and
              the QA training data
match_log.py  small MCAP match logs with the event kinds a real match writes
              (SyntheticMatchConfig, write_synthetic_match): replay, SQL catalog and viewer tests
"""
