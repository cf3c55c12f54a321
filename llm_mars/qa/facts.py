"""The facts of a QA context, and their XML text (what the model reads).

A context holds COMPUTED facts (counts, totals, statuses, times in seconds with
one decimal), one fact per line, so a small model reads rather than counts:

    <qa>
    match: t 100.1 ended team blue
    score: 33 layers 6 legendary 8 cherries 0 basket 19 home 0 funny 0 estimate 0 opponent 5
    team: sorted 2 unsorted 0 collected 9 basket 9 stolen 0 home no funny no estimate none
    cake: plate_1 layers brown yellow pink cherry no by black_samurai
    <robot name="black_samurai">
    status: success succeeded 6 failed 0
    pose: place plate_2
    holding: layers 3 brown 1 yellow 1 pink 1 cherries 0
    ...
    </robot>
    opponent: opponent_1 seen 500 place wp_4 t 100.0 collisions 0
    </qa>

``QAContext.to_xml`` writes it and ``QAContext.from_xml`` reads it back (the
reference answerer and the grader read facts from the text the model saw).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from html import escape as _html_escape

from ..bt.errors import BTError
from ..bt.xml import XmlElement, parse_xml

COLORS: tuple[str, ...] = ("brown", "yellow", "pink")
SCORE_KEYS: tuple[str, ...] = (
    "cake_layers", "legendary", "cake_cherries", "basket", "end_zone", "funny_action", "estimate",
)
RESULT_COUNTS: tuple[str, ...] = (
    "sorted_cakes", "unsorted_cakes", "cherries_collected", "cherries_in_basket", "cakes_stolen",
)
# Short attribute names: the tokenizer splits at "_", and every token counts for a small model.
RESULT_ATTRS: dict[str, str] = {
    "sorted_cakes": "sorted", "unsorted_cakes": "unsorted", "cherries_collected": "collected",
    "cherries_in_basket": "basket", "cakes_stolen": "stolen",
}
SCORE_ATTRS: dict[str, str] = {
    "cake_layers": "layers", "legendary": "legendary", "cake_cherries": "cherries", "basket": "basket",
    "end_zone": "home", "funny_action": "funny", "estimate": "estimate",
}


class ContextFormatError(ValueError):
    """A QA context text that is not in the format QAContext.to_xml writes; says which element."""


@dataclass(frozen=True)
class ActionRef:
    """An action leaf of a tree: its node type and what it acts on."""

    action: str
    target: str | None = None
    since_s: float | None = None  # when it started RUNNING (the "now" action only)


@dataclass(frozen=True)
class Failure:
    action: str
    target: str | None
    t_s: float
    reason: str


@dataclass(frozen=True)
class RobotFacts:
    name: str
    tree: str | None = None  # compact tree; written in a context about this robot only
    tree_status: str = "not_started"  # not_started | running | success | failure | no_tree
    succeeded: int = 0  # action leaves that ended in SUCCESS (transitions)
    failed: int = 0  # ... in FAILURE
    x_m: float | None = None  # estimated pose (localization), not truth
    y_m: float | None = None
    place: str | None = None  # nearest named place (team-relative name)
    layers: dict[str, int] = field(default_factory=lambda: {c: 0 for c in COLORS})
    cherries: int = 0
    now: ActionRef | None = None
    next: ActionRef | None = None
    failures: tuple[Failure, ...] = ()  # the latest few, oldest first
    sorted_cakes: int = 0
    unsorted_cakes: int = 0
    cherries_collected: int = 0
    cherries_in_basket: int = 0
    cakes_stolen: int = 0
    at_base: bool = False
    funny_action: bool = False
    estimate: int | None = None
    collisions: int = 0
    last_collision: str | None = None
    last_collision_s: float | None = None

    @property
    def layer_count(self) -> int:
        return sum(self.layers.values())

    def count(self, key: str) -> int:
        return int(getattr(self, key))


@dataclass(frozen=True)
class OpponentFacts:
    name: str
    seen: int = 0  # camera frames it was detected in
    place: str | None = None  # nearest named place where it was last seen
    t_s: float | None = None  # last seen
    collisions: int = 0  # contacts with our robots


@dataclass(frozen=True)
class TeamFacts:
    """The two robots together (written in a team context, robot=None)."""

    sorted_cakes: int = 0
    unsorted_cakes: int = 0
    cherries_collected: int = 0
    cherries_in_basket: int = 0  # cherries in our basket
    cakes_stolen: int = 0
    at_base: bool = False  # both robots
    funny_action: bool = False
    estimate: int | None = None

    def count(self, key: str) -> int:
        return int(getattr(self, key))


@dataclass(frozen=True)
class PlateCake:
    """A cake standing on one of our plates (team-relative name, "plate_1")."""

    plate: str
    layers: tuple[str, ...]  # colours, bottom first
    cherry: bool = False
    by: str | None = None  # the robot that put its top layer down


@dataclass(frozen=True)
class QAContext:
    t_s: float
    team: str
    ended: bool
    score: int
    opponent_score: int
    breakdown: dict[str, int]
    robots: tuple[RobotFacts, ...]
    opponents: tuple[OpponentFacts, ...]
    focus: str | None  # the robot asked about, None: the team
    team_facts: TeamFacts | None = None  # team contexts only
    plates: tuple[PlateCake, ...] = ()  # cakes on our plates, by plate then in the order they were put down

    def robot(self, name: str) -> RobotFacts | None:
        return next((r for r in self.robots if r.name == name), None)

    def opponent(self, name: str) -> OpponentFacts | None:
        return next((o for o in self.opponents if o.name == name), None)

    # ------------------------------------------------------------ text
    def to_xml(self) -> str:
        lines = ["<qa>", f"match: t {_t(self.t_s)} {'ended' if self.ended else 'running'} team {self.team}"]
        parts = " ".join(f"{SCORE_ATTRS[k]} {self.breakdown.get(k, 0)}" for k in SCORE_KEYS)
        lines.append(f"score: {self.score} {parts} opponent {self.opponent_score}")
        if self.team_facts is not None:
            tf = self.team_facts
            lines.append(f"team: {_results(tf, tf.at_base, tf.funny_action, tf.estimate)}")
        for c in self.plates:
            layers = " ".join(c.layers)
            lines.append(f"cake: {c.plate} layers {layers} cherry {_yn(c.cherry)} by {_opt(c.by)}")
        for r in self.robots:
            lines += _robot_lines(r)
        for o in self.opponents:
            where = f" place {o.place} t {_t(o.t_s)}" if o.place is not None and o.t_s is not None else ""
            lines.append(f"opponent: {o.name} seen {o.seen}{where} collisions {o.collisions}")
        lines.append("</qa>")
        return "\n".join(lines)

    @classmethod
    def from_xml(cls, text: str) -> QAContext:
        try:
            root = parse_xml(text)
        except BTError as e:
            raise ContextFormatError(f"not a QA context: {e}") from None
        if root.tag != "qa":
            raise ContextFormatError(f"a QA context starts with <qa>, not <{root.tag}>")
        try:
            return _parse(root)
        except (KeyError, ValueError, IndexError) as e:
            raise ContextFormatError(f"bad QA context: {type(e).__name__}: {e}") from None


def _t(t_s: float | None) -> str:
    return "none" if t_s is None else f"{t_s:.1f}"


def _yn(v: bool) -> str:
    return "yes" if v else "no"


def _opt(v: object) -> str:
    return "none" if v is None else str(v)


def _one_line(text: str) -> str:
    # html.escape without quotes is xml.sax.saxutils.escape, minus its import of urllib (a fresh `ask` pays it)
    return _html_escape(" ".join(text.split()), quote=False)


def _results(r: RobotFacts | TeamFacts, at_base: bool, funny: bool, estimate: int | None) -> str:
    counts = " ".join(f"{RESULT_ATTRS[k]} {r.count(k)}" for k in RESULT_COUNTS)
    return f"{counts} home {_yn(at_base)} funny {_yn(funny)} estimate {_opt(estimate)}"


def _action_text(a: ActionRef | None) -> str:
    if a is None:
        return "none"
    out = a.action + (f" {_one_line(a.target)}" if a.target is not None else "")
    return out + (f" since {_t(a.since_s)}" if a.since_s is not None else "")


def _robot_lines(r: RobotFacts) -> list[str]:
    lines = [f'<robot name="{r.name}">']
    if r.tree is not None:
        lines.append(f"tree: {_one_line(r.tree)}")
    lines.append(f"status: {r.tree_status} succeeded {r.succeeded} failed {r.failed}")
    if r.x_m is not None and r.y_m is not None:
        lines.append(f"pose: x {r.x_m:.2f} y {r.y_m:.2f} place {r.place}")
    else:  # team contexts write the place only
        lines.append(f"pose: place {r.place or 'unknown'}")
    colors = " ".join(f"{c} {r.layers.get(c, 0)}" for c in COLORS)
    lines.append(f"holding: layers {r.layer_count} {colors} cherries {r.cherries}")
    lines.append(f"now: {_action_text(r.now)}")
    lines.append(f"next: {_action_text(r.next)}")
    for f in r.failures:
        target = f" {_one_line(f.target)}" if f.target is not None else ""
        lines.append(f"failure: {f.action}{target} t {_t(f.t_s)} reason {_one_line(f.reason)}")
    lines.append(f"result: {_results(r, r.at_base, r.funny_action, r.estimate)}")
    last = (f" last {r.last_collision} t {_t(r.last_collision_s)}"
            if r.last_collision is not None and r.last_collision_s is not None else "")
    lines.append(f"collisions: {r.collisions}{last}")
    lines.append("</robot>")
    return lines


# ---------------------------------------------------------------- parse back

def _f(v: str | None) -> float | None:
    return None if v in (None, "none") else float(v)  # type: ignore[arg-type]


def _i(v: str | None) -> int | None:
    return None if v in (None, "none") else int(v)  # type: ignore[arg-type]


def _lines(text: str) -> list[tuple[str, list[str]]]:
    """"key: a b c" lines -> (key, words)."""
    out = []
    for line in text.splitlines():
        line = line.strip()
        if not line:
            continue
        key, sep, rest = line.partition(":")
        if not sep:
            raise ValueError(f"a fact line needs 'key: values', got {line!r}")
        out.append((key.strip(), rest.split()))
    return out


def _pairs(words: list[str]) -> dict[str, str]:
    return {words[i]: words[i + 1] for i in range(0, len(words) - 1, 2)}


def _action(words: list[str]) -> ActionRef | None:
    if words == ["none"]:
        return None
    since = _f(words[words.index("since") + 1]) if "since" in words else None
    rest = words[1: words.index("since")] if "since" in words else words[1:]
    return ActionRef(words[0], " ".join(rest) if rest else None, since)


def _result_kw(p: dict[str, str]) -> dict[str, object]:
    kw: dict[str, object] = {k: int(p[RESULT_ATTRS[k]]) for k in RESULT_COUNTS}
    kw.update(at_base=p["home"] == "yes", funny_action=p["funny"] == "yes", estimate=_i(p["estimate"]))
    return kw


def _parse_robot(el: XmlElement) -> RobotFacts:
    kw: dict[str, object] = {"name": el.attrs["name"]}
    failures: list[Failure] = []
    for key, w in _lines(el.text):
        if key == "tree":
            kw["tree"] = " ".join(w)
        elif key == "status":
            p = _pairs(w[1:])
            kw.update(tree_status=w[0], succeeded=int(p["succeeded"]), failed=int(p["failed"]))
        elif key == "pose":
            p = _pairs(w)
            kw.update(x_m=_f(p.get("x")), y_m=_f(p.get("y")), place=None if p["place"] == "unknown" else p["place"])
        elif key == "holding":
            p = _pairs(w)
            kw.update(layers={k: int(p[k]) for k in COLORS}, cherries=int(p["cherries"]))
        elif key == "now":
            kw["now"] = _action(w)
        elif key == "next":
            kw["next"] = _action(w)
        elif key == "failure":
            i = w.index("t")
            reason = w[w.index("reason") + 1:]
            failures.append(Failure(w[0], " ".join(w[1:i]) or None, float(w[i + 1]), " ".join(reason)))
        elif key == "result":
            kw.update(_result_kw(_pairs(w)))
        elif key == "collisions":
            p = _pairs(w[1:])
            kw.update(collisions=int(w[0]), last_collision=p.get("last"), last_collision_s=_f(p.get("t")))
        else:
            raise ValueError(f"unknown fact {key!r} in <robot>")
    kw["failures"] = tuple(failures)
    return RobotFacts(**kw)  # type: ignore[arg-type]


def _parse(root: XmlElement) -> QAContext:
    t_s, ended, team_name = 0.0, False, "blue"
    score, opp, breakdown = 0, 0, {k: 0 for k in SCORE_KEYS}
    opponents: list[OpponentFacts] = []
    team: TeamFacts | None = None
    plates: list[PlateCake] = []
    for key, w in _lines(root.text):
        if key == "match":
            t_s, ended, team_name = float(w[1]), w[2] == "ended", w[4]
        elif key == "score":
            p = _pairs(w[1:])
            score, opp = int(w[0]), int(p["opponent"])
            breakdown = {k: int(p[SCORE_ATTRS[k]]) for k in SCORE_KEYS}
        elif key == "team":
            team = TeamFacts(**_result_kw(_pairs(w)))  # type: ignore[arg-type]
        elif key == "cake":
            i, j = w.index("cherry"), w.index("by")
            by = None if w[j + 1] == "none" else w[j + 1]
            plates.append(PlateCake(w[0], tuple(w[2:i]), w[i + 1] == "yes", by))
        elif key == "opponent":
            p = _pairs(w[1:])
            opponents.append(OpponentFacts(w[0], int(p["seen"]), p.get("place"), _f(p.get("t")),
                                           int(p["collisions"])))
        else:
            raise ValueError(f"unknown fact {key!r} in <qa>")
    robots: list[RobotFacts] = []
    for c in root.children:
        if c.tag != "robot":
            raise ValueError(f"unknown element <{c.tag}> in <qa>")
        robots.append(_parse_robot(c))
    focus = robots[0].name if len(robots) == 1 and team is None else None
    return QAContext(t_s, team_name, ended, score, opp, breakdown, tuple(robots), tuple(opponents), focus,
                     team, tuple(plates))
