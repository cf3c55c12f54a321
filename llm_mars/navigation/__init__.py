"""Navigation like the seed's robots: 1 cm occupancy grid, RRT*, minimum-jerk timing, two PID loops.

One file per algorithm: grid.py (static clearance field + other robots as inflated circles),
rrt_star.py (plan, shortcut), trajectory.py (min-jerk profile), control.py (PID loops, speed
limit near robots), navigator.py (``Navigator``: set_goal / step / cancel / path); home.py (the home zone's
parking spots).
"""
