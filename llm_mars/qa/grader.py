"""The true answer to a question, from a context's facts, and an automatic grader of free-text answers.

``truth(query, context)`` computes, per question kind, the facts a right answer
must state (``required``), the facts it may state besides (``allowed``: the
robot asked about, the time asked, the numbers behind a comparison) and a short
canonical sentence (the dataset's answer, the reference answerer's output).

``grade(answer, truth, context)`` extracts the facts an answer states (numbers,
robots, places, actions, statuses, colours, yes/no; vocab.extract_facts) and:
- a required fact that is missing makes the answer wrong (missing_facts);
- a stated fact of a kind the truth constrains that is not true is wrong
  (wrong number, wrong robot, wrong place, wrong status: wrong_facts);
- a stated number, robot or place that is nowhere in the context is invented
  (invented_facts), and an invented fact makes the answer wrong.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from ..field import LEGENDARY_RECIPE
from ..msgs.base import OUR_ROBOTS
from .facts import COLORS, ActionRef, PlateCake, QAContext, RobotFacts, TeamFacts
from .questions import COUNT_SUBJECTS, Query, QuestionError
from .vocab import (
    ACTION_WORDS, STATUS_WORDS, Fact, extract_facts, number_key, place_words, places_in, polarity_of, robot_words,
    robots_in, says_fewer, says_tie,
)

_ALWAYS_CHECKED = ("number", "robot", "place")  # may be invented whatever the question
_STOP = frozenset("the a an is are was of to at on in for and or no not its it".split())
# Words of place and robot names: checked as places and robots, not as the reason's words.
_NAME_WORDS = frozenset("stack plate support basket opponent home center waypoint brown yellow pink blue green "
                        "north south black samurai orange shogun".split())


@dataclass(frozen=True)
class Truth:
    kind: str
    subject: str
    required: tuple[Fact, ...]
    allowed: tuple[Fact, ...]
    sentence: str
    winner: str | None = None  # compare: the robot with more ("tie": as many)
    reason: str | None = None  # why_failed: the failure's reason text


@dataclass(frozen=True)
class Grade:
    correct: bool
    wrong_facts: tuple[Fact, ...]
    invented_facts: tuple[Fact, ...]
    missing_facts: tuple[Fact, ...] = ()


def _n(x: float) -> Fact:
    return ("number", number_key(x))


def _ctx(context: QAContext | str) -> QAContext:
    return context if isinstance(context, QAContext) else QAContext.from_xml(context)


def _time_facts(q: Query, ctx: QAContext) -> list[Fact]:
    return [_n(q.at_s)] if q.at_s is not None else [_n(ctx.t_s)]


def _when(q: Query, ctx: QAContext) -> str:
    return f"At {q.at_s:.1f} s, " if q.at_s is not None else ""


def _subject(q: Query, ctx: QAContext) -> tuple[str, list[RobotFacts], list[Fact]]:
    """Who the question is about: a robot of the context, or the team (every robot of the context)."""
    if q.robot is not None:
        r = ctx.robot(q.robot)
        if r is None:
            raise QuestionError(f"the context has no facts about {q.robot} (it is about "
                                f"{', '.join(x.name for x in ctx.robots) or 'nobody'})")
        return robot_words(q.robot), [r], [("robot", q.robot)]
    if len(ctx.robots) == 1:  # a robot context answers about its robot
        r = ctx.robots[0]
        return robot_words(r.name), [r], [("robot", r.name)]
    return "the team", list(ctx.robots), [("robot", r.name) for r in ctx.robots]


_SINGULAR = {"cherries": "cherry", "cakes": "cake", "layers": "layer", "collisions": "collision",
             "actions": "action", "points": "point"}


def _noun(n: int, noun: str) -> str:
    """"1 cherry", "2 cherries": the first plural word of the phrase agrees with n."""
    if n != 1:
        return noun
    words = noun.split()
    for i, w in enumerate(words):
        if w in _SINGULAR:
            words[i] = _SINGULAR[w]
            break
    return " ".join(words)


def _cap(s: str) -> str:
    return s[:1].upper() + s[1:]


# ---------------------------------------------------------------- per kind

_COUNT_PHRASE = {
    "cherries_held": ("holds", "cherries"), "layers_held": ("holds", "layers"),
    "color_layers": ("holds", "{param} layers"), "sorted_cakes": ("placed", "sorted cakes"),
    "unsorted_cakes": ("placed", "unsorted cakes"), "cherries_collected": ("collected", "cherries"),
    "cherries_in_basket": ("put", "cherries in the basket"), "cakes_stolen": ("stole", "cakes"),
    "collisions": ("had", "collisions"), "failures": ("had", "failed actions"),
    "cakes_placed": ("placed", "cakes"),
}


def count_value(subject: str, robots: list[RobotFacts], team: TeamFacts | None, param: str | None) -> int:
    if subject == "cakes_placed":
        return sum(r.sorted_cakes + r.unsorted_cakes for r in robots)
    if team is not None and len(robots) > 1 and subject in ("sorted_cakes", "unsorted_cakes", "cherries_collected",
                                                             "cherries_in_basket", "cakes_stolen"):
        return team.count(subject)
    per = {"cherries_held": lambda r: r.cherries, "layers_held": lambda r: r.layer_count,
           "color_layers": lambda r: r.layers.get(param or "", 0), "collisions": lambda r: r.collisions,
           "failures": lambda r: r.failed}
    if subject in per:
        return sum(per[subject](r) for r in robots)
    return sum(r.count(subject) for r in robots)


def truth_count(q: Query, ctx: QAContext) -> Truth:
    who, robots, who_facts = _subject(q, ctx)
    n = count_value(q.subject, robots, ctx.team_facts, q.param)
    verb, noun = _COUNT_PHRASE[q.subject]
    noun = _noun(n, noun.format(param=q.param))
    if q.subject in ("cherries_in_basket",) and who == "the team":
        sentence = f"{_when(q, ctx)}{n} {_noun(n, 'cherries')} {'is' if n == 1 else 'are'} in the basket."
    else:
        sentence = f"{_when(q, ctx)}{who} {verb} {n} {noun}."
    allowed = who_facts + _time_facts(q, ctx) + ([("color", q.param)] if q.param else [])
    if q.subject == "cherries_in_basket":
        allowed.append(("place", "basket"))
    return Truth(q.kind, q.subject, (_n(n),), tuple(allowed), _cap(sentence))


def _cake_words(c: PlateCake) -> str:
    """"brown, yellow, pink from the bottom (legendary) with a cherry, put there by Black Samurai"."""
    recipe = " (legendary)" if c.layers == LEGENDARY_RECIPE else ""
    cherry = " with a cherry" if c.cherry else ""
    by = f", put there by {robot_words(c.by)}" if c.by else ""
    return f"{', '.join(c.layers)} from the bottom{recipe}{cherry}{by}"


def truth_plate(q: Query, ctx: QAContext) -> Truth:
    """What stands on one of our plates: its cakes, layers bottom first, cherries, who put them there."""
    if q.param is None:
        raise QuestionError("a question about a plate needs the plate's number")
    plate = f"plate_{q.param}"
    cakes = [c for c in ctx.plates if c.plate == plate]
    allowed: list[Fact] = [("place", plate)] + _time_facts(q, ctx) + ([("robot", q.robot)] if q.robot else [])
    allowed += [("robot", c.by) for c in cakes if c.by] + [("color", x) for c in cakes for x in c.layers]
    where = place_words(plate)
    if not cakes:
        return Truth(q.kind, q.subject, (_n(0),), tuple(allowed),
                     f"{_when(q, ctx)}there is no cake on {where}.")
    said = "; ".join(_cake_words(c) for c in cakes)
    return Truth(q.kind, q.subject, (_n(len(cakes)),), tuple(allowed),
                 f"{_when(q, ctx)}{where} has {len(cakes)} {_noun(len(cakes), 'cakes')}: {said}.")


def truth_state(q: Query, ctx: QAContext) -> Truth:
    if q.subject == "plate":
        return truth_plate(q, ctx)
    who, robots, who_facts = _subject(q, ctx)
    team = ctx.team_facts if len(robots) > 1 else None
    allowed = who_facts + _time_facts(q, ctx)
    if q.subject == "tree_status":
        statuses = [r.tree_status for r in robots]
        parts = [f"{robot_words(r.name)} has no tree" if r.tree_status == "no_tree" else
                 f"{robot_words(r.name)}'s tree is {STATUS_WORDS.get(r.tree_status, r.tree_status)}" for r in robots]
        return Truth(q.kind, q.subject, tuple(("status", s) for s in dict.fromkeys(statuses)), tuple(allowed),
                     f"{_when(q, ctx)}{'; '.join(parts)}.")
    if q.subject == "estimate":
        est = team.estimate if team is not None else robots[0].estimate
        if est is None:
            return Truth(q.kind, q.subject, (("polarity", "no"),), tuple(allowed),
                         f"{_when(q, ctx)}{who} has not announced a score estimate.")
        return Truth(q.kind, q.subject, (_n(est),), tuple(allowed + [("polarity", "yes")]),
                     f"{_when(q, ctx)}{who} announced an estimate of {est} points.")
    if q.subject == "at_base":
        yes = team.at_base if team is not None else robots[0].at_base
        if team is not None:
            who_s, be, be_not = ("both robots" if yes else "the robots"), "are", "are not"
        else:
            who_s, be, be_not = who, "is", "is not"
        verb = ("finished" if ctx.ended else be) if yes else ("did not finish" if ctx.ended else be_not)
        return Truth(q.kind, q.subject, (("polarity", "yes" if yes else "no"),), tuple(allowed + [("place", "home")]),
                     f"{_when(q, ctx)}{'yes' if yes else 'no'}, {who_s} {verb} at base.")
    if q.subject == "funny_action":
        yes = team.funny_action if team is not None else robots[0].funny_action
        return Truth(q.kind, q.subject, (("polarity", "yes" if yes else "no"),),
                     tuple(allowed + [("action", "FunnyAction")]),
                     f"{_when(q, ctx)}{'yes' if yes else 'no'}, {who} "
                     f"{'did' if yes else 'did not do'} the funny action.")
    raise QuestionError(f"unknown state subject {q.subject!r}")


def _action_phrase(a: ActionRef) -> str:
    words = ACTION_WORDS.get(a.action, a.action)
    if a.action == "GoTo" and a.target is None:
        return "driving"
    if a.target is None or a.action in ("FillBasket", "ReturnHome"):
        return words
    if a.action == "TakeLayers":
        return f"taking {a.target} layers"
    if a.action in ("Wait", "AnnounceScore", "GoToPoint"):
        return f"{words} ({a.target})"
    return f"{words} {place_words(a.target)}"


def _action_facts(a: ActionRef) -> list[Fact]:
    facts: list[Fact] = [("action", a.action)]
    if a.target is not None and a.action == "TakeLayers":
        facts.append(("color", a.target))
    elif a.target is not None and a.action in ("Wait", "AnnounceScore", "GoToPoint"):
        # "wait (2)", "announce the score (40)": the action's number is part of the true answer
        facts += [f for f in extract_facts(str(a.target)) if f[0] == "number"]
    elif a.target is not None:
        facts += [("place", p) for p in places_in(place_words(a.target))]
    return facts


def truth_location(q: Query, ctx: QAContext) -> Truth:
    if q.subject == "opponent":
        name = q.param or "opponent_1"
        o = ctx.opponent(name)
        allowed = [("robot", name)] + _time_facts(q, ctx)
        if o is None or o.place is None or o.t_s is None:
            return Truth(q.kind, q.subject, (("polarity", "no"),), tuple(allowed),
                         f"{_cap(robot_words(name))} has not been seen.")
        return Truth(q.kind, q.subject, (("place", o.place),), tuple(allowed + [_n(o.t_s), _n(o.seen)]),
                     f"{_cap(robot_words(name))} was last seen near {_near(o.place)} at {o.t_s:.1f} s.")
    who, robots, who_facts = _subject(q, ctx)
    required: list[Fact] = []
    allowed = who_facts + _time_facts(q, ctx)
    parts = []
    for r in robots:
        if r.place is None:
            parts.append(f"the position of {robot_words(r.name)} is unknown")
            required.append(("status", "unknown"))
            continue
        required.append(("place", r.place))
        if r.x_m is not None and r.y_m is not None:
            allowed += [_n(r.x_m), _n(r.y_m)]
        parts.append(f"{robot_words(r.name)} is near {_near(r.place)}")
    return Truth(q.kind, q.subject, tuple(required), tuple(allowed), _cap(f"{_when(q, ctx)}{'; '.join(parts)}."))


def _near(place: str) -> str:
    """A place after "near": the basket takes its article (numbered places, waypoints and stacks read as names)."""
    words = place_words(place)
    return "the basket" if words == "basket" else words


def truth_why_failed(q: Query, ctx: QAContext) -> Truth:
    who, robots, who_facts = _subject(q, ctx)
    failures = [(f, r) for r in robots for f in r.failures]
    if q.at_s is not None:  # the failure nearest the time asked, at most a second after it
        failures = [x for x in failures if x[0].t_s <= q.at_s + 1.0]
        failures.sort(key=lambda x: abs(x[0].t_s - q.at_s))  # type: ignore[operator]
    else:
        failures.sort(key=lambda x: -x[0].t_s)
    allowed = who_facts + _time_facts(q, ctx)
    if not failures:
        # "Why did Orange Shogun stop at 40 s?" with nothing failed: what it was doing then is the rest of
        # the answer (finished its tree, idle, waiting), so that is said too, and its facts are allowed.
        doing = truth_doing(q, ctx)
        then = "a" + doing.sentence[1:] if doing.sentence.startswith("At ") else doing.sentence
        said = allowed + list(doing.required + doing.allowed) + [("status", "failure")]  # "no failure" names it
        return Truth(q.kind, q.subject, (("polarity", "no"),), tuple(said),
                     f"{who} had no failure{' by then' if q.at_s is not None else ''}; {then}")
    f, r = failures[0]
    action = ActionRef(f.action, f.target)
    required = [("action", f.action), ("robot", r.name)] if len(robots) > 1 else [("action", f.action)]
    reason_facts = [x for x in extract_facts(f.reason) if x[0] in ("number", "place", "robot", "color")]
    allowed += _action_facts(action) + reason_facts + [_n(f.t_s), ("status", "failure")]
    sentence = (f"{robot_words(r.name)} failed {_action_phrase(action)} at {f.t_s:.1f} s because "
                f"{_reason_words(f.reason)}.")
    return Truth(q.kind, q.subject, tuple(required), tuple(allowed), _cap(sentence), reason=f.reason)


def _reason_words(reason: str) -> str:
    return re.sub(r"\b[a-z]+(?:_[a-z0-9]+)+\b", lambda m: place_words(m.group(0)), reason)


def truth_doing(q: Query, ctx: QAContext) -> Truth:
    who, robots, who_facts = _subject(q, ctx)
    required: list[Fact] = []
    allowed = who_facts + _time_facts(q, ctx)
    parts = []
    for r in robots:
        name = robot_words(r.name)
        if r.now is not None:
            required += _action_facts(r.now)
            if r.now.since_s is not None:
                allowed.append(_n(r.now.since_s))
            since = f" since {r.now.since_s:.1f} s" if r.now.since_s is not None else ""
            parts.append(f"{name} is {_action_phrase(r.now)}{since}")
        elif r.tree_status in ("success", "failure"):
            required.append(("status", r.tree_status))
            parts.append(f"{name} has {'finished' if r.tree_status == 'success' else 'failed'} its tree")
        else:
            required.append(("status", "idle"))
            parts.append(f"{name} is idle")
    return Truth(q.kind, q.subject, tuple(required), tuple(allowed), _cap(f"{_when(q, ctx)}{'; '.join(parts)}."))


_INFINITIVE = {
    "GoTo": "go to", "GoToPoint": "drive to a point", "TakeStack": "take", "TakeLayers": "take",
    "Restack": "restack its layers", "PlaceCake": "place a cake on", "CollectCherries": "collect cherries at",
    "DropCherry": "drop a cherry on", "FillBasket": "fill the basket", "StealCake": "steal a cake from",
    "ReturnHome": "return home", "FunnyAction": "do the funny action", "AnnounceScore": "announce the score",
    "Wait": "wait",
}


def _will(a: ActionRef) -> str:
    words = _INFINITIVE.get(a.action, a.action)
    if a.target is None or a.action in ("FillBasket", "ReturnHome", "Restack"):
        return words
    if a.action == "TakeLayers":
        return f"take {a.target} layers"
    if a.action in ("Wait", "AnnounceScore", "GoToPoint"):
        return f"{words} ({a.target})"
    return f"{words} {place_words(a.target)}"


def truth_next(q: Query, ctx: QAContext) -> Truth:
    who, robots, who_facts = _subject(q, ctx)
    required: list[Fact] = []
    allowed = who_facts + _time_facts(q, ctx)
    parts = []
    for r in robots:
        if r.next is not None:
            required += _action_facts(r.next)
            parts.append(f"next, {robot_words(r.name)} will {_will(r.next)}")
        else:
            required.append(("polarity", "no"))
            parts.append(f"{robot_words(r.name)} has no next action")
    return Truth(q.kind, q.subject, tuple(required), tuple(allowed), _cap(f"{_when(q, ctx)}{'; '.join(parts)}."))


_SCORE_WORDS = {"cake_layers": "cake layers", "legendary": "the legendary bonus", "cake_cherries": "cherries on cakes",
                "basket": "the basket", "end_zone": "the end zone", "funny_action": "the funny action"}


def truth_score(q: Query, ctx: QAContext) -> Truth:
    allowed: list[Fact] = _time_facts(q, ctx) + [_n(v) for v in ctx.breakdown.values()]
    if q.subject == "opponent":
        return Truth(q.kind, q.subject, (_n(ctx.opponent_score),), tuple(allowed + [_n(ctx.score)]),
                     f"{_when(q, ctx)}the opponents have {ctx.opponent_score} points.")
    if q.subject == "part":
        part = q.param or "basket"
        v = ctx.breakdown.get(part, 0)
        return Truth(q.kind, q.subject, (_n(v),), tuple(allowed + [_n(ctx.score)]),
                     f"{_when(q, ctx)}points from {_SCORE_WORDS.get(part, part)}: {v}.")
    return Truth(q.kind, q.subject, (_n(ctx.score),), tuple(allowed + [_n(ctx.opponent_score)]),
                 f"{_when(q, ctx)}the team has {ctx.score} points.")


_COMPARE_PHRASE = {
    "cherries_collected": ("collected", "cherries"), "sorted_cakes": ("placed", "sorted cakes"),
    "cakes_placed": ("placed", "cakes"), "collisions": ("had", "collisions"),
    "cherries_held": ("holds", "cherries"), "layers_held": ("holds", "layers"),
}


def truth_compare(q: Query, ctx: QAContext) -> Truth:
    robots = [r for r in ctx.robots if r.name in OUR_ROBOTS]
    if len(robots) != 2:
        raise QuestionError("a comparison needs a team context (both robots)")
    a, b = robots
    va, vb = (count_value(q.subject, [r], None, q.param) for r in (a, b))
    verb, noun = _COMPARE_PHRASE[q.subject]
    allowed: list[Fact] = [("robot", a.name), ("robot", b.name), _n(va), _n(vb), _n(abs(va - vb))]
    allowed += _time_facts(q, ctx)
    if va == vb:
        return Truth(q.kind, q.subject, (), tuple(allowed),
                     f"{_when(q, ctx)}both robots {verb} {va} {_noun(va, noun)}.".replace("holds", "hold"),
                     winner="tie")
    win, lose, vw, vl = (a, b, va, vb) if va > vb else (b, a, vb, va)
    return Truth(q.kind, q.subject, (("robot", win.name),), tuple(allowed),
                 _cap(f"{_when(q, ctx)}{robot_words(win.name)} {verb} more {noun}: {vw} against {vl} for "
                      f"{robot_words(lose.name)}."), winner=win.name)


_TRUTHS = {"count": truth_count, "state": truth_state, "location": truth_location, "why_failed": truth_why_failed,
           "doing": truth_doing, "score": truth_score, "next": truth_next, "compare": truth_compare}


def truth(query: Query, context: QAContext | str) -> Truth:
    """The true answer facts (and canonical sentence) to a question about this context."""
    if query.kind not in _TRUTHS:
        raise QuestionError(f"unknown question kind {query.kind!r}; kinds: {', '.join(_TRUTHS)}")
    t = _TRUTHS[query.kind](query, _ctx(context))
    return Truth(t.kind, t.subject, t.required, t.allowed, _cap(t.sentence), t.winner, t.reason)


# ---------------------------------------------------------------- grading

def context_facts(context: QAContext | str) -> set[Fact]:
    """Every fact the context states (what an answer may mention without inventing it): those its text
    says, and the counts of its robots together (a team total is the sum of facts it states)."""
    ctx = context if isinstance(context, QAContext) else None
    text = context.to_xml() if isinstance(context, QAContext) else context
    facts = set(extract_facts(text))
    if ctx is not None and len(ctx.robots) > 1:
        for subject in COUNT_SUBJECTS:
            for param in (COLORS if subject == "color_layers" else (None,)):
                facts.add(("number", str(count_value(subject, list(ctx.robots), ctx.team_facts, param))))
    return facts


def _content_words(text: str) -> set[str]:
    return {w for w in re.findall(r"[a-z]+", text.lower().replace("_", " "))
            if len(w) > 2 and w not in _STOP and w not in _NAME_WORDS}


def grade(answer_text: str, truth_facts: Truth, context: QAContext | str) -> Grade:
    """Right when every required fact is stated, no stated fact contradicts the truth and none is invented."""
    stated = extract_facts(answer_text)
    in_context = context_facts(context)
    allowed = set(truth_facts.required) | set(truth_facts.allowed)
    if truth_facts.reason is not None:
        # Words of the true reason are true ("nothing to steal" is not the status "idle").
        allowed |= set(extract_facts(_reason_words(truth_facts.reason)))
    if ("polarity", "no") in allowed:
        allowed.add(("number", "0"))  # "no failure", "none": a zero said in words
    checked = {t for t, _ in allowed} - {"polarity"}
    wrong: list[Fact] = []
    invented: list[Fact] = []
    for f in dict.fromkeys(stated):
        if f in allowed:
            continue
        if f[0] in _ALWAYS_CHECKED and f not in in_context:
            invented.append(f)
        elif f[0] in checked:
            wrong.append(f)
    missing: list[Fact] = []
    said = set(stated)
    for f in truth_facts.required:
        if f[0] == "polarity":
            if polarity_of(answer_text) != f[1]:
                wrong.append(("polarity", polarity_of(answer_text)))
        elif f not in said:
            missing.append(f)
    if truth_facts.winner is not None:
        ours = [r for r in robots_in(answer_text) if r in OUR_ROBOTS]
        if truth_facts.winner == "tie":
            if not says_tie(answer_text):
                missing.append(("status", "tie"))
        elif ours:
            first = ours[0]
            other = next((r for r in ours if r != first), None)
            named_winner = (other or next(r for r in OUR_ROBOTS if r != first)) if says_fewer(answer_text) else first
            if named_winner != truth_facts.winner:
                wrong.append(("robot", named_winner))
    if truth_facts.reason is not None:
        want = _content_words(_reason_words(truth_facts.reason))
        got = _content_words(answer_text)
        if want and len(want & got) * 2 < len(want):
            missing.append(("reason", truth_facts.reason))
    return Grade(not wrong and not invented and not missing, tuple(wrong), tuple(invented), tuple(missing))
