"""Operator text: word frequencies, spelling, number words, which language a text is in."""
