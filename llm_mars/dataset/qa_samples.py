"""QA samples from match records: {"context", "question", "answer", "kind", "family", "split", ...}.

A match (Records: a real seeded demo match, or a synthetic one from
synthetic.qa_match) is sampled at (robot or team, time) points; each point's context
is the QA context builder's text (qa.context), a question comes from a
paraphrase family of its (kind, subject), the query is what the qa adapter
learns to write for it (qa.query_text, "count cherries held"), and the answer
is the query's truth over the context, its short canonical sentence
(qa.grader.truth), e.g. "Orange Shogun holds 10 cherries.".

Held-out split by paraphrase family: every (kind, subject) has three families
of wording, A and B for training and C only in "test", so the test set measures
answering questions phrased in ways the model never saw.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Iterable, Sequence

import numpy as np

from ..msgs.base import NS_PER_S, Event
from ..msgs.bt import NodeTransitioned, TreeGenerated
from ..msgs.foxglove import PoseEstimated
from ..msgs.perception import CameraDetections
from ..msgs.run import MatchEnded, RunStarted, ScoreChanged
from ..msgs.sensors import WheelOdometry
from ..msgs.world import ActionOutcome, CollisionDetected, ElementChanged
from ..names import OPPONENTS, OUR_ROBOTS
from ..qa.context import contexts_at
from ..qa.grader import truth
from ..qa.query_text import about_team, query_text
from ..qa.questions import PLATE_NUMBERS, Query, who_and_when
from ..synthetic.qa_match import synthetic_match
from ..record import Record, make_record
from .qa_paraphrase import paraphrase

if TYPE_CHECKING:
    from ..batch.backend import Backend

STAGE_ID = 702
# A, B: fixed templates (train); P: the paraphrase engine (qa_paraphrase.py, train); C: fixed templates
# held out; D, E and F: held out, each written blind by someone who never saw A, B, C or P
# (data/qa_family_<letter>.json), drawn only when asked for (the QA evaluation), never by the dataset.
# C and D were looked at while the engine was extended, and E's errors were published with an earlier
# report (development sets since); F was written afterwards and is never looked at: the final test.
SPLIT_OF_FAMILY = {"A": "train", "B": "train", "P": "train", "T": "train", "U": "train", "W": "train",
                   "C": "test", "D": "test", "E": "test", "F": "test"}
BLIND_FAMILIES = ("D", "E", "F")  # data/qa_family_<letter>.json, each written by someone who saw no other wording
# T and U: training wordings written the same way (independently, each by a writer who saw no other family),
# less any that equals a held-out template (C, D, E or F), so no held-out question is ever a training one.
# W: team questions with "we" or no subject ("How many cherries did we put in the basket?"), drawn for team
# points only; without them a question naming no robot read as one about the score.
TRAINING_FILE_FAMILIES = ("T", "U", "W")
# Question types added after D, E, F, T and U were written ("How many cakes have we placed?",
# "What is on plate 3?"); those families do not word them, so such a draw is asked with a family of the same
# split (C for a held-out one, P for a training one). W words both.
ADDED_TYPES: frozenset[str] = frozenset({"count.cakes_placed", "state.plate"})
FILE_FAMILIES = BLIND_FAMILIES + TRAINING_FILE_FAMILIES
FAMILY_WEIGHTS: dict[str, float] = {"A": 0.12, "B": 0.12, "P": 0.2, "T": 0.12, "U": 0.12, "W": 0.2,
                                    "C": 0.12}  # one in eight held out; W for team points only (~7 %)

Families = tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]

# {robot} is a robot's name (or "the team" in a team context), {when} a time phrase or nothing.
FAMILIES: dict[tuple[str, str], Families] = {
    ("count", "cherries_held"): (
        ("How many cherries does {robot} hold{when}?", "How many cherries is {robot} holding{when}?"),
        ("Number of cherries held by {robot}{when}?", "{robot}: number of cherries on board{when}?"),
        ("Count the cherries {robot} is carrying{when}.", "How many cherries are in {robot}'s tank{when}?")),
    ("count", "layers_held"): (
        ("How many layers does {robot} hold{when}?", "How many cake layers is {robot} carrying{when}?"),
        ("Number of layers in {robot}'s grippers{when}?", "{robot}: how many layers on board{when}?"),
        ("Count the layers {robot} has in its grippers{when}.", "Tell me how many layers {robot} is holding{when}.")),
    ("count", "color_layers"): (
        ("How many {color} layers does {robot} hold{when}?", "How many {color} layers is {robot} carrying{when}?"),
        ("Number of {color} layers held by {robot}{when}?", "{robot}: {color} layers on board{when}?"),
        ("Count the {color} layers in {robot}'s grippers{when}.", "Tell me how many {color} layers {robot} has{when}.")),
    ("count", "sorted_cakes"): (
        ("How many sorted cakes has {robot} placed{when}?", "How many legendary cakes did {robot} build{when}?"),
        ("Number of legendary recipe cakes placed by {robot}{when}?", "{robot}: how many sorted cakes{when}?"),
        ("Count the legendary cakes {robot} put on our plates{when}.", "Tell me how many sorted cakes {robot} made{when}.")),
    ("count", "unsorted_cakes"): (
        ("How many unsorted cakes has {robot} placed{when}?", "How many non-legendary cakes did {robot} build{when}?"),
        ("Number of unsorted cakes placed by {robot}{when}?", "{robot}: how many ordinary cakes{when}?"),
        ("Count the unsorted cakes {robot} put on our plates{when}.", "Tell me how many mixed cakes {robot} made{when}.")),
    ("count", "cherries_collected"): (
        ("How many cherries has {robot} collected{when}?", "How many cherries did {robot} pick up{when}?"),
        ("Number of cherries collected by {robot}{when}?", "{robot}: cherries gathered so far{when}?"),
        ("Count the cherries {robot} harvested{when}.", "Tell me how many cherries {robot} has collected{when}.")),
    ("count", "cherries_in_basket"): (
        ("How many cherries has {robot} put in the basket{when}?",
         "How many cherries did {robot} drop into the basket{when}?"),
        ("Number of cherries {robot} placed in the basket{when}?", "{robot}: cherries in the basket{when}?"),
        ("Count the cherries {robot} delivered to the basket{when}.",
         "Tell me how many cherries {robot} threw in the basket{when}.")),
    ("count", "cakes_stolen"): (
        ("How many cakes has {robot} stolen{when}?", "How many cakes did {robot} steal from the opponents{when}?"),
        ("Number of cakes stolen by {robot}{when}?", "{robot}: stolen cakes so far{when}?"),
        ("Count the cakes {robot} stole{when}.", "Tell me how many cakes {robot} has stolen{when}.")),
    ("count", "collisions"): (
        ("How many collisions has {robot} had{when}?", "How many times did {robot} collide{when}?"),
        ("Number of collisions for {robot}{when}?", "{robot}: collision count{when}?"),
        ("How often did {robot} bump into something{when}?", "Tell me how many crashes {robot} had{when}.")),
    ("count", "failures"): (
        ("How many actions of {robot} failed{when}?", "How many failures has {robot} had{when}?"),
        ("Number of failed actions for {robot}{when}?", "{robot}: failure count{when}?"),
        ("How often did an action of {robot} fail{when}?", "Tell me how many times {robot} failed{when}.")),
    ("count", "cakes_placed"): (
        ("How many cakes has {robot} placed{when}?", "How many cakes did {robot} put on our plates{when}?"),
        ("Number of cakes placed by {robot}{when}?", "{robot}: how many cakes on plates{when}?"),
        ("Count the cakes {robot} has put down{when}.", "Tell me how many cakes {robot} delivered{when}.")),
    ("state", "at_base"): (
        ("Is {robot} at base{when}?", "Is {robot} in the home zone{when}?"),
        ("Has {robot} reached the end zone{when}?", "{robot} back at base{when}?"),
        ("Tell me whether {robot} is home{when}.", "Is {robot} back home{when}?")),
    ("state", "funny_action"): (
        ("Did {robot} do the funny action{when}?", "Has {robot} performed the funny action{when}?"),
        ("{robot}: funny action done{when}?", "Was the disguise put on by {robot}{when}?"),
        ("Tell me whether {robot} did the funny action{when}.", "Has {robot} worn its disguise{when}?")),
    ("state", "tree_status"): (
        ("What is the status of {robot}'s tree{when}?", "Is {robot}'s tree still running{when}?"),
        ("{robot}: tree status{when}?", "Has {robot}'s plan finished{when}?"),
        ("Tell me the state of {robot}'s mission{when}.", "Did {robot}'s program succeed{when}?")),
    ("state", "estimate"): (
        ("What score did {robot} announce{when}?", "What estimate did {robot} announce{when}?"),
        ("{robot}: announced estimate{when}?", "Which score estimate did {robot} give{when}?"),
        ("Tell me the score {robot} predicted{when}.", "What did {robot} guess our score would be{when}?")),
    ("state", "plate"): (
        ("What is on {plate}{when}?", "What did {robot} put on {plate}{when}?"),
        ("{plate}: which cakes{when}?", "What cake is on {plate}{when}?"),
        ("Tell me what stands on {plate}{when}.", "What has {robot} placed on {plate}{when}?")),
    ("location", "robot"): (
        ("Where is {robot}{when}?", "Where was {robot}{when}?"),
        ("{robot}: position{when}?", "What is the location of {robot}{when}?"),
        ("Tell me where {robot} is{when}.", "Whereabouts of {robot}{when}?")),
    ("location", "opponent"): (
        ("Where is {opp}{when}?", "Where was {opp} last seen{when}?"),
        ("{opp}: position{when}?", "What is the location of {opp}{when}?"),
        ("Tell me where {opp} was seen{when}.", "Whereabouts of {opp}{when}?")),
    ("why_failed", "last_failure"): (
        ("Why did {robot} fail{when}?", "Why did {robot}'s action fail{when}?"),
        ("What went wrong with {robot}{when}?", "{robot}: reason for the last failure{when}?"),
        ("Why did {robot} stop{when}?", "What made {robot} fail{when}?")),
    ("doing", "now"): (
        ("What is {robot} doing{when}?", "What was {robot} doing{when}?"),
        ("{robot}: current action{when}?", "What action is {robot} busy with{when}?"),
        ("Tell me what {robot} is up to{when}.", "What did {robot} do{when}?")),
    ("next", "next_action"): (
        ("What will {robot} do next{when}?", "What is {robot}'s next action{when}?"),
        ("{robot}: next step{when}?", "What comes next for {robot}{when}?"),
        ("Tell me what {robot} does after the current action{when}.", "What is planned next for {robot}{when}?")),
    ("score", "total"): (
        ("What is the score{when}?", "What is our score{when}?"),
        ("Score{when}?", "How many points do we have{when}?"),
        ("Tell me the team's score{when}.", "How many points has the team scored{when}?")),
    ("score", "part"): (
        ("How many points come from {part}{when}?", "How many points did {part} give{when}?"),
        ("Points for {part}{when}?", "Score from {part}{when}?"),
        ("Tell me the points earned by {part}{when}.", "What does {part} add to the score{when}?")),
    ("score", "opponent"): (
        ("What is the opponents' score{when}?", "How many points do the opponents have{when}?"),
        ("Opponent score{when}?", "Score of the other team{when}?"),
        ("Tell me the enemy's score{when}.", "How many points have they scored{when}?")),
    ("compare", "any"): (
        ("Who {verb} more {noun}, {a} or {b}{when}?", "Which robot {verb} more {noun}{when}?"),
        ("Did {a} {inf} more {noun} than {b}{when}?", "{a} or {b}: who {verb} more {noun}{when}?"),
        ("Compare how many {noun} {a} and {b} {inf}{when}.", "Which one {verb} the most {noun}{when}?")),
}
COMPARE_WORDS: dict[str, tuple[str, str, str]] = {  # subject -> (past verb, infinitive, noun)
    "cherries_collected": ("collected", "collect", "cherries"), "sorted_cakes": ("placed", "place", "sorted cakes"),
    "cakes_placed": ("placed", "place", "cakes"), "collisions": ("had", "have", "collisions"),
    "cherries_held": ("holds", "hold", "cherries"), "layers_held": ("holds", "hold", "layers"),
}
SCORE_PART_WORDS: dict[str, str] = {
    "cake_layers": "cake layers", "legendary": "the legendary bonus", "cake_cherries": "cherries on cakes",
    "basket": "the basket", "end_zone": "the end zone", "funny_action": "the funny action",
}
ROBOT_SAYINGS: dict[str, tuple[str, ...]] = {
    "black_samurai": ("Black Samurai", "black samurai", "the samurai", "the Black Samurai", "black_samurai"),
    "orange_shogun": ("Orange Shogun", "orange shogun", "the shogun", "the Orange Shogun", "orange_shogun"),
    "opponent_1": ("opponent 1", "opponent_1", "the first opponent"),
    "opponent_2": ("opponent 2", "opponent_2", "the second opponent"),
}
TEAM_SAYINGS: tuple[str, ...] = ("the team", "our team")
PLATE_SAYINGS: tuple[str, ...] = ("plate {n}", "plate {n}", "plate #{n}", "our plate {n}", "plate_{n}")
TIME_FORMS: tuple[str, ...] = (" at {t} s", " at {t} seconds", " at t={t}", " after {t} s", " {t} seconds in")
TEAM_ONLY: frozenset[tuple[str, str]] = frozenset({("compare", "any")})
COLORS: tuple[str, ...] = ("brown", "yellow", "pink")

# The kinds of the events a QA context is folded from (a demo match keeps only these in memory).
QA_EVENT_TYPES: tuple[type[Event], ...] = (
    RunStarted, MatchEnded, ScoreChanged, ElementChanged, ActionOutcome, CollisionDetected, NodeTransitioned,
    TreeGenerated, PoseEstimated, WheelOdometry, CameraDetections,
)


_ACTIVITY = (NodeTransitioned, ActionOutcome, ElementChanged)


@dataclass(frozen=True)
class QAConfig:
    n_samples: int = 11000
    seed: int = 0
    synthetic_matches: int = 24  # synthetic matches sampled (seeds 0..n-1, offset by seed)
    points_per_match: int = 20  # sampled times per match
    p_time_phrase: float = 0.35  # questions that name the time they are about


class _Keep:
    """An EventSink that keeps only what QA contexts read (a demo match writes images and scans too)."""

    def __init__(self) -> None:
        self.records: list[Record] = []

    def write(self, event: Event, robot: str | None = None) -> None:
        if isinstance(event, QA_EVENT_TYPES):
            self.records.append(make_record(event, robot))


def demo_match_records(seed: int, opponents: str = "patrol") -> list[Record]:
    """A real seeded demo match (llm_mars.sim.demo), QA-relevant records only, in log-time order."""
    from ..sim.demo import run_demo_match

    sink = _Keep()
    run_demo_match(seed, opponents, sink)
    return sorted(sink.records, key=lambda r: r.log_time_ns)


def demo_match_task(seed_and_opponents: tuple[int, str]) -> list[Record]:
    """One demo match as a batch task (llm_mars.batch): (seed, opponents) -> its QA records."""
    seed, opponents = seed_and_opponents
    return demo_match_records(seed, opponents)


def _pick(rng: np.random.Generator, items: Sequence) -> object:
    return items[int(rng.integers(len(items)))]


def _family(rng: np.random.Generator) -> str:
    letters = tuple(FAMILY_WEIGHTS)
    return letters[int(rng.choice(len(letters), p=list(FAMILY_WEIGHTS.values())))]


@lru_cache(maxsize=None)
def blind_family(letter: str) -> dict[str, tuple[str, ...]]:
    """A family's wordings from its file, by "kind.subject" ("compare.<subject>" per compared count)."""
    if letter not in FILE_FAMILIES:
        raise ValueError(f"no family file for {letter!r}; there are {', '.join(FILE_FAMILIES)}")
    raw = json.loads(resources.files("llm_mars.data").joinpath(f"qa_family_{letter.lower()}.json").read_text())
    fam = {k: tuple(v) for k, v in raw.items() if not k.startswith("_")}
    if letter in TRAINING_FILE_FAMILIES:
        held_out = {_normal_template(t) for fams in FAMILIES.values() for t in fams[2]}
        held_out |= {_normal_template(t) for b in BLIND_FAMILIES for ts in blind_family(b).values() for t in ts}
        fam = {k: tuple(t for t in v if _normal_template(t) not in held_out) for k, v in fam.items()}
    return fam


def family_d() -> dict[str, tuple[str, ...]]:
    return blind_family("D")


def _normal_template(t: str) -> str:
    return t.lower().rstrip("?. ")


@lru_cache(maxsize=1)
def training_templates() -> frozenset[str]:
    """Every whole wording a training family can produce (A, B, and the engine's direct and terse forms),
    normalised: a held-out question with one of these templates is not a new wording."""
    from .qa_paraphrase import ROUNDS

    out = {_normal_template(t) for fams in FAMILIES.values() for fam in fams[:2] for t in fam}
    for kernels in ROUNDS:
        out |= {_normal_template(t) for direct, _, terse in kernels.values() for t in direct + terse}
    out |= {_normal_template(t) for letter in TRAINING_FILE_FAMILIES for ts in blind_family(letter).values() for t in ts}
    return frozenset(out)


def make_sample(rng: np.random.Generator, contexts: dict, times_ns: list[int], match_id: str,
                p_time: float, family: str | None = None) -> dict[str, object]:
    """One sample from a match's contexts: a point, a (kind, subject), a family (drawn, or the one
    given), a wording, the truth."""
    t_ns = int(_pick(rng, times_ns))  # type: ignore[arg-type]
    team_ctx = bool(rng.random() < 0.4)
    robot = None if team_ctx else str(_pick(rng, OUR_ROBOTS))
    keys = [k for k in FAMILIES if team_ctx or k not in TEAM_ONLY]
    kind = str(_pick(rng, sorted({k for k, _ in keys})))  # kinds evenly, then a subject of the kind
    subject = str(_pick(rng, [s for k, s in keys if k == kind]))
    letter = _family(rng) if family is None else family
    if letter == "W" and not (team_ctx and blind_family("W").get(f"{kind}.{subject}")):
        letter = "P"  # W words team questions only, and not every kind (comparisons name both robots)
    elif letter in FILE_FAMILIES and letter != "W" and f"{kind}.{subject}" in ADDED_TYPES:
        if family is not None:  # an evaluation of this family: one of its own types instead
            subject = str(_pick(rng, [s for k, s in keys if k == kind and f"{k}.{s}" not in ADDED_TYPES]))
        else:
            letter = "C" if SPLIT_OF_FAMILY[letter] == "test" else "P"
    template: str | None = None
    if letter in "ABC":
        template = str(_pick(rng, FAMILIES[(kind, subject)]["ABC".index(letter)]))
    ctx = contexts[(robot, t_ns)]
    at_s = None
    when = ""
    if rng.random() < p_time and t_ns > 0:
        at_s = float(round(t_ns / NS_PER_S))
        when = str(_pick(rng, TIME_FORMS)).format(t=int(at_s))
    elif rng.random() < 0.2:
        when = " now" if not ctx.ended else ""
    slots: dict[str, str] = {"when": when, "robot": str(_pick(rng, ROBOT_SAYINGS[robot])) if robot else
                             str(_pick(rng, TEAM_SAYINGS))}
    param = None
    q_subject = subject
    if subject == "color_layers":
        param = slots["color"] = str(_pick(rng, COLORS))
    elif subject == "part":
        param = str(_pick(rng, tuple(SCORE_PART_WORDS)))
        slots["part"] = SCORE_PART_WORDS[param]
    elif kind == "state" and subject == "plate":
        param = str(_pick(rng, PLATE_NUMBERS))
        slots["plate"] = str(_pick(rng, PLATE_SAYINGS)).format(n=param)
    elif subject == "opponent" and kind == "location":
        param = str(_pick(rng, OPPONENTS))
        slots["opp"] = str(_pick(rng, ROBOT_SAYINGS[param]))
    elif kind == "compare":
        q_subject = str(_pick(rng, tuple(COMPARE_WORDS)))
        slots["verb"], slots["inf"], slots["noun"] = COMPARE_WORDS[q_subject]
        a, b = OUR_ROBOTS if rng.random() < 0.5 else OUR_ROBOTS[::-1]
        slots["a"], slots["b"] = str(_pick(rng, ROBOT_SAYINGS[a])), str(_pick(rng, ROBOT_SAYINGS[b]))
    if letter == "P":
        question = paraphrase(rng, (kind, subject), slots, when.strip() or None)
    else:
        if letter in FILE_FAMILIES:
            template = str(_pick(rng, blind_family(letter)[f"{kind}.{q_subject if kind == 'compare' else subject}"]))
        question = str(template).format(**slots)
    question = question[:1].upper() + question[1:]
    query = Query(kind, q_subject, query_robot(kind, subject, robot, question), at_s, param)
    answer = truth(query, ctx).sentence
    return {"context": ctx.to_xml(), "question": question, "answer": answer, "query": query_text(kind, q_subject, param),
            "kind": kind,
            "subject": q_subject, "family": f"{kind}.{subject}.{letter}", "split": SPLIT_OF_FAMILY[letter],
            "robot": robot, "at_s": round(t_ns / NS_PER_S, 1), "when_named": at_s is not None, "match": match_id,
            "param": param, "new_wording": template is not None and _normal_template(template) not in training_templates()}


def query_robot(kind: str, subject: str, context_robot: str | None, question: str) -> str | None:
    """The robot a sample's query is about: the context's, but none for the team's and opponents' facts,
    and for a plate (a team fact) the robot the question names, if any ("What did the samurai put on
    plate 1?")."""
    if about_team(kind, subject):
        return None
    if (kind, subject) == ("state", "plate"):
        return who_and_when(question)[0]
    return context_robot


def sample_times(records: Sequence[Record], rng: np.random.Generator, cfg: QAConfig) -> list[int]:
    """Whole seconds of a match to ask about: most while the robots act (after that every context
    reads "finished"), some later, and the end."""
    end_ns = max((r.log_time_ns for r in records), default=0)
    active_ns = max((r.log_time_ns for r in records if isinstance(r.event, _ACTIVITY)), default=end_ns)
    active_ns = min(end_ns, active_ns + 5 * NS_PER_S)
    n_active = (cfg.points_per_match * 3) // 4
    times = sorted({int(t) for t in rng.integers(NS_PER_S, max(active_ns, NS_PER_S + 1), n_active)}
                   | {int(t) for t in rng.integers(NS_PER_S, max(end_ns, NS_PER_S + 1),
                                                   cfg.points_per_match - n_active)} | {end_ns})
    return sorted({t - t % NS_PER_S for t in times})  # whole seconds: "at 37 s" is the context's time


def samples_from_matches(matches: Sequence[tuple[str, list[Record]]], n_samples: int,
                         cfg: QAConfig = QAConfig()) -> list[dict[str, object]]:
    """n samples spread evenly over the matches; deterministic in cfg.seed."""
    if not matches:
        raise ValueError("samples_from_matches: no matches to sample")
    rng = np.random.default_rng([cfg.seed, STAGE_ID])
    prepared = []
    for match_id, records in matches:
        times = sample_times(records, rng, cfg)
        prepared.append((match_id, contexts_at(records, times), times))
    out = []
    for i in range(n_samples):
        match_id, contexts, times = prepared[i % len(prepared)]
        out.append(make_sample(rng, contexts, times, match_id, cfg.p_time_phrase))
    return out


def generate_qa_samples(cfg: QAConfig = QAConfig()) -> list[dict[str, object]]:
    """Samples from synthetic matches only (fast: no simulator run); the LM's training calls this."""
    matches = [(f"synthetic-{cfg.seed + k}", synthetic_match(cfg.seed + k)) for k in range(cfg.synthetic_matches)]
    return samples_from_matches(matches, cfg.n_samples, cfg)


def write_jsonl(samples: Iterable[dict[str, object]], out_path: str | os.PathLike[str]) -> int:
    path = Path(out_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    n = 0
    with open(path, "w") as f:
        for s in samples:
            f.write(json.dumps(s, sort_keys=True) + "\n")
            n += 1
    return n


def generate_qa_dataset(n_samples: int = 11000, seeds: Sequence[int] = (0, 1, 2, 3),
                        out_path: str | os.PathLike[str] = "data/qa.jsonl", synthetic_matches: int = 8,
                        opponents: Sequence[str] = ("patrol", "contest"), seed: int = 0,
                        backend: "Backend | None" = None) -> dict[str, object]:
    """QA samples from real seeded demo matches (one per seed) plus synthetic matches, written as JSONL.

    ``backend`` (llm_mars.batch) plays the demo matches as parallel tasks, one per seed; the
    samples are drawn afterwards from the matches in seed order, so the file is the same whichever
    backend played them. Returns the counts per split and kind, and what the data was made from."""
    from ..batch.backend import run_all

    demos = [(int(s), opponents[i % len(opponents)]) for i, s in enumerate(seeds)]
    played = run_all(backend, demo_match_task, demos, "demo matches")
    matches = [(f"demo-{s}-{opp}", records) for (s, opp), records in zip(demos, played)]
    matches += [(f"synthetic-{seed + k}", synthetic_match(seed + k)) for k in range(synthetic_matches)]
    samples = samples_from_matches(matches, n_samples, QAConfig(n_samples=n_samples, seed=seed))
    write_jsonl(samples, out_path)
    by_split: dict[str, int] = {}
    by_kind: dict[str, int] = {}
    for s in samples:
        by_split[str(s["split"])] = by_split.get(str(s["split"]), 0) + 1
        by_kind[str(s["kind"])] = by_kind.get(str(s["kind"]), 0) + 1
    return {"path": str(out_path), "n_samples": len(samples), "splits": by_split, "kinds": by_kind,
            "matches": [m for m, _ in matches], "seed": seed}
