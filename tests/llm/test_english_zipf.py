"""The table of common English words is wordfreq's own figures, and a command of common words is read
without loading wordfreq."""
import subprocess
import sys

from llm_mars.text import english_zipf
from llm_mars.text.words import zipf_frequency


def test_the_table_is_wordfreqs():
    # A stale table would change which words the normaliser takes for English; rewrite it with
    # `python -m llm_mars.text.english_zipf`.
    assert english_zipf.ZIPF_EN == english_zipf.table()
    assert len(english_zipf.ZIPF_EN) > 4000


def test_words_outside_the_table_are_looked_up():
    assert "smaurai" not in english_zipf.ZIPF_EN
    assert zipf_frequency("smaurai") == 0.0
    assert "icing" not in english_zipf.ZIPF_EN and zipf_frequency("icing") > 3.0
    assert zipf_frequency("the") == english_zipf.ZIPF_EN["the"]


def test_a_command_of_common_words_loads_no_wordfreq():
    code = ("import sys\n"
            "from llm_mars.llm.normalize import normalize_command\n"
            "normalize_command('Black Samurai, build two legendary cakes on plates 1 and 2; Orange Shogun, "
            "fill the basket with cherries and be home before the end')\n"
            "print('wordfreq' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
