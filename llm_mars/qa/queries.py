"""Typed queries over a match timeline, and the sentence that answers each.

A query is a measure of a kind of thing, about a subject, as of a time:

    measure   count | first | last | yesno | value | list | why | status | doing | where | compare | winner
    kind      what is measured: an event stream (cherries collected, stacks taken, collisions ...),
              a state (cherries held, what stands on a plate), or a score
    subject   "team" (our two robots), one of ours, "opponents", one opponent
    at_s      the time: the state as of then (None: the end of what was recorded)
    param     a plate number, a colour, a score part

Event-stream kinds compose with every measure that reads a stream: "how many", "when first",
"when last", "did ... ever" are one stream read four ways, so a new kind of event answers all four
questions at once. ``execute`` computes the value from the timeline and says it in one sentence; the
answer names what it answered (the subject, the time), so a question read wrongly is visibly so.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable

from ..names import NS_PER_S, OPPONENTS, OUR_ROBOTS
from .timeline import Timeline, pose_at, running_action, tree_status

SUBJECTS: tuple[str, ...] = ("team",) + OUR_ROBOTS + ("opponents",) + OPPONENTS
COLORS: tuple[str, ...] = ("brown", "yellow", "pink")
SCORE_PARTS: tuple[str, ...] = ("cake_layers", "legendary", "cake_cherries", "basket", "end_zone", "funny_action",
                                "estimate")
# Kinds read as a stream of timed events (each one a count of 1).
STREAMS: tuple[str, ...] = ("cherries_collected", "cherries_in_basket", "cherries_on_cakes", "cakes_placed",
                            "stacks_taken", "collisions", "failures", "cakes_stolen", "points", "home",
                            "funny_action", "announce")
STATES: tuple[str, ...] = ("cherries_held", "layers_held")
# Queries that read where the robots were (the recorded poses, most of a log's bytes).
NEEDS_POSES: frozenset[str] = frozenset({"home", "home_at_end", "end_zone", "pose", "closest_opponent"})
# (end_zone: a why-question about the end-zone points looks at both robots: its subject is the team)
MEASURES: tuple[str, ...] = ("count", "first", "last", "yesno", "value", "list", "why", "status", "doing", "next",
                             "where", "compare", "winner")
VALUES: tuple[str, ...] = ("score", "score_part", "margin", "estimate", "estimate_error", "match_end", "plate_cake",
                           "plate_cherry", "plates_with_cake", "home_at_end", "collided_with", "end_zone",
                           "basket_counter", "closest_opponent", "tasks_done", "failures", "robot_points")
BASKET_POINTS = 5  # Eurobot 2023: a basket present on the field is worth 5, a right counter 5 more
COUNTER_POINTS = 5


class QueryError(ValueError):
    """A query the executor has no meaning for; says which field."""


@dataclass(frozen=True)
class Query:
    measure: str
    kind: str
    subject: str = "team"
    at_s: float | None = None
    param: str | None = None

    def text(self) -> str:
        """The query in a few words ("count cherries_collected black_samurai at 40.0 s")."""
        parts = [self.measure, self.kind, self.subject]
        if self.param is not None:
            parts.append(str(self.param))
        if self.at_s is not None:
            parts.append(f"at {self.at_s:.1f} s")
        return " ".join(parts)


@dataclass(frozen=True)
class Answer:
    text: str
    value: object
    query: Query


# ---- words -----------------------------------------------------------------------------------

_NAMES = {"black_samurai": "Black Samurai", "orange_shogun": "Orange Shogun", "opponent_1": "opponent 1",
          "opponent_2": "opponent 2", "team": "our team", "opponents": "the opponents"}


def name(subject: str) -> str:
    return _NAMES.get(subject, subject.replace("_", " "))


def _cap(s: str) -> str:
    return s[:1].upper() + s[1:]


def _s(t_ns: int) -> str:
    return f"{t_ns / NS_PER_S:.1f} s"


def _n(n: int, one: str, many: str | None = None) -> str:
    return f"{n} {one if n == 1 else (many or one + 's')}"


def _when(q: Query) -> str:
    return "" if q.at_s is None else f" by {q.at_s:.1f} s"


def _at_ns(tl: Timeline, q: Query) -> int:
    return tl.end_ns if q.at_s is None else min(int(round(q.at_s * NS_PER_S)), tl.end_ns)


def members(subject: str) -> tuple[str, ...]:
    if subject == "team":
        return OUR_ROBOTS
    if subject == "opponents":
        return OPPONENTS
    if subject in SUBJECTS:
        return (subject,)
    raise QueryError(f"subject {subject!r} is none of {', '.join(SUBJECTS)}")


def _side(subject: str) -> str:
    return "theirs" if subject in ("opponents",) + OPPONENTS else "ours"


# ---- event streams ---------------------------------------------------------------------------

def _team_of(tl: Timeline, subject: str) -> str:
    return tl.their_team if _side(subject) == "theirs" else tl.team


def stream(tl: Timeline, kind: str, subject: str, param: str | None = None) -> list[int]:
    """The times of the events of a kind for a subject, in order (one entry per event)."""
    who = set(members(subject))
    if kind == "cherries_collected":
        return [e.t_ns for e in tl.elements if e.kind == "cherry" and e.change == "taken" and e.robot in who
                and (e.place or "").startswith("support")]
    if kind == "cherries_in_basket":
        team = _team_of(tl, subject)
        return [e.t_ns for e in tl.elements if e.kind == "cherry" and e.change == "in_basket"
                and e.place == f"basket_{team}" and (subject in ("team", "opponents") or e.robot in who)]
    if kind == "cherries_on_cakes":
        return [e.t_ns for e in tl.elements if e.kind == "cherry" and e.change == "on_cake" and e.robot in who]
    if kind == "failures":
        return [t for t, _, _, _ in failures(tl, subject)]
    if kind in ("cakes_placed", "cakes_stolen", "funny_action", "announce"):
        action, phase = {"cakes_placed": ("place_cake", "succeeded"), "cakes_stolen": ("steal_cake", "succeeded"),
                         "funny_action": ("funny_action", "succeeded"),
                         "announce": ("announce_score", "succeeded")}[kind]
        return [a.t_ns for a in tl.actions if a.robot in who and a.phase == phase
                and (action is None or a.action == action)]
    if kind == "stacks_taken":
        # A stack is taken once however many of its layers the robot lifted (one by one or all three).
        seen: dict[str, int] = {}
        for e in tl.elements:
            if e.kind == "layer" and e.change == "taken" and e.robot in who and (e.place or "").startswith("stack"):
                seen.setdefault(f"{e.robot}:{e.place}", e.t_ns)
        return sorted(seen.values())
    if kind == "collisions":
        return [t for t, _, _ in collisions(tl, subject)]
    if kind == "points":
        team = _team_of(tl, subject)
        scores = [s for s in tl.scores if s.team == team]
        start = scores[0].total if scores and scores[0].t_ns <= tl.start_ns else 0
        return [s.t_ns for s in scores if s.total > start and s.t_ns > tl.start_ns] [:1] + \
            [b.t_ns for a, b in zip(scores, scores[1:]) if b.total > a.total and b.t_ns > tl.start_ns][1:]
    if kind == "home":
        return sorted(t for r in who for t in arrivals_home(tl, r))
    raise QueryError(f"kind {kind!r} is not an event stream ({', '.join(STREAMS)})")


def failures(tl: Timeline, subject: str) -> list[tuple[int, str, str, str | None]]:
    """(time, robot, action, reason) per failed action, in order. A robot with a tree fails an action
    when its leaf ends FAILURE (a path not found fails it as much as a slipping gripper, and the
    gripper's failure is the leaf's); a robot without one (an opponent) when its mechanism reports it."""
    from .conventions import is_action_node

    out: list[tuple[int, str, str, str | None]] = []
    for r in members(subject):
        if tl.transitions.get(r):
            out += [(tr.t_ns, r, _snake(tr.node_type), tr.reason) for tr in tl.transitions[r]
                    if tr.status == "FAILURE" and is_action_node(tr.node_type)]
        else:
            out += [(a.t_ns, r, a.action, a.reason) for a in tl.actions if a.robot == r and a.phase == "failed"]
    return sorted(out, key=lambda f: f[0])


def collisions(tl: Timeline, subject: str) -> list[tuple[int, str, str]]:
    """(time, robot, what it hit) per collision; one between two robots of the subject counts once."""
    who = set(members(subject))
    out: list[tuple[int, str, str]] = []
    logged: set[tuple[int, frozenset[str]]] = set()
    for c in tl.collisions:
        if c.robot not in who:
            continue
        if c.other in who:  # both robots log the same contact
            key = (c.t_ns, frozenset((c.robot, c.other)))
            if key in logged:
                continue
            logged.add(key)
        out.append((c.t_ns, c.robot, c.other))
    return sorted(out)


def _home_centre(tl: Timeline, team: str) -> tuple[float, float, float]:
    from ..field import load_field  # the field map is data; imported where it is used

    f = load_field()
    cx, cy = f.plates[f.home_plate(team)]  # type: ignore[arg-type]
    return cx, cy, float(f.raw["plate_size_m"]) / 2.0 + float(f.robot["radius_m"])


def in_home(tl: Timeline, robot: str, x: float, y: float) -> bool:
    cx, cy, half = _home_centre(tl, tl.their_team if robot in OPPONENTS else tl.team)
    return abs(x - cx) <= half and abs(y - cy) <= half


def arrivals_home(tl: Timeline, robot: str) -> list[int]:
    """When the robot entered its home zone from outside (a robot that starts there arrives after leaving)."""
    out, inside = [], None
    for p in tl.poses.get(robot, []):
        now = in_home(tl, robot, p.x_m, p.y_m)
        if now and inside is False:
            out.append(p.t_ns)
        inside = now
    return out


def home_at(tl: Timeline, robot: str, at_ns: int) -> bool | None:
    p = pose_at(tl.poses.get(robot, []), at_ns)
    return None if p is None else in_home(tl, robot, p.x_m, p.y_m)


# ---- states ----------------------------------------------------------------------------------

def held(tl: Timeline, robot: str, at_ns: int, kind: str, color: str | None = None) -> int:
    """Elements of a kind ("cherry" or "layer") the robot held at a time."""
    holder: dict[str, str | None] = {}
    for e in tl.elements:
        if e.t_ns > at_ns:
            break
        if e.kind == kind and (color is None or e.element_id.startswith(f"layer_{color}_")):
            holder[e.element_id] = e.holder if e.change == "taken" else None
    return sum(1 for h in holder.values() if h == robot)


def plates(tl: Timeline, at_ns: int, team: str | None = None) -> dict[int, tuple[list[str], bool]]:
    """Our plates with something on them: number -> (layer colours bottom to top, a cherry on top)."""
    team = team or tl.team
    where: dict[str, tuple[str | None, int]] = {}
    order = 0
    for e in tl.elements:
        if e.t_ns > at_ns:
            break
        order += 1
        where[e.element_id] = (e.place if e.change in ("placed", "on_cake") and e.holder is None else None, order)
    out: dict[int, tuple[list[str], bool]] = {}
    prefix = f"plate_{team}_"
    for eid, (place, _) in sorted(where.items(), key=lambda kv: kv[1][1]):
        if not place or not place.startswith(prefix):
            continue
        n = int(place[len(prefix):])
        colours, cherry = out.get(n, ([], False))
        if eid.startswith("layer_"):
            colours = colours + [eid.split("_")[1]]
        else:
            cherry = True
        out[n] = (colours, cherry)
    return {n: v for n, v in out.items() if v[0] or v[1]}


def score_at(tl: Timeline, team: str, at_ns: int) -> tuple[int, dict[str, int]]:
    if tl.final is not None and at_ns >= tl.final.t_ns:
        return tl.final.scores.get(team, 0), dict(tl.final.breakdown.get(team, {}))
    total, parts = 0, {}
    for s in tl.scores:
        if s.t_ns > at_ns:
            break
        if s.team == team:
            total, parts = s.total, dict(s.breakdown)
    return total, parts


def announced(tl: Timeline) -> int | None:
    from .conventions import announced_value

    for a in tl.actions:
        if a.action == "announce_score" and a.phase == "succeeded" and a.robot in OUR_ROBOTS:
            return announced_value(a.reason, a.params)
    return None


# ---- the sentences ---------------------------------------------------------------------------

_COUNT_NOUN = {  # (one, many, "subject VERB n NOUN ...")
    "cherries_collected": ("cherry", "cherries", "collected {n} from the supports"),
    "cherries_in_basket": ("cherry", "cherries", "put {n} in the basket"),
    "cherries_on_cakes": ("cherry", "cherries", "put {n} on cakes"),
    "cakes_placed": ("cake", "cakes", "placed {n} on plates"),
    "stacks_taken": ("stack", "stacks", "took {n}"),
    "cakes_stolen": ("cake", "cakes", "stole {n}"),
    "funny_action": ("funny action", "funny actions", "did {n}"),
    "announce": ("score announcement", "score announcements", "made {n}"),
    "home": ("arrival home", "arrivals home", "made {n}"),
    "points": ("scoring event", "scoring events", "had {n}"),
}
_EVENT_PHRASE = {
    "cherries_collected": "collected a cherry", "cherries_in_basket": "put a cherry in the basket",
    "cherries_on_cakes": "put a cherry on a cake", "cakes_placed": "placed a cake",
    "stacks_taken": "took a stack", "collisions": "collided", "failures": "had an action fail",
    "cakes_stolen": "stole a cake", "points": "scored", "home": "got home", "funny_action": "did the funny action",
    "announce": "announced the score",
}


def _count(tl: Timeline, q: Query, at_ns: int) -> Answer:
    who = name(q.subject)
    if q.kind in STATES:
        if q.subject not in OUR_ROBOTS + OPPONENTS:
            n = sum(held(tl, r, at_ns, "cherry" if q.kind == "cherries_held" else "layer", q.param)
                    for r in members(q.subject))
        else:
            n = held(tl, q.subject, at_ns, "cherry" if q.kind == "cherries_held" else "layer", q.param)
        noun = (_n(n, "cherry", "cherries") if q.kind == "cherries_held"
                else _n(n, f"{q.param} layer" if q.param else "cake layer"))
        when = "at the end" if q.at_s is None else f"at {at_ns / NS_PER_S:.1f} s"
        return Answer(f"{_cap(who)} held {noun} {when}.", n, q)
    times = [t for t in stream(tl, q.kind, q.subject, q.param) if t <= at_ns]
    n = len(times)
    if q.kind == "collisions":
        hits = [c for c in collisions(tl, q.subject) if c[0] <= at_ns]
        what = sorted({name(o) if o in _NAMES else o.replace("_", " ") for _, _, o in hits})
        extra = f" (with {', '.join(what)})" if what else ""
        return Answer(f"{_cap(who)} had {_n(n, 'collision')}{_when(q)}{extra}.", n, q)
    if q.kind == "failures":
        return Answer(f"{_cap(who)} had {_n(n, 'failed action')}{_when(q)}.", n, q)
    one, many, verb = _COUNT_NOUN[q.kind]
    if q.kind == "cherries_in_basket" and q.subject in ("team", "opponents"):
        whose = "our" if q.subject == "team" else "their"
        return Answer(f"{_n(n, one, many)} {'was' if n == 1 else 'were'} in {whose} basket"
                      f"{_when(q) or ' at the end'}.".capitalize().replace("our basket", "our basket"), n, q)
    return Answer(f"{_cap(who)} {verb.format(n=_n(n, one, many))}{_when(q)}.", n, q)


def _first_or_last(tl: Timeline, q: Query, at_ns: int) -> Answer:
    times = [t for t in stream(tl, q.kind, q.subject, q.param) if t <= at_ns]
    phrase = _EVENT_PHRASE[q.kind]
    who = _cap(name(q.subject))
    if not times:
        return Answer(f"{who} never {phrase.replace('had ', 'had ', 1)}{_when(q)}.".replace("never had", "never had"),
                      None, q)
    t = times[0] if q.measure == "first" else times[-1]
    which = "first" if q.measure == "first" else "last"
    return Answer(f"{who} {which} {phrase} at {_s(t)}.", t / NS_PER_S, q)


def _yesno(tl: Timeline, q: Query, at_ns: int) -> Answer:
    if q.kind in STREAMS:
        times = [t for t in stream(tl, q.kind, q.subject, q.param) if t <= at_ns]
        who = _cap(name(q.subject))
        if not times:
            return Answer(f"No: {who} never {_EVENT_PHRASE[q.kind]}{_when(q)}.", False, q)
        return Answer(f"Yes: {who} {_EVENT_PHRASE[q.kind]} ({_n(len(times), 'time')}, first at {_s(times[0])}).",
                      True, q)
    if q.kind in STATES:
        a = _count(tl, q, at_ns)
        return Answer(("Yes. " if a.value else "No. ") + a.text, bool(a.value), q)
    return _value(tl, q, at_ns)


def _plate_words(colours: list[str], cherry: bool) -> str:
    layers = ", ".join(colours) if colours else "no layers"
    legendary = " (a legendary cake)" if colours == list(COLORS) else ""
    return f"{layers} (bottom to top){legendary}, {'with' if cherry else 'no'} cherry on top"


def _value(tl: Timeline, q: Query, at_ns: int) -> Answer:
    k = q.kind
    if k == "score":
        team = _team_of(tl, q.subject)
        total, _ = score_at(tl, team, at_ns)
        whose = "The opponents' score" if _side(q.subject) == "theirs" else "Our score"
        return Answer(f"{whose}{' at ' + _s(at_ns) if q.at_s is not None else ''} is {total} points.", total, q)
    if k == "score_part":
        _, parts = score_at(tl, tl.team, at_ns)
        part = q.param or "cake_layers"
        v = int(parts.get(part, 0))
        return Answer(f"We have {_n(v, 'point')} from {part.replace('_', ' ')}{_when(q)}.", v, q)
    if k == "margin":
        ours, theirs = score_at(tl, tl.team, at_ns)[0], score_at(tl, tl.their_team, at_ns)[0]
        lead = "we lead" if ours > theirs else ("they lead" if theirs > ours else "level")
        return Answer(f"The difference is {abs(ours - theirs)} points ({ours} to {theirs}, {lead}).",
                      abs(ours - theirs), q)
    if k == "estimate":
        v = announced(tl)
        if v is None:
            return Answer("No score estimate was announced.", None, q)
        return Answer(f"The robots announced an estimate of {v} points.", v, q)
    if k == "estimate_error":
        v = announced(tl)
        ours = score_at(tl, tl.team, tl.end_ns)[0]
        if v is None:
            return Answer("No score estimate was announced, so there is no estimate to be off.", None, q)
        return Answer(f"The estimate was {abs(ours - v)} points off ({v} announced, {ours} scored).", abs(ours - v), q)
    if k == "match_end":
        why = {"time_up": "time was up", "all_trees_done": "every tree had finished",
               "stopped": "it was stopped"}.get(tl.end_reason or "", "the log ends")
        return Answer(f"The match ended at {_s(tl.end_ns)} ({why}).", tl.end_ns / NS_PER_S, q)
    if k in ("plate_cake", "plate_cherry"):
        n = int(q.param or 0)
        content = plates(tl, at_ns).get(n)
        if k == "plate_cherry":
            if content is None:
                return Answer(f"No: there is no cake on plate {n}{_when(q)}.", False, q)
            return Answer(f"{'Yes' if content[1] else 'No'}: the cake on plate {n} has "
                          f"{'a' if content[1] else 'no'} cherry on top.", content[1], q)
        if content is None:
            return Answer(f"Nothing is on plate {n}{_when(q)}: no cake.", [], q)
        return Answer(f"Plate {n} has {_plate_words(*content)}.", content[0], q)
    if k == "plates_with_cake":
        found = sorted(n for n, (c, _) in plates(tl, at_ns).items() if c)
        if not found:
            return Answer(f"None of our plates has a cake{_when(q)}.", [], q)
        listed = found[0] if len(found) == 1 else ", ".join(map(str, found[:-1])) + f" and {found[-1]}"
        return Answer(f"Our cakes are on plate{'s' if len(found) > 1 else ''} {listed}.", found, q)
    if k == "home_at_end":
        robots = members(q.subject)
        states = {r: home_at(tl, r, at_ns) for r in robots}
        when = "at the end" if q.at_s is None else f"at {_s(at_ns)}"
        if len(robots) == 1:
            r = robots[0]
            yes = bool(states[r])
            return Answer(f"{'Yes' if yes else 'No'}: {name(r)} was {'in' if yes else 'not in'} the home zone {when}.",
                          yes, q)
        out = [r for r, s in states.items() if not s]
        if not out:
            return Answer(f"Yes: both robots were in the home zone {when}.", True, q)
        return Answer(f"No: {' and '.join(name(r) for r in out)} {'was' if len(out) == 1 else 'were'} not in the "
                      f"home zone {when}.", False, q)
    if k == "collided_with":
        hits = sorted({o for t, _, o in collisions(tl, q.subject) if t <= at_ns})
        if not hits:
            return Answer(f"No: {name(q.subject)} hit nothing{_when(q)}.", [], q)
        return Answer(f"Yes: {name(q.subject)} hit {', '.join(o.replace('_', ' ') for o in hits)}.", hits, q)
    if k in _MORE_VALUES:
        return _MORE_VALUES[k](tl, q, at_ns)
    raise QueryError(f"kind {k!r} has no value (values: {', '.join(VALUES)})")


def _basket_counter(tl: Timeline, q: Query, at_ns: int) -> Answer:
    # The referee's basket points are 5 for the basket, 1 a cherry and 5 for a counter that shows
    # the number in it: what is left after the first two says whether the counter was right.
    n = len([t for t in stream(tl, "cherries_in_basket", "team") if t <= at_ns])
    _, parts = score_at(tl, tl.team, at_ns)
    basket = int(parts.get("basket", 0))
    if n == 0:
        return Answer(f"No: our basket has no cherries{_when(q)}, so the counter earns nothing.", False, q)
    right = basket - BASKET_POINTS - n >= COUNTER_POINTS
    return Answer(f"{'Yes' if right else 'No'}: the basket holds {_n(n, 'cherry', 'cherries')} and the counter "
                  f"{'shows that number' if right else 'does not show it'} ({basket} basket points{_when(q)}).",
                  right, q)


def _closest_opponent(tl: Timeline, q: Query, at_ns: int) -> Answer:
    robot = q.subject if q.subject in OUR_ROBOTS else None
    robots = (robot,) if robot else OUR_ROBOTS
    best: tuple[float, int, str, str] | None = None
    for r in robots:
        for p in tl.poses.get(r, []):
            if p.t_ns > at_ns:
                break
            for o in OPPONENTS:
                op = pose_at(tl.poses.get(o, []), p.t_ns)
                if op is None:
                    continue
                d = ((p.x_m - op.x_m) ** 2 + (p.y_m - op.y_m) ** 2) ** 0.5
                if best is None or d < best[0]:
                    best = (d, p.t_ns, r, o)
    if best is None:
        return Answer("No opponent's position was recorded beside ours.", None, q)
    d, t, r, o = best
    return Answer(f"The closest {name(o)} came to {name(r)} was {d:.2f} m (centre to centre), at {_s(t)}.",
                  round(d, 2), q)


def _tasks_done(tl: Timeline, q: Query, at_ns: int) -> Answer:
    # A tree's tasks are its root's children: a task done is a child that ended SUCCESS.
    parts = []
    for r in members(q.subject) if q.subject not in OPPONENTS + ("opponents",) else ():
        root = tl.roots.get(r)
        if root is None:
            parts.append(f"{name(r)} had no tree")
            continue
        last: dict[str, str] = {}
        for tr in tl.transitions.get(r, []):
            if tr.t_ns > at_ns:
                break
            if tr.node_id.startswith(root + "/") and "/" not in tr.node_id[len(root) + 1:] and tr.status != "IDLE":
                last[tr.node_id] = tr.status
        done = sum(1 for v in last.values() if v == "SUCCESS")
        failed = sum(1 for v in last.values() if v == "FAILURE")
        parts.append(f"{name(r)} finished {done} of the {len(last)} tasks it started" + (f" ({failed} failed)" if failed else ""))
    if not parts:
        return Answer("The opponents' tasks are not recorded: they run no tree of ours.", None, q)
    return Answer("; ".join(parts) + f"{_when(q)}.", None, q)


def _failure_list(tl: Timeline, q: Query, at_ns: int) -> Answer:
    fails = [f for f in failures(tl, q.subject) if f[0] <= at_ns]
    if not fails:
        return Answer(f"No: nothing failed for {name(q.subject)}{_when(q)}.", [], q)
    items = [f"{name(r)}'s {a.replace('_', ' ')} at {_s(t)} ({_reason_words(why or 'no reason logged', tl)})"
             for t, r, a, why in fails[:5]]
    more = f", and {len(fails) - 5} more" if len(fails) > 5 else ""
    return Answer(f"Yes: {_n(len(fails), 'failed action')}: " + "; ".join(items) + more + ".", len(fails), q)


def _robot_points(tl: Timeline, q: Query, at_ns: int) -> Answer:
    total, _ = score_at(tl, tl.team, at_ns)
    return Answer(f"The referee counts points per team, not per robot: our team has {total} points{_when(q)}.",
                  total, q)


_MORE_VALUES: dict[str, Callable[[Timeline, Query, int], Answer]] = {
    "basket_counter": _basket_counter, "closest_opponent": _closest_opponent, "tasks_done": _tasks_done,
    "failures": _failure_list, "robot_points": _robot_points,
}


def _reason_words(reason: str, tl: Timeline | None = None) -> str:
    """A logged reason in the operator's words: field names team-relative ("plate_green_1" -> "their plate 1")."""
    if tl is not None:
        reason = re.sub(rf"\bplate_{tl.their_team}_(\d)", r"their plate \1", reason)
        reason = re.sub(rf"\bplate_{tl.team}_(\d)", r"plate \1", reason)
    return reason.replace("_", " ")


def _why(tl: Timeline, q: Query, at_ns: int) -> Answer:
    if q.kind == "end_zone":
        if tl.final is None:
            return Answer("The match log ends before the match did, so no end-zone points were counted yet.", None, q)
        got = tl.final.breakdown.get(tl.team, {}).get("end_zone", 0)
        out = [r for r in OUR_ROBOTS if not home_at(tl, r, tl.end_ns)]
        if got or not out:
            return Answer(f"We got the {got} end-zone points: both robots were home at the end.", None, q)
        causes = []
        for r in out:
            fails = [f for f in failures(tl, r) if f[2] in ("return_home", "go_to")]
            causes.append(f"{name(r)} was not in the home zone at the end"
                          + (f" (its {fails[-1][2].replace('_', ' ')} failed: {fails[-1][3]})" if fails else ""))
        return Answer("No end-zone points: " + "; ".join(causes) + ".", out, q)
    # "why did it stop at 40 s": the failure is logged up to a tick or so after the moment asked about
    slack = NS_PER_S if q.at_s is not None else 0
    fails = [f for f in failures(tl, q.subject) if f[0] <= at_ns + slack]
    if not fails:
        text = f"Nothing failed: {name(q.subject)} had no failed action{_when(q)}."
        if q.subject in OUR_ROBOTS and q.at_s is not None:  # "why did it stop at 40 s?": what it was doing
            text += " " + _doing(tl, Query("doing", "action", q.subject, q.at_s), at_ns).text
        return Answer(text, None, q)
    t, robot, action, reason = fails[-1]
    target = _target_of(tl, robot, action, t)
    on = f" on {target.replace('_', ' ')}" if target else ""
    return Answer(f"{name(robot)}'s {action.replace('_', ' ')}{on} failed at {_s(t)}: "
                  f"{_reason_words(reason or 'no reason was logged', tl)}.", reason, q)


_STATUS_WORDS = {"running": "still running", "success": "succeeded", "failure": "failed", "not_started": "not started",
                 "no_tree": "not started: it was given no tree"}


def _status(tl: Timeline, q: Query, at_ns: int) -> Answer:
    robots = members(q.subject) if q.subject in ("team",) else (q.subject,)
    parts = [f"{name(r)}'s tree {_STATUS_WORDS[tree_status(tl, r, at_ns)]}" for r in robots]
    when = "" if q.at_s is None else f" at {_s(at_ns)}"
    return Answer(_cap("; ".join(parts)) + when + ".", [tree_status(tl, r, at_ns) for r in robots], q)


_ACTION_WORDS = {
    "GoTo": "going to {t}", "GoToPoint": "going to a point", "TakeStack": "taking {t}", "TakeLayers": "taking {t} layers",
    "Restack": "restacking its layers", "PlaceCake": "placing a cake on {t}", "CollectCherries": "collecting cherries from {t}",
    "DropCherry": "putting a cherry on the cake on {t}", "FillBasket": "putting cherries in the basket",
    "StealCake": "stealing a cake from {t}", "ReturnHome": "going home", "FunnyAction": "doing the funny action",
    "AnnounceScore": "announcing the score estimate", "Wait": "waiting",
}


def _doing(tl: Timeline, q: Query, at_ns: int) -> Answer:
    robot = q.subject if q.subject in OUR_ROBOTS else OUR_ROBOTS[0]
    tr = running_action(tl, robot, at_ns)
    when = "at the end" if q.at_s is None else f"at {_s(at_ns)}"
    if tr is None:
        outside = _mechanism_running(tl, robot, at_ns)
        if outside is not None:  # making way for its teammate: an action no tree node runs
            return Answer(f"{name(robot)} was {outside.replace('_', ' ')} {when} (outside its tree).", outside, q)
        status = tree_status(tl, robot, at_ns)
        why = {"success": ": its tree had succeeded", "failure": ": its tree had failed",
               "no_tree": ": it was given no tree"}.get(status, "")
        return Answer(f"{name(robot)} was doing nothing (idle) {when}{why}.", None, q)
    target = _target_of(tl, robot, tr.node_type, at_ns)
    words = _ACTION_WORDS.get(tr.node_type, tr.node_type).format(t=(target or "its target").replace("_", " "))
    return Answer(f"{name(robot)} was {words} {when} (since {_s(tr.t_ns)}).", tr.node_type, q)


def _mechanism_running(tl: Timeline, robot: str, at_ns: int) -> str | None:
    running: dict[str, int] = {}
    for a in tl.actions:
        if a.t_ns > at_ns:
            break
        if a.robot == robot:
            if a.phase == "started":
                running[a.action] = a.t_ns
            else:
                running.pop(a.action, None)
    return max(running, key=lambda k: running[k]) if running else None


def _snake(node_type: str) -> str:
    return "".join("_" + c.lower() if c.isupper() else c for c in node_type).lstrip("_")


def _next(tl: Timeline, q: Query, at_ns: int) -> Answer:
    """The action leaf the robot's tree runs after the current one: the next in execution order that
    has not run and whose Sequence or Fallback is not over."""
    from .context import _key_value, parse_tree

    robot = q.subject if q.subject in OUR_ROBOTS else OUR_ROBOTS[0]
    trees = [t for t in tl.trees.get(robot, []) if t.t_ns <= at_ns]
    when = "at the end" if q.at_s is None else f"at {_s(at_ns)}"
    tree = parse_tree(trees[-1].xml) if trees else None
    if tree is None:
        return Answer(f"{name(robot)} had no tree {when}, so nothing comes next.", None, q)
    status: dict[str, str] = {}
    ran: set[str] = set()
    for tr in tl.transitions.get(robot, []):
        if tr.t_ns > at_ns:
            break
        if tr.t_ns >= trees[-1].t_ns and tr.status != "IDLE":
            status[tr.node_id] = tr.status
            ran.add(tr.node_id)
    if status.get(tl.roots.get(robot, "0")) in ("SUCCESS", "FAILURE"):
        return Answer(f"Nothing: {name(robot)}'s tree had finished {when}.", None, q)
    running = [n for n in tree.leaves if status.get(n) == "RUNNING"]
    start = tree.leaves.index(running[-1]) + 1 if running else 0
    for n in tree.leaves[start:]:
        ancestors = ["/".join(n.split("/")[:k]) for k in range(1, n.count("/") + 1)]
        if n in ran or any(status.get(a) in ("SUCCESS", "FAILURE") for a in ancestors):
            continue
        node = tree.nodes[n]
        target = _key_value(node)
        words = _ACTION_WORDS.get(node.type_name, node.type_name).format(t=(target or "its target").replace("_", " "))
        return Answer(f"Next, {name(robot)} is {words} (after what it runs {when}).", node.type_name, q)
    return Answer(f"Nothing: {name(robot)} has no action left to run in its tree {when}.", None, q)


def _target_of(tl: Timeline, robot: str, node_type: str, at_ns: int) -> str | None:
    # The latest outcome of this action to start by then carries what it acts on (a GoTo logs none).
    action, found = (_snake(node_type) if node_type[:1].isupper() else node_type), None
    for a in tl.actions:
        if a.t_ns > at_ns:
            break
        if a.robot == robot and a.phase == "started" and a.action == action:
            found = next((str(v) for v in a.params.values() if isinstance(v, str)), None)
    if found:
        found = found.replace(f"_{tl.team}_", "_").replace(f"_{tl.their_team}_", "_their_")
    return found


def _where(tl: Timeline, q: Query, at_ns: int) -> Answer:
    from .context import nearest_place

    robot = q.subject if q.subject in OUR_ROBOTS + OPPONENTS else OUR_ROBOTS[0]
    p = pose_at(tl.poses.get(robot, []), at_ns)
    when = "at the end" if q.at_s is None else f"at {_s(at_ns)}"
    if p is None:
        return Answer(f"No position of {name(robot)} was recorded by then.", None, q)
    place = nearest_place(p.x_m, p.y_m, tl.team)
    return Answer(f"{_cap(name(robot))} was near {place.replace('_', ' ')} (x {p.x_m:.2f} m, y {p.y_m:.2f} m) {when}.",
                  place, q)


def _compare(tl: Timeline, q: Query, at_ns: int) -> Answer:
    a, b = (OUR_ROBOTS if q.subject in ("team",) + OUR_ROBOTS else OPPONENTS)
    va = _count(tl, Query("count", q.kind, a, q.at_s, q.param), at_ns).value
    vb = _count(tl, Query("count", q.kind, b, q.at_s, q.param), at_ns).value
    noun = q.kind.replace("_", " ")
    if va == vb:
        return Answer(f"A tie: {name(a)} and {name(b)} both have {va} ({noun}{_when(q)}).", "tie", q)
    more = a if va > vb else b
    return Answer(f"{name(more)} has more ({noun}{_when(q)}): {name(a)} {va}, {name(b)} {vb}.", more, q)


def _winner(tl: Timeline, q: Query, at_ns: int) -> Answer:
    ours, theirs = score_at(tl, tl.team, at_ns)[0], score_at(tl, tl.their_team, at_ns)[0]
    done = tl.final is not None and at_ns >= tl.final.t_ns
    if ours == theirs:
        return Answer(f"A tie{'' if done else ' so far'}: {ours} to {theirs}.", "tie", q)
    if ours > theirs:
        return Answer(f"We {'won' if done else 'lead'}, {ours} to {theirs}, by {ours - theirs} points.", "ours", q)
    return Answer(f"They {'won' if done else 'lead'}: we lost {ours} to {theirs}, by {theirs - ours} points."
                  if done else f"They lead, {theirs} to {ours}, by {theirs - ours} points.", "theirs", q)


_EXECUTORS: dict[str, Callable[[Timeline, Query, int], Answer]] = {
    "count": _count, "first": _first_or_last, "last": _first_or_last, "yesno": _yesno, "value": _value,
    "list": _value, "why": _why, "status": _status, "doing": _doing, "next": _next, "where": _where, "compare": _compare,
    "winner": _winner,
}


def execute(q: Query, tl: Timeline) -> Answer:
    """The answer to a query, computed from the timeline; raises QueryError for a query without meaning."""
    if q.measure not in _EXECUTORS:
        raise QueryError(f"measure {q.measure!r} is none of {', '.join(MEASURES)}")
    members(q.subject)
    return _EXECUTORS[q.measure](tl, q, _at_ns(tl, q))
