"""LLM-MARS: a language model runs a team of two Eurobot 2023 robots through dialogue."""
__version__ = "0.1.0"
