"""The tiny model fixture (tiny_model) lives in tests/conftest.py, shared with the replay tests."""
