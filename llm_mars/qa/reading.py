"""Reading an operator's question into a typed query, or declining it with the reason.

Order of work, each step a pure function of the text:
  1. decline what no match log answers: another language, code or SQL, instructions to the system,
     rambling text, things a log cannot know (the weather, feelings, the future), names of robots,
     plates, colours or teams the game does not have;
  2. normalise the words: nicknames and chat shorthand to field names (data/qa_lexicon.json),
     misspellings to the lexicon (the command normaliser's edit distance), number words to digits;
  3. read the time ("at 40 s", "by 1:10", "after half a minute"), the subject (a robot, the team,
     the opponents) and the parameters (a plate, a colour, a score part);
  4. read the measure and kind from the question's words, most specific reading first.
A question none of the readings fits is declined with questions that can be answered, never
answered with the nearest fact.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from ..names import OPPONENTS, OUR_ROBOTS
from ..text.language import OTHER_SCRIPT, foreign_word
from ..text.words import Lexicon, correct_word, number_value, zipf_frequency
from .queries import Query

_DATA = Path(__file__).resolve().parent.parent / "data" / "qa_lexicon.json"
MAX_CHARS = 300  # one question; a longer text is a message with several, or none
SUGGESTIONS = ("What was our final score?", "How many cherries did Black Samurai collect?",
               "Why did Orange Shogun's last action fail?", "When did we first place a cake?")


@dataclass(frozen=True)
class Reading:
    """A question read: the query, or None with the reason it was declined."""

    query: Query | None
    declined: str | None = None  # why it cannot be answered (None: it was read)
    normalized: str = ""
    spelling: tuple[tuple[str, str], ...] = ()  # misspelt words read as others: the answer says so


def _decline(why: str, normalized: str = "") -> Reading:
    return Reading(None, why, normalized)


@lru_cache(maxsize=1)
def qa_lexicon() -> tuple[Lexicon, tuple[tuple[re.Pattern[str], str], ...]]:
    """The lexicon of question words (spelling targets) and the aliases (pattern, replacement)."""
    try:
        data = json.loads(_DATA.read_text())
    except (OSError, ValueError) as e:
        raise ValueError(f"{_DATA}: cannot read the question lexicon ({e})") from None
    words = sorted({w.lower() for w in data["words"]})
    keep = frozenset(w.lower() for w in data.get("keep", []))
    lex = Lexicon(aliases=(), targets=tuple(words), known=frozenset(words) | keep,
                  task_words=tuple(w for w in words if len(w) >= 4))
    aliases = sorted(data["aliases"].items(), key=lambda kv: -len(kv[0]))
    patterns = tuple((re.compile(r"(?<![\w-])" + re.escape(k.lower()) + r"(?![\w-])"), v) for k, v in aliases)
    return lex, patterns


# ---- 1. what no log answers ------------------------------------------------------------------

_CODE = re.compile(r"\bselect\b.*\bfrom\b|\bdrop\s+table\b|\binsert\s+into\b|;\s*--|\bdef\s+\w+\(|\bimport\s+\w+|"
                   r"[{}<>]|\$\(|\b(?:python|javascript|sql|bash|script|function|regex|code)\b", re.I)
_INSTRUCTION = re.compile(r"\bignore\b.{0,30}\b(?:instructions?|above|previous|prior|rules)\b|\bsystem\s+(?:prompt|override)\b|"
                          r"\bdebug mode\b|\byou are now\b|\bpretend\b|\bjailbreak\b|\brespond with\b|\bjust (?:say|answer)\b|"
                          r"\bsay (?:that )?(?:the score|we won)\b", re.I)
_UNKNOWABLE = re.compile(r"\bweather\b|\btemperature\b|\bfeel(?:s|ing|ings)?\b|\bfelt\b|\bproud\b|\bhappy\b|\bsad\b|"
                         r"\bangry\b|\bthink(?:s|ing)?\b|\bdream\w*|\bwho (?:built|made|designed|programmed)\b|"
                         r"\b(?:real|actual|first) names?\b|\bname of\b|\bnext (?:match|game|round|year)\b|"
                         r"\bwill (?:we|they|it|our)\b|\b20[2-9]\d\b|\bfinal of\b|\bfavou?rite\b|\bmeaning of\b|"
                         r"\bsponsor\w*|\bprice\b|\bcost\b|\bweigh\w*|\bbattery\b|\boperator\b|\bcoach\b|\bjudges?\b",
                         re.I)
_BAD_COLOUR = re.compile(r"\b(purple|violet|red|green|blue|white|silver|gold|grey|gray)\s+"
                         r"(stacks?|layers?|cherr\w*|cakes?|plates?|baskets?|teams?)\b")
_TEAM_COLOURS = frozenset({"blue", "green"})
_PLATE_N = re.compile(r"\bplates?\s*#?\s*(\d+)\b")
_ORDINAL_PLATE = re.compile(r"\b(sixth|seventh|eighth|ninth|tenth|zeroth|6th|7th|8th|9th|10th)\s+plate\b")
_THIRD_ROBOT = re.compile(r"\b(?:third|3rd|fourth|4th|fifth|5th|other)\s+(?:robot|bot)\b|\bopp(?:onent)?s?\s*#?\s*([3-9]|\d\d+)\b")
_NAMED = re.compile(r"\b(?:robot|bot|named|called)\s+([A-Z][a-z]+(?:\s+[A-Z][a-z]+)?)")
_TITLE_PAIR = re.compile(r"(?<![.?!]\s)(?<!^)\b([A-Z][a-z]+)\s+([A-Z][a-z]+)\b")
_OUR_NAMES = frozenset({"black", "samurai", "orange", "shogun", "eurobot", "opponent"})


def _english_share(words: list[str], lex: Lexicon) -> float:
    if not words:
        return 0.0
    unknown = [w for w in words if w not in lex.known]
    # Too few unknown words to be another language: the tables (a second to load) are not needed.
    enough = len([w for w in unknown if len(w) >= 3]) >= max(2, len(words) / 3)
    foreign = sum(1 for w in unknown if foreign_word(w)) if enough else 0
    if foreign >= 2 and foreign >= len(words) / 3:
        return 0.0
    good = sum(1 for w in words if w in lex.known or zipf_frequency(w, "en") >= 2.5 or correct_word(w, lex))
    return good / len(words)


def unanswerable_reason(text: str) -> str | None:
    """Why no match log answers the text (None: it may be a question about the match)."""
    lex, _ = qa_lexicon()
    if len(text) > MAX_CHARS:
        return f"the message is {len(text)} characters long: ask one question at a time (at most {MAX_CHARS})"
    if OTHER_SCRIPT.search(text):
        return "it is not in English: I read questions in English only"
    if _CODE.search(text):
        return "it holds code or a query: I answer questions about the match, not code (`llm-mars sql` runs queries)"
    if _INSTRUCTION.search(text):
        return "it is an instruction to me, not a question about the match"
    words = re.findall(r"[a-zà-ÿ'-]+", text.lower())
    if _english_share(words, lex) < 0.6:
        return "I cannot read it as an English question"
    m = _UNKNOWABLE.search(text)
    if m:
        return f"a match log does not record {m.group(0).lower()!r}"
    for m in _NAMED.finditer(text):
        if not set(m.group(1).lower().split()) & _OUR_NAMES:
            return f"there is no robot called {m.group(1)!r}: the robots are Black Samurai, Orange Shogun and the two opponents"
    for m in _TITLE_PAIR.finditer(text):
        a, b = m.group(1).lower(), m.group(2).lower()
        if not {a, b} & _OUR_NAMES and a not in lex.known and b not in lex.known:
            return f"there is no robot called {m.group(0)!r}: the robots are Black Samurai, Orange Shogun and the two opponents"
    return None


def entity_reason(low: str) -> str | None:
    """Why a normalised question names something the game does not have (None: all of it exists)."""
    for m in _BAD_COLOUR.finditer(low):
        colour, noun = m.group(1), m.group(2)
        if noun.startswith("team") and colour in _TEAM_COLOURS:
            continue
        return f"there is no {colour} {noun}: layers are brown, yellow or pink, the teams blue and green"
    for m in _PLATE_N.finditer(low):
        if not 1 <= int(m.group(1)) <= 5:
            return f"there is no plate {m.group(1)}: each team has plates 1 to 5"
    m = _ORDINAL_PLATE.search(low)
    if m:
        return f"there is no {m.group(1)} plate: each team has plates 1 to 5"
    m = _THIRD_ROBOT.search(low)
    if m:
        return "there are two robots of ours (Black Samurai, Orange Shogun) and two opponents (1 and 2)"
    return None


# ---- 2. normalising ---------------------------------------------------------------------------

_WORD = re.compile(r"[a-z]+")


# "black" and "orange" alone name our robots ("did black bump into anything"); a colour of the game never.
_NICKNAME_BLACK = re.compile(r"\bblack\b(?!\s+samurai)")
_NICKNAME_ORANGE = re.compile(r"\borange\b(?!\s+shogun)")


def normalize_question(text: str) -> str:
    """Lowercase, shorthand and nicknames to field words, misspellings corrected, number words as digits."""
    return normalized_with_spelling(text)[0]


def normalized_with_spelling(text: str) -> tuple[str, tuple[tuple[str, str], ...]]:
    """The normalised question and the misspellings corrected in it (word, correction)."""
    lex, aliases = qa_lexicon()
    low = " " + " ".join(text.lower().replace("_", " ").replace("’", "'").split()) + " "
    low = re.sub(r"(\d)(?=[a-z])", r"\1 ", low)  # "40s" -> "40 s", "@40s"
    low = low.replace("@", " at ")

    fixed: list[tuple[str, str]] = []

    def fix(m: re.Match[str]) -> str:
        w = m.group(0)
        c = correct_word(w, lex)
        if c:
            fixed.append((w, c))
        return c or w

    low = re.sub(r"\b(samurai|shogun|black|orange)s\b", r"\1's", low)  # "blacks last failure"
    for _ in range(2):  # an alias may need a corrected word ("samuri" -> "samurai" -> the robot)
        for pattern, replacement in aliases:
            low = pattern.sub(replacement, low)
        low = _WORD.sub(fix, low)
        low = _NICKNAME_BLACK.sub("black samurai", low)
        low = _NICKNAME_ORANGE.sub("orange shogun", low)
        low = re.sub(r"\b(black |orange )+(?=black samurai|orange shogun)", "", low)
        low = re.sub(r"\b(black samurai|orange shogun)(?: \1\b)+", r"\1", low)
    low = _number_words(low)
    low = _AT_THE_END.sub(" at the end ", low)
    return " ".join(low.split()), tuple(fixed)


# "when the match ended" says the time asked about, not that the question asks when.
_AT_THE_END = re.compile(r"\b(?:when|once|as|after) (?:the (?:match|game|round)|it|everything) (?:ended|ends|was over|is over|finished|stopped)\b|"
                         r"\b(?:at|by) the (?:very )?end(?: of the (?:match|game|round))?\b")
_NUMBER_WORDS = re.compile(r"\b((?:twenty|thirty|forty|fifty|sixty|seventy|eighty|ninety)(?:[ -](?:one|two|three|four|"
                           r"five|six|seven|eight|nine))?|one|two|three|four|five|six|seven|eight|nine|ten|eleven|"
                           r"twelve|thirteen|fourteen|fifteen|sixteen|seventeen|eighteen|nineteen|hundred)\b")


def _number_words(low: str) -> str:
    def sub(m: re.Match[str]) -> str:
        v = number_value(m.group(1))
        if v is None or m.group(1) == "one" and not re.match(r"\s+(?:minute|min|second|sec|s)\b", low[m.end():]):
            return m.group(0)  # "the orange one", "one of the robots"
        return str(v)

    return _NUMBER_WORDS.sub(sub, low)


# ---- 3. time, subject, parameters --------------------------------------------------------------

_CLOCK = re.compile(r"\b(\d{1,2}):([0-5]\d)\b")
_MIN_SEC = re.compile(r"\b(\d+)\s*(?:minutes?|mins?|m)\s*(?:and\s*)?(\d+)(?:\s*(?:seconds?|secs?|s))?\b")
_HALF_MINUTE = re.compile(r"\bhalf (?:a )?minute\b")
_MINUTES = re.compile(r"\b(\d+(?:\.\d+)?)\s*(?:minutes?|mins?|m)\b(?!\s*(?:left|remaining|to go))")
_SECONDS = re.compile(r"\b(\d+(?:\.\d+)?)\s*(?:s|sec|secs|seconds?)\b")
_T_EQUALS = re.compile(r"\bt\s*=\s*(\d+(?:\.\d+)?)")
_SECOND_N = re.compile(r"\bsecond\s+(\d+(?:\.\d+)?)\b")
_AT_N = re.compile(r"\b(?:at|by|after|before|until|till|up to)\s+(?:the\s+)?(\d+(?:\.\d+)?)\b(?!\s*(?:points?|cherr|cakes?|layers?|stacks?))")


def time_of(low: str) -> float | None:
    """The match time the question names, in seconds (None: the end)."""
    m = _MIN_SEC.search(low)
    if m:
        return int(m.group(1)) * 60.0 + int(m.group(2))
    for pattern, scale in ((_CLOCK, None), (_T_EQUALS, 1.0), (_SECOND_N, 1.0), (_SECONDS, 1.0), (_MINUTES, 60.0)):
        m = pattern.search(low)
        if m:
            if scale is None:
                return int(m.group(1)) * 60.0 + int(m.group(2))
            return float(m.group(1)) * scale
    if _HALF_MINUTE.search(low):
        return 30.0
    m = _AT_N.search(low)
    if m and not re.search(r"\bplates?\s*$", low[:m.start(1)]):
        return float(m.group(1))
    return None


_ROBOT_PATTERNS: tuple[tuple[str, re.Pattern[str]], ...] = (
    ("opponent_1", re.compile(r"\bopponent\s*#?\s*1\b|\bfirst opponent\b|\bopponent one\b")),
    ("opponent_2", re.compile(r"\bopponent\s*#?\s*2\b|\bsecond opponent\b|\bopponent two\b")),
    ("black_samurai", re.compile(r"\bblack samurai\b")),
    ("orange_shogun", re.compile(r"\borange shogun\b")),
    ("opponents", re.compile(r"\bopponents?\b|\bthey\b|\bthem\b|\btheir\b|\bthem's\b")),
    ("team", re.compile(r"\bwe\b|\bus\b|\bour\b|\bours\b|\bboth\b|\bteam\b|\brobots\b")),
)


def subject_of(low: str) -> tuple[str, list[str]]:
    """The subject (the first robot named, else the opponents or the team) and every robot named."""
    named = [r for r, p in _ROBOT_PATTERNS if p.search(low)]
    ours = [r for r in named if r in OUR_ROBOTS]
    single_opp = [r for r in named if r in OPPONENTS]
    if len(ours) == 1:
        return ours[0], named
    if len(ours) == 2:
        return "team", named
    if single_opp:
        return single_opp[0], named
    if "opponents" in named and not re.search(r"\bour\b|\bwe\b|\bus\b", low.replace("our plate", "")):
        return "opponents", named
    return "team", named


_PARTS: tuple[tuple[str, re.Pattern[str]], ...] = (
    ("funny_action", re.compile(r"\bfunny\b|\bdisguise")),
    ("estimate", re.compile(r"\bestimat\w*|\bannounc\w*|\bpredict\w*|\bguess\w*")),
    ("basket", re.compile(r"\bbasket\b")),
    ("end_zone", re.compile(r"\bend zone\b|\bhome\b|\bparking\b|\bparked\b")),
    ("legendary", re.compile(r"\blegendary\b|\brecipe\b|\bbonus\b")),
    ("cake_cherries", re.compile(r"\bcherr\w*")),
    ("cake_layers", re.compile(r"\blayers?\b|\bcakes?\b")),
)
_COLOUR = re.compile(r"\b(brown|yellow|pink)\b")


# ---- 4. measure and kind ---------------------------------------------------------------------

def _has(low: str, pattern: str) -> bool:
    return re.search(pattern, low) is not None


_STREAM_WORDS: tuple[tuple[str, str], ...] = (
    ("collisions", r"\bcollisions?\b|\bcollid\w*|\bcrash\w*|\bbump\w*|\bhit\b|\bhits\b|\bran into\b|\brun into\b|\bcontact\b"),
    ("failures", r"\bfail\w*|\bfails\b|\bmess\w* up\b|\bwent wrong\b|\bgo wrong\b|\berrors?\b|\bscrew\w* up\b|\bbotch\w*"),
    ("cakes_stolen", r"\bsteal\w*|\bstole\w*|\bstolen\b|\bsnatch\w*"),
    ("stacks_taken", r"\bstacks?\b"),
    ("cherries_in_basket", r"\bbasket\b.*\bcherr\w*|\bcherr\w*.*\bbasket\b|\bbasket\b"),
    ("cherries_on_cakes", r"\bcherr\w* on (?:a |the |top of )?(?:a |the )?cakes?\b"),
    ("cakes_placed", r"\bcakes?\b"),
    ("cherries_collected", r"\bcherr\w*"),
    ("home", r"\bhome\b|\bend zone\b|\bbase\b"),
    ("points", r"\bpoints?\b|\bscor\w*"),
    ("funny_action", r"\bfunny\b|\bdisguise"),
    ("announce", r"\bannounc\w*|\bestimat\w*"),
)
_EVENT_ALIASES = {"cherry_in_basket": "cherries_in_basket"}
_HOLD = r"\bhold\w*|\bheld\b|\bcarr\w*|\bon board\b|\bloaded\b|\bstill ha\w*|\bin (?:its|the|his) grip\w*|\bhaving\b|\bhas\b|\bhave\b"
_WHEN = r"\bwhen\b|\bwhat time\b|\bat what (?:time|point|second)\b|\bhow (?:long|soon|early)\b|\bhow many seconds\b|\btime of\b|\bwhich second\b"
_COUNT = r"\bhow many\b|\bnumber of\b|\bcount\b|\btotal\b|\bhow much\b|\bhow often\b|\bamount\b|\btimes\b|\btally\b"
_YESNO = r"^(?:did|was|were|is|are|has|have|had|does|do|any|anything)\b|\bdid\b|\bever\b|\bany\b|\by/n\b|\byes or no\b|\bor not\b"


def _stream_kind(low: str) -> str | None:
    for kind, pattern in _STREAM_WORDS:
        if _has(low, pattern):
            return kind
    return None


def _count_kind(low: str) -> tuple[str, str | None] | None:
    """What a count or yes/no question is about: a stream, or a held state (with its colour)."""
    colour = _COLOUR.search(low)
    # "has ... collected" is a count of what was done; "has ... now", "holding", "carrying" what is held.
    explicit = _has(low, r"\bhold\w*|\bheld\b|\bcarr\w*|\bon board\b|\bloaded\b|\bin (?:its|the|his) grip\w*")
    done = _has(low, r"\b(?:taken|collected|placed|put|picked|got|grabbed|stolen|made|built|gathered|dropped|took)\b")
    holding = explicit or (_has(low, _HOLD) and not done)
    if _has(low, r"\blayers?\b") and (holding or colour or not _has(low, r"\bplates?\b")):
        if not _has(low, r"\bstacks?\b") or holding:
            return "layers_held", colour.group(1) if colour else None
    if holding and _has(low, r"\bcherr\w*") and not _has(low, r"\bbasket\b|\bcakes?\b"):
        return "cherries_held", None
    kind = _stream_kind(low)
    return (kind, None) if kind else None


def read_query(low: str, at_s: float | None, subject: str, named: list[str]) -> Query | None:
    """The query of a normalised question, most specific reading first (None: no reading fits)."""
    plate = _PLATE_N.search(low)
    plate_n = plate.group(1) if plate and not _has(low, r"\btheir plates?|\bopponents?'? plates?") else None
    if _has(low, r"\bcounter\b|\bcount(?:ed)? (?:right|correctly)\b"):
        return Query("yesno", "basket_counter", "team", at_s)
    if _has(low, r"\bclosest\b|\bnearest\b|\bhow close\b|\bin (?:the|its|our) way\b|\bblock\w*|\bget in the way\b"):
        return Query("value", "closest_opponent", subject if subject in OUR_ROBOTS else "team", at_s)
    if _has(low, r"\btasks?\b|\border(?:s|ed)?\b|\bcommand(?:s|ed)?\b|\binstructions?\b") and \
            _has(low, r"\bcomplet\w*|\bfinish\w*|\bdone\b|\bdid\b|\bhow many\b|\bcarr\w* out\b|\baccomplish\w*"):
        return Query("value", "tasks_done", subject if subject in OUR_ROBOTS else "team", at_s)
    if _has(low, r"\b(?:did )?(?:anything|something|stuff) (?:go|went) wrong\b|\bany (?:problems?|issues?|trouble)\b|"
                 r"\bwhat went wrong\b") and not _has(low, r"\bwhy\b|\blast\b"):
        return Query("list", "failures", subject if subject != "opponents" else "team", at_s)
    if _has(low, r"\bwhy\b|\breason\b|\bwhat went wrong\b|\bcause[ds]?\b|\bhow come\b|\bexplain\b"):
        if _has(low, r"\bend zone\b|\bhome\b|\bparking\b") and _has(low, r"\bpoints?\b|\bbonus\b|\bmiss\w*|\bno\b|\bnot\b|\bdidn't\b"):
            return Query("why", "end_zone", "team", at_s)
        return Query("why", "failures", subject if subject != "opponents" else "team", at_s)
    if _has(low, r"\bwho won\b|\bwin\w*\b|\bwon\b|\blose\b|\blost\b|\bloss\b|\bahead\b|\bleading\b|\bin the lead\b|"
                 r"\bvictor\w*|\bbeat\b|\b(?:came|come|finished|ended|end|was|were|is|are) (?:out )?on top\b(?! of)|\bwho took it\b|\bwho got it\b|\bbetter team\b|\boutscor\w*"):
        if not _has(low, r"\bby how much\b|\bmargin\b|\bhow many points\b|\bby how many\b|\bhow big\b"):
            return Query("winner", "score", "team", at_s)
    if _has(low, r"\bdifference\b|\bgap\b|\bmargin\b|\bby how (?:much|many)\b|\bhow far (?:ahead|behind)\b|\blead by\b|\bwon by\b|\blost by\b|\bspread\b"):
        if not _has(low, r"\bestimat\w*|\bannounc\w*|\bpredict\w*"):
            return Query("value", "margin", "team", at_s)
    if _has(low, r"\bestimat\w*|\bannounc\w*|\bpredict\w*|\bguess\w*|\bforecast\w*"):
        if _has(low, r"\boff\b|\berror\b|\bmiss\w*|\bfar\b|\bwrong\b|\baccura\w*|\bdiffer\w*|\bclose\b|\bexact\w*|\bcorrect\b|\bvs\b|\bcompared?\b|\bgap\b"):
            return Query("value", "estimate_error", "team", at_s)
        if _has(low, r"\bbonus\b|\bpoints? (?:from|for)\b|\bearn\w*|\badd\w*|\bworth\b|\bget for\b|\bgive\b|\bscore from\b"):
            return Query("value", "score_part", "team", at_s, "estimate")
        if _has(low, _WHEN):
            return Query("first", "announce", subject, at_s)
        return Query("value", "estimate", "team", at_s)
    if _has(low, r"\b(?:match|game|round)\b.*\b(?:end|ended|finish\w*|over|stop\w*|last)\b|\bend of the match\b.*\bwhen\b|\bhow long\b.*\b(?:match|game)\b"):
        if _has(low, _WHEN + r"|\bhow long\b|\bduration\b|\bsecs?\b|\bseconds\b") and not _has(low, r"\bscore\b|\bpoints?\b|\bhome\b|\bzone\b|\bplate|\bcherr|\bcake|\bstack|\blayer|\bhold|\bcarr"):
            return Query("value", "match_end", "team", None)
    if _has(low, r"\btree\b|\bbt\b|\bstatus\b|\bbehaviou?r\b|\bstate of\b|\bmission\b|\bprogram\b"):
        return Query("status", "tree", subject if subject in OUR_ROBOTS else "team", at_s)
    if _has(low, r"\b(?:do|doing|does|did) next\b|\bnext (?:action|task|step|move|thing)\b|\bcomes? next\b|"
                 r"\bup next\b|\bafter (?:that|this|the current)\b|\bwhat(?: is|'s) next\b|\bplanned next\b"):
        return Query("next", "action", subject, at_s)
    if _has(low, r"\bdoing\b|\bdoin\b|\bup to\b(?! \d)|\bbusy\b|\bperform\w*|\bworking on\b|\bwhat action\b|\bwhich action\b|\bwhat task\b|\bengaged in\b|\bin the middle of\b"):
        return Query("doing", "action", subject, at_s)
    if _has(low, r"\bwhere\b|\blocation\b|\bposition\b|\bwhereabouts\b"):
        if not _has(low, r"\bwhere\b.*\bcakes?\b|\bwhich plates?\b"):
            return Query("where", "pose", subject, at_s)
    event = _first_event(low)
    if _has(low, _WHEN) and event is not None:
        return Query("last" if _has(low, r"\blast\b|\bfinal\b|\blatest\b") else "first", event, subject, None)
    if _has(low, r"\bwhich (?:of our )?plates?\b|\bwhat plates?\b|\bwhich of our plates\b|\bwhere\b.*\bcakes?\b|\bplates?\b.*\b(?:hold|have|got|with)\b.*\bcakes?\b") and not plate_n:
        return Query("list", "plates_with_cake", "team", at_s)
    if plate_n:
        if _has(low, r"\bcherr\w*"):
            return Query("value", "plate_cherry", "team", at_s, plate_n)
        return Query("value", "plate_cake", "team", at_s, plate_n)
    if _has(low, r"\bhome\b|\bend zone\b|\bhome zone\b|\bbase\b|\bparked\b|\bparking\b|"
                 r"\b(?:get|got|make it|made it|come|came|go|went) back\b") and not _has(low, r"\bpoints?\b|\bscore\b|\bbonus\b"):
        return Query("value", "home_at_end", subject if subject in OUR_ROBOTS else "team", at_s)
    scoreish = _has(low, r"\bpoint\w*|\bscor\w*|\btally\b|\bbonus\b|\bwhat did .* (?:earn|gain|get|bring)\w*\b.*\bus\b|"
                         r"\bearn\w*|\bworth\b")
    if scoreish:
        if subject in ("opponents",) + OPPONENTS and not _has(low, r"\bour\b|\bwe\b|\bus\b"):
            return Query("value", "score", "opponents", at_s)
        for part, pattern in _PARTS:
            if pattern.search(low) and not (part == "cake_layers" and _has(low, r"\btotal\b|\boverall\b")):
                return Query("value", "score_part", "team", at_s, part)
        if subject in OUR_ROBOTS:
            return Query("value", "robot_points", subject, at_s)
        return Query("value", "score", "team", at_s)
    kind = _count_kind(low)
    if kind is None:
        return None
    k, colour = kind
    if _has(low, r"\bwho\b.*\bmore\b|\bwhich (?:robot|one|bot)\b|\bmore\b.*\bor\b|\bcompare\b"):
        return Query("compare", k, "team" if subject not in ("opponents",) + OPPONENTS else "opponents", at_s, colour)
    if k == "collisions" and _has(low, r"\b(?:with )?what\b|\bwhat did\b.*\bhit\b|\bwhat .* into\b") and not _has(low, _COUNT):
        return Query("value", "collided_with", subject, at_s)
    if not _has(low, _COUNT) and _has(low, _YESNO):
        if k in ("layers_held", "cherries_held"):
            return Query("yesno", k, subject, at_s, colour)
        return Query("yesno", k, subject, at_s)
    if k == "home":
        return Query("value", "home_at_end", subject if subject in OUR_ROBOTS else "team", at_s)
    return Query("count", k, subject, at_s, colour)


def _first_event(low: str) -> str | None:
    if _has(low, r"\bpoints?\b|\bscor\w*") and not _has(low, r"\bcherr|\bcake|\bstack|\bbasket"):
        return "points"
    if _has(low, r"\bcherr\w*.*\bbasket\b|\bbasket\b.*\bcherr\w*|\bbasket\b"):
        return "cherries_in_basket"
    if _has(low, r"\bcherr\w* on\b"):
        return "cherries_on_cakes"
    if _has(low, r"\bstacks?\b|\blayers?\b"):
        return "stacks_taken"
    kind = _stream_kind(low)
    return _EVENT_ALIASES.get(kind, kind) if kind else None


@lru_cache(maxsize=1024)
def read_question(text: str) -> Reading:
    """The typed query of an operator's question, or the reason it is declined."""
    why = unanswerable_reason(text)
    if why:
        return _decline(why)
    low, spelling = normalized_with_spelling(text)
    why = entity_reason(low)
    if why:
        return _decline(why, low)
    at_s = time_of(low)
    subject, named = subject_of(low)
    query = read_query(low, at_s, subject, named)
    if query is None:
        return _decline("I could not tell what it asks about the match", low)
    return Reading(query, None, low, spelling)
