"""wordfreq's Zipf frequency of the most frequent English words, held in data/english_zipf.json so that a
command of common words is read without loading wordfreq's tables (they take longer to load than the whole
command takes to read; a JSON file is read as fast whether or not Python keeps compiled modules).

``python -m llm_mars.text.english_zipf`` rewrites the file from wordfreq; a test holds it to wordfreq's own
figures. A word outside it is looked up in wordfreq (``words.zipf_frequency``).
"""
from __future__ import annotations

import json
from importlib import resources

TOP_N = 5000  # the most frequent words of wordfreq's English list, letters only
_FILE = "english_zipf.json"

ZIPF_EN: dict[str, float] = json.loads(resources.files("llm_mars.data").joinpath(_FILE).read_text("utf-8"))


def table(top_n: int = TOP_N) -> dict[str, float]:
    """The table as wordfreq gives it now."""
    from wordfreq import top_n_list, zipf_frequency

    return {w: zipf_frequency(w, "en") for w in top_n_list("en", top_n) if w.isascii() and w.isalpha()}


if __name__ == "__main__":
    path = resources.files("llm_mars.data").joinpath(_FILE)
    path.write_text(json.dumps(table(), separators=(",", ":")) + "\n", encoding="utf-8")
