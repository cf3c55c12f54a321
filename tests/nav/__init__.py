"""Navigation tests."""
