"""Places an operator names by what is near them, resolved on the field map.

"the pink stack by the basket", "the yellow one closest to plate 3", "their plate
that's closest to our home", "the dispenser at the north end", "the support on
the green side": the model knows stacks, plates and supports by their names. Each
such phrase becomes the named place nearest to the landmark it mentions, from
``field.json`` and the team (our home and plates are team-relative), in the words
the model was trained on ("the pink stack 3", "their plate 4", "the north
support"). A phrase whose landmark is not on the map is left as it is.
"""
from __future__ import annotations

import math
import re
from typing import Callable

from ..field import Field, Team, load_field
from ..text.words import ORDINAL_VALUE, ORDINALS
from .edits import recorded, sentence_start
from .robot_words import NAME_OR_INITIALS, ROBOTS

_COLOR = r"(?P<color>brown|yellow|pink)"
_NEAR = r"(?:(?:right|just|directly)\s+(?:by|near|next to|beside)|by|near|next to|closest to|nearest to|nearest|closest|beside|close to|at|up by|near to|in(?=\s+(?:the\s+)?(?:north|south|sw|nw|se|ne)\b))"
_LANDMARK = (r"(?:the\s+|our\s+|my\s+)?(?P<landmark>home|basket|center|plate\s+\d|plate_\d|start|"
             r"(?:north|south|blue|green)\s+support|support_(?:north|south|blue|green)|"
             r"(?:north|south)[- ]?(?:west|east)(?:\s+corner)?|sw\s+corner|nw\s+corner|se\s+corner|ne\s+corner)")
# The table's corners by compass: x runs west to east, y south to north (field.json's frame).
_CORNERS = {"sw": (0.0, 0.0), "nw": (0.0, 3.0), "se": (2.0, 0.0), "ne": (2.0, 3.0)}
_STACK_NEAR = re.compile(
    rf"\b(?:the\s+)?(?:{_COLOR}\s+)?(?P<noun>stacks?|ones?|layers?|pile)?\s*(?:that'?s\s+|that is\s+|which is\s+)?"
    rf"{_NEAR}\s+{_LANDMARK}\b", re.I)
_OPP_PLATE_NEAR = re.compile(
    rf"\b(?:their|the opponents?'?s?|the enemy'?s?|the other team'?s)\s+plate\s+(?:that'?s\s+|that is\s+|which is\s+)?"
    rf"(?:in the corner\s+)?{_NEAR}\s+{_LANDMARK}\b", re.I)
# "the rack on the west wall", "the holder on our side of the table", "the rack at the centre of the south
# edge": the side by colour, compass (the field's x runs west to east, blue on the west) or team.
_SUPPORT_SIDE = re.compile(
    r"\b(?:the\s+)?(?:cherry\s+)?(?:support|dispenser|rack|holder|tube|one)\s+(?:(?:in|at|on)\s+the\s+(?:center|centre|middle)\s+of|"
    r"on|at|by|along|of)\s+(?:the\s+)?"
    r"(?P<side>blue|green|our|their|west|east)\s+(?:side|edge|wall)(?:\s+of\s+the\s+(?:table|field|board))?\b|"
    r"\b(?:the\s+)?(?:cherry\s+)?(?:support|dispenser|rack|holder|tube|one)\s+(?:(?:in|at|on)\s+the\s+(?:center|centre|middle)\s+of|"
    r"at|on|by|along)\s+the\s+"
    r"(?P<end>north|south|top|bottom|upper|lower)\s+(?:end|edge|side|wall)\b", re.I)
# "the little cherry holder up top", "the dispenser down at the bottom": a support by the end of the table.
_SUPPORT_UP = re.compile(r"\b(?:the\s+)?(?:(?:little|small|tiny)\s+)?(?:cherry\s+)?(?:support|dispenser|rack|holder)\s+"
                         r"(?:all\s+the\s+way\s+)?(?:(?P<top>up\s+(?:top|north|at\s+the\s+top)|at\s+the\s+top)|"
                         r"(?P<bottom>down\s+(?:bottom|south|low|at\s+the\s+bottom)|at\s+the\s+bottom))\b"
                         r"(?!\s+(?:end|edge|wall|side))", re.I)
# "the dispenser of the west", "the distributor of the north": a support by its side of the table.
_SUPPORT_OF = re.compile(r"\b(?:the\s+)?(?:cherry\s+)?(?:support|dispenser|rack|holder)\s+(?:of|on|at|in)\s+the\s+"
                         r"(?P<dir>west|east|north|south)(?!\s*(?:-|\s)\s*(?:west|east|side|edge|wall|end))\b", re.I)
# "the dispenser at the far end", "the one on the end wall by home", "the rack in the center of the far end
# wall", "the support at the basket end of the table", "the dispenser on the opposite long wall": home and
# the basket are at the north end for both teams, so the far end is the south one; the long walls are the
# teams' sides.
_SUPPORT_END = re.compile(
    r"\b(?:the\s+)?(?:cherry\s+)?(?:support|dispenser|rack|holder|tube|one)\s+(?:(?:(?:in|at)\s+the\s+(?:center|centre|middle)\s+of|on|"
    r"at|by|along|against)\s+)?(?:the\s+)?(?:(?P<which>far|home|basket|our\s+home|our\s+basket|opposite)\s+)?"
    r"(?P<long>long\s+)?(?P<short>short\s+)?(?P<noun>end|wall|edge|side)(?:\s+wall)?(?:\s+of\s+the\s+(?:table|field|board))?"
    r"(?:\s*,?\s*(?:(?:by|near|at|next\s+to|closest\s+to|nearest)\s+(?:the\s+|our\s+)?(?P<by>home|basket)(?:\s+end)?|"
    r"(?:the\s+end\s+)?away\s+from\s+(?:the\s+|our\s+)?(?P<away>home|basket)))?\b", re.I)
# "our plate at the far end on our half", "their plate in the far corner on our side", "our plate along the
# opposite long edge, the one nearer home", "their plate in the other corner at our home end": a plate by the
# edge of the table it is on (our long edge, the opposite one) and the end (home's, the far one).
_PLATE_BY_EDGE = re.compile(
    r"\b(?P<owner>our|their|the\s+opponents?'?s?|the\s+other\s+team'?s|the\s+enemy'?s?)\s+plate\s+"
    r"(?:that\s+(?:is|sits)\s+|which\s+is\s+)?(?P<desc>(?:in|at|on|along|by)\s+the\s+[^,.;!?]*?)"
    r"(?P<tail>\s*,\s*the\s+one\s+(?:near(?:er|est)?|closer|closest)\s+(?:to\s+)?(?:the\s+|our\s+)?(?:home|basket)"
    r"(?:\s+end)?)?(?=\s*(?:[,.;!?]|$|\b(?:and|then|n|put|bring|take|please|pls)\b))", re.I)
# "their plate between our plate 3 and our home", "the one between plate 3 and home" (a plate named just
# before says whose): the plate of that owner nearest the middle of the two places, lying between them.
_PLATE_BETWEEN = re.compile(
    r"\b(?:(?P<owner>our|their|the\s+opponents?'?s?|the\s+other\s+team'?s|the\s+enemy'?s?)\s+plate|the\s+one)\s+"
    r"(?:that'?s\s+|that\s+is\s+|which\s+is\s+|right\s+|just\s+)*between\s+(?:the\s+|our\s+)?"
    r"(?P<a>home|basket|plate\s+\d)\s+and\s+(?:the\s+|our\s+)?(?P<b>home|basket|plate\s+\d)\b", re.I)
# "the plate in the middle of the left half of the table", "the plate in the middle of the table on the right-hand
# side": our plate on that long side nearest the table's middle (the table as the field map is drawn).
_PLATE_MID_SIDE = re.compile(
    r"\b(?:the|our)\s+plate\s+(?:in|at)\s+the\s+(?:center|centre|middle)\s+(?:of\s+the\s+|on\s+the\s+)?"
    r"(?:(?:table|field)\s+on\s+the\s+)?(?P<side>left|right|west|east)(?:-hand|\s+hand)?\s+(?:half|side|edge)"
    r"(?:\s+of\s+the\s+(?:table|field))?\b", re.I)
# "on the plate down at the bottom edge, the second one": the plate's number said after what is said of it.
_PLATE_THEN_ORDINAL = re.compile(r"\b(?P<owner>the|our|their)\s+plate\b(?P<desc>[^,.;!?\d]{0,40}?),\s*the\s+"
                                 rf"(?P<ord>{'|'.join(ORDINALS.values())})\s+one\b(?=\s*(?:[,.;!?]|$))", re.I)
# "their corner plate on our side": a plate in a corner of the table, said before the noun.
_CORNER_PLATE = re.compile(r"\b(?P<owner>our|their|there)\s+corner\s+plate\b(?=\s+(?:on|at|in|by)\s)", re.I)
_SIDES = {"blue": "blue", "green": "green", "west": "blue", "east": "green"}
_DIRECTION_SUPPORT = {"west": "blue", "east": "green", "north": "north", "south": "south"}
# "the right-hand rack", "the top dispenser", "the lower one", "the rack on the left": the support on that side of
# the table as the field map is drawn (north up, our west side left for blue).
_SIDE_OF_TABLE = {"top": "north", "upper": "north", "north": "north", "northern": "north", "bottom": "south",
                  "lower": "south", "south": "south", "southern": "south", "left": "west", "west": "west",
                  "western": "west", "right": "east", "east": "east", "eastern": "east"}
_SIDE = r"(?:top|upper|northern|north|bottom|lower|southern|south|left|western|west|right|eastern|east)"
_ONE_BY_SIDE = re.compile(rf"\bthe\s+(?P<dir>{_SIDE})(?:-hand|\s+hand)?\s+one\b", re.I)  # "grab 3 cherries from the bottom one"
_SUPPORT_BY_SIDE = re.compile(
    rf"\b(?:the\s+)?(?P<dir>{_SIDE})(?:-hand|\s+hand)?(?:\s+side)?\s+(?:cherry\s+)?(?:support|dispenser|rack|holder|tube)\b|"
    rf"\b(?:the\s+)?(?:cherry\s+)?(?:support|dispenser|rack|holder|tube)\s+(?:on|at|to)\s+the\s+(?P<dir2>top|bottom|left|right|"
    r"upper|lower)(?:-hand)?(?!\s+(?:end|edge|side|wall)\s+(?:by|near))(?:\s+(?:side|end|edge))?\b", re.I)
_SUPPORT_NEAR = re.compile(
    rf"\b(?:the\s+)?(?:cherry\s+)?(?:support|dispenser|rack)\s+(?:at the end\s+(?:of the (?:table|field)\s+)?)?"
    rf"{_NEAR}\s+{_LANDMARK}\b", re.I)
# (not in a list of layers: "brown brown yellow" is a recipe)
_TWICE = re.compile(r"(?<!brown )(?<!yellow )(?<!pink )\b(brown|yellow|pink)\s+\1\b"
                    r"(?!\s*,?\s*(?:and\s+|then\s+)?(?:brown|yellow|pink)\b)", re.I)
_ENDS = {"north": "north", "top": "north", "upper": "north", "south": "south", "bottom": "south", "lower": "south"}
# The table's quarters and corners by compass, as an operator facing the table from the south says them too:
# top and bottom for north and south, left and right for west and east (field.json's frame).
_COMPASS = (r"(?P<compass>(?:north|south)[- ]?(?:west|east)|n[we]|s[we]|"
            r"(?:top|upper|bottom|lower)[- ]?(?:left|right)|(?:left|right)[- ]?(?:top|bottom))")
_COMPASS_WORDS = {"north": "n", "top": "n", "upper": "n", "south": "s", "bottom": "s", "lower": "s",
                  "west": "w", "left": "w", "east": "e", "right": "e"}
# "the south-west quarter", "the nw quarter of the table": the waypoint in that quarter.
_QUARTER = re.compile(rf"\b(?:the\s+)?{_COMPASS}\s+(?:quarter|quadrant)(?:\s+of\s+the\s+(?:table|field|board|map))?\b|"
                      rf"\b(?:the\s+)?(?:quarter|quadrant)\s+(?:of\s+the\s+)?{_COMPASS.replace('compass', 'compass2')}"
                      r"(?:\s+of\s+the\s+(?:table|field|board|map))?\b", re.I)
# "the south west yellow stack", "the pink stack down in the south west corner", "the yellow one thats on the
# bottom right", "then the pink south west", "the brown stack near the middle, the north-west one": a stack
# of that colour by the corner of the table it is nearest to.
_STACK_COMPASS = re.compile(
    rf"\b(?:the\s+)?{_COMPASS}\s+{_COLOR}\s+(?:stack|one|layers|pile)s?\b|"
    rf"\b(?:the\s+)?{_COLOR.replace('color', 'color2')}\s+(?:(?:stack|one|layers|pile)s?\s+)?"
    rf"(?:(?:near|by|in|at)\s+the\s+(?:center|middle)\s*,\s*the\s+|(?:that'?s\s+|that\s+is\s+|which\s+is\s+)?"
    rf"(?:(?:up|down|over|out)\s+)?(?:(?:in|on|at)\s+the\s+)?)"
    rf"{_COMPASS.replace('compass', 'compass2')}(?:\s+(?:corner|quarter|side|one|stack))?(?:-?ish)?\b"
    rf"(?!\s+(?:quarter|corner\s+plate|plate))", re.I)
# "the pink stack up north by the east edge", "the yellow stack on the west edge toward the south", "the brown
# stack just north-west of the centre", "the pink stack on the west edge just south of your starting plate": a
# stack of that colour by what is said of where it is (edges, ends, sides of the centre or of a plate), when
# that leaves one; read up to the end of the clause.
_STACK_DESC = re.compile(
    rf"\b(?:the\s+)?{_COLOR}\s+(?:stack|one|pile)s?\s+(?P<desc>(?:(?:that'?s|which\s+is|is|sitting|standing)\s+)?"
    r"(?=(?:(?:just|right|directly|slightly|up|down|over|out|a\s+bit)\s+)*(?:on|in|at|by|along|near|toward|towards|"
    r"north|south|east|west|below|under|beneath|above)\b)[^,.;!?]*?)(?=\s*(?:[,.;!?]|$|\b(?:then|and|n|before|after|once|while)\b))",
    re.I)
NEXT_TO_M = 0.6  # a stack said to be beside a place (a plate, home) is this near it
_EDGE_X = re.compile(r"\b(west|east)(?:ern)?\s+(?:long\s+)?(?:edge|side|wall)\b", re.I)
_END_Y = re.compile(r"\b(north|south)(?:ern)?\s+(?:short\s+)?(?:edge|end|wall)\b|"
                    r"\b(?:toward|towards|near|nearer|closer\s+to|in|at|up|down|to)\s+(?:the\s+)?(north|south)\b"
                    r"(?!\s*-?\s*(?:west|east|of)\b)", re.I)
_OF_CENTRE = re.compile(r"\b(?P<ns>north|south)?[- ]?(?P<ew>west|east)?\s+of\s+(?:the\s+)?(?:center|centre|middle)\b", re.I)
_OF_LANDMARK = re.compile(r"\b(?:(?P<dir>north|south|east|west)\s+of|(?P<under>below|under|beneath|underneath)|(?P<above>above))\s+"
                          r"(?P<what>(?:our\s+|the\s+)?(?:plate\s+\d|home(?:\s+plate)?|basket)|"
                          r"(?:your|ur|his|its|her)\s+start(?:ing)?\s+plate)\b", re.I)
# "the yellow stack up north on our side": a stack at that end of the table, on that team's side.
_STACK_END_SIDE = re.compile(
    rf"\b(?:the\s+)?{_COLOR}\s+(?:stack|one|layers|pile)s?\s+(?:up|down|over|out)?\s*(?:at\s+the\s+)?"
    rf"(?P<end>north|south)(?:\s+end)?\s+on\s+(?P<side>our|their)\s+side\b", re.I)
# "the southern brown stack on our half", "the brown stack on the north side of our half", "the centre stack on
# our half of the south side" (its colour said before it), "the brown one south side" (our side, unless said):
# a stack at that end of the table, on that team's half.
_END = r"(?:north|south)(?:ern)?(?![- ]?(?:east|west|[ew]\b))"  # (north-east is a corner: _STACK_COMPASS)
_STACK_HALF = re.compile(
    rf"\b(?:the\s+|(?P<side0>our|their)\s+)?(?:(?P<end1>{_END})\s+)?(?:{_COLOR}\s+)?(?:(?:center|centre|middle)\s+)?"
    rf"(?P<noun>stack|one|pile|layers)s?\b(?:\s+(?:(?:up|down|over|out)\s+)?(?:"
    rf"(?:on|in|at)\s+the\s+(?P<end2>{_END})(?:\s+(?:side|half|end|part))?(?:\s+(?:of|on)\s+(?P<side2>our|their)"
    rf"\s+(?:half|side))?|"
    rf"(?:on|in|at|from)\s+(?P<side>our|their)\s+(?:half|side)(?:\s+(?:of|on|at)\s+the\s+(?P<end3>{_END})"
    rf"(?:\s+(?:side|half|end))?)?|"
    rf"(?P<end4>{_END})\s+side)\b)?", re.I)
# "the north-east waypoint", "the waypoint in the south-west": the waypoint of that quarter.
_WAYPOINT_COMPASS = re.compile(rf"\b(?:the\s+)?{_COMPASS}\s+(?:waypoint|wp)\b(?!\s*\d)|"
                               rf"\b(?:the\s+)?(?:waypoint|wp)\s+(?:in|at)\s+the\s+{_COMPASS.replace('compass', 'compass2')}"
                               r"(?:\s+(?:quarter|corner))?\b", re.I)
# "the south east corner plate", "our plate in the nw corner": the plate in that corner of the table.
_CORNER_PLATE_COMPASS = re.compile(
    rf"\b(?:the\s+|our\s+|their\s+)?{_COMPASS}\s+(?:corner\s+)?plate\b(?!\s*\d)|"
    rf"\b(?:the|our|their)\s+plate\s+in\s+the\s+{_COMPASS.replace('compass', 'compass2')}\s+corner\b|"
    # ("build on plate 4.. um actually the sw corner one": a plate said again in a correction)
    rf"(?:(?<=actually )|(?<=actually, )|(?<=i mean )|(?<=no, )|(?<=no ))(?:the\s+)?"
    rf"{_COMPASS.replace('compass', 'compass3')}\s+corner\s+one\b", re.I)
# "pick up the pink layers in the south-east corner and make a cake on the corner plate right next to them": the
# plate of ours in the corner said before it.
_CORNER_PLATE_BY_THEM = re.compile(r"\bthe\s+corner\s+plate\s+(?:right\s+|just\s+)?(?:next\s+to|by|beside|near)\s+"
                                   r"(?:them|it|those)\b|\bthe\s+corner\s+plate\s+there\b", re.I)
_CORNER_SAID = re.compile(rf"\b{_COMPASS}\s+corner\b", re.I)
# "the corner plate south east", "the corner plate in the nw": the same, the corner said after the noun.
_CORNER_PLATE_THEN_COMPASS = re.compile(
    rf"\b(?:the|our|their)\s+corner\s+plate\s+(?:(?:in|at|on)\s+the\s+)?{_COMPASS}(?:\s+(?:corner|one))?\b", re.I)
# "our south corner plate", "the north corner plate": our plate in a corner at that end.
_END_CORNER_PLATE = re.compile(r"\b(?:the|our)\s+(?P<end>south|north|bottom|top|far|home)(?:ern)?\s+corner\s+plate\b", re.I)
# "the east edge plate", "the plate at the east edge": the plate along that edge of the table (see
# _plate_on_edge), ours unless it is what a steal takes from.
_EDGE_PLATE = re.compile(r"\b(?:the|our)\s+(?P<edge>east|west|north|south)(?:ern)?\s+(?:edge|side|wall)\s+plate\b|"
                         r"\bthe\s+plate\s+(?:at|on|along|by)\s+(?:the|our)\s+(?P<edge2>east|west|north|south)(?:ern)?\s+(?:edge|wall)\b",
                         re.I)
# "the one in their south-west corner", "steal their cake from the north east corner", "a legendary cake in the
# south-east corner", "steal from their NE corner": the plate in that corner (theirs where theirs is said, or
# stolen from).
_CAKE_IN_CORNER = re.compile(
    rf"\b(?P<what>(?:their\s+|the\s+|a\s+|an?\s+legendary\s+|one\s+)?(?:legendary\s+)?(?:cake|one)|"
    r"steal|steals|nick|nicks|snatch|snatches|pinch|pinches)\s+(?P<prep>from|off|in|on|at)\s+"
    rf"(?:the\s+|(?P<their>their)\s+){_COMPASS}\s+corner\b(?!\s+plate)", re.I)
_STEALING = re.compile(r"\b(?:steal\w*|nick\w*|snatch\w*|pinch\w*)\b[^.;!?]*$", re.I)
# "go to the se corner", "drive into the north-west corner": to the plate in that corner, ours or theirs.
_DRIVE_TO_CORNER = re.compile(
    rf"\b(?P<verb>go|goes|drive|drives|head|heads|move|moves|park|parks|travel|navigate)\s+(?:over\s+|down\s+|up\s+)?"
    rf"(?:to|into)\s+the\s+(?:far\s+)?{_COMPASS}\s+corner\b(?!\s+plate)", re.I)
# "the corner plate at the bottom", "our corner plate at the far end": our plate in a corner at that end.
_CORNER_PLATE_END = re.compile(r"\b(?:the|our)\s+corner\s+plate\s+(?:(?:at|on|by|in)\s+the\s+|(?:down|up|over)\s+(?:at\s+the\s+|in\s+the\s+)?)"
                               r"(?P<end>bottom|top|south|north|far|home|basket)(?:\s+(?:end|side|edge))?\b", re.I)
# "the brown ones from the middle stack on the bottom left", "yellow layers from the sw corner pile": the colour
# said just before.
_STACK_COMPASS_AFTER = re.compile(
    rf"\b(?:the\s+)?{_COMPASS.replace('compass', 'compass2')}(?:\s+corner)?\s+(?:stack|pile)\b|"
    rf"\b(?:the\s+)?(?:(?:center|middle)\s+)?stack\s+(?:that'?s\s+)?(?:(?:up|down|over)\s+)?(?:on|in|at)\s+the\s+"
    rf"{_COMPASS}(?:\s+(?:corner|quarter|side|one))?\b", re.I)
# "go to waypoint 4, then pick up the yellow layers from the yellow stack up there": by the place said last.
_STACK_THERE = re.compile(rf"\b(?:the\s+)?(?:{_COLOR}\s+)?(?:stack|one|pile)\s+(?:(?:up|down|over|out)\s+)?there\b", re.I)
_PLACE_SAID = re.compile(r"\b(?:waypoint\s+\d|(?:our\s+)?plate\s+\d|(?:the\s+)?(?:north|south|blue|green)\s+support|"
                         r"(?:brown|yellow|pink)\s+stack\s+\d|"
                         r"support_(?:north|south|blue|green)|center)\b", re.I)
# "our plate by the blue dispenser", "the plate next to the south support": our plate nearest the landmark.
_OWN_PLATE_NEAR = re.compile(
    rf"\b(?:our|the)\s+plate\s+(?:that'?s\s+|that is\s+|which is\s+)?{_NEAR}\s+{_LANDMARK}\b", re.I)


def name_waypoints(text: str, team: Team = "blue", field: Field | None = None) -> tuple[str, list[tuple[str, str]]]:
    """Waypoints named by their quarter of the table, before the numbers are read ("the south-east waypoint
    for eight seconds" is waypoint 2, not waypoint 4): the waypoint nearest that corner (absolute names)."""
    field = field or load_field()
    changes: list[tuple[str, str]] = []
    return _WAYPOINT_COMPASS.sub(recorded(lambda m: _waypoint_by_corner(field, m), changes), text), changes


def _waypoint_by_corner(field: Field, m: re.Match[str]) -> str:
    """The waypoint in the quarter of the corner a match names ("the south-east ..." is waypoint 2)."""
    wps = {n: xy for n, xy in field.waypoints.items() if n.startswith("wp_")}
    return f"waypoint {_nearest(wps, _corner(m.group('compass') or m.group('compass2'))).rsplit('_', 1)[1]}"


def _corner(compass: str) -> tuple[float, float]:
    """The corner's (x, y) of "south-west", "nw", "bottom right" (the key "sw" of _CORNERS)."""
    words = re.findall(r"north|south|west|east|top|upper|bottom|lower|left|right|[nswe]", compass.lower())
    keys = [_COMPASS_WORDS.get(w, w) for w in words]
    ns = next(k for k in keys if k in "ns")
    we = next(k for k in keys if k in "we")
    return _CORNERS[ns + we]


def _landmark_xy(field: Field, landmark: str, team: Team) -> tuple[float, float] | None:
    corner = re.fullmatch(r"(north|south|n|s)[- ]?(west|east|w|e)?(?:\s+corner)?", landmark.lower())
    if corner is not None and corner.group(2):
        return _CORNERS[corner.group(1)[0] + corner.group(2)[0]]
    name = re.sub(r"\s+", "_", landmark.lower())
    if name == "start":
        name = "home"
    if re.fullmatch(r"(north|south|blue|green)_support", name):
        name = "support_" + name.split("_")[0]
    name = re.sub(r"^waypoint_(\d)$", r"wp_\1", name)
    name = re.sub(r"^(brown|yellow|pink)_stack_(\d)$", r"stack_\1_\2", name)
    try:
        return field.position(name, team)
    except (KeyError, ValueError):
        return None


def _nearest(candidates: dict[str, tuple[float, float]], xy: tuple[float, float]) -> str:
    return min(sorted(candidates), key=lambda n: math.dist(candidates[n], xy))


def _plate_said(names: list[str], off: Callable[[str], float], theirs: bool,
                within_m: float = math.inf) -> str | None:
    """The plate of ``names`` nearest what was said by ``off`` (metres), as a command names it ("their plate
    4"); None when it is farther than ``within_m`` or another plate fits nearly as well (within 0.2 m)."""
    ranked = sorted(names, key=off)
    if off(ranked[0]) > within_m or len(ranked) > 1 and off(ranked[1]) - off(ranked[0]) < 0.2:
        return None
    k = ranked[0].rsplit("_", 1)[1]
    return f"their plate {k}" if theirs else f"our plate {k}"


def _plate_on_edge(names: list[str], edge: str, team: Team, field: Field, theirs: bool) -> str | None:
    """"our plate on the east edge": the one plate of ``names`` along that edge of the table that is not in a
    corner (a corner plate is called by its corner), or the one plate there at all; None when two fit."""
    size = float(field.raw["plate_size_m"])
    gap = {"west": lambda x, y: x, "east": lambda x, y: field.width_m - x, "south": lambda x, y: y,
           "north": lambda x, y: field.length_m - y}[edge]
    along = [n for n in names if gap(*field.position(n, team)) < size]

    def in_corner(name: str) -> bool:
        x, y = field.position(name, team)
        return min(x, field.width_m - x) < size and min(y, field.length_m - y) < size

    inner = [n for n in along if not in_corner(n)] or along
    if len(inner) != 1:
        return None
    return f"{'their' if theirs else 'our'} plate {inner[0].rsplit('_', 1)[1]}"


def resolve_places(text: str, team: Team = "blue", field: Field | None = None) -> tuple[str, list[tuple[str, str]]]:
    """The command with landmark-relative places named; each change as (before, after)."""
    field = field or load_field()
    changes: list[tuple[str, str]] = []

    def stack(m: re.Match[str]) -> str | None:
        color = m.group("color")
        if color is None and m.group("noun") is None:
            return None  # "by home" alone names no stack
        if color is None:
            # "the layers from the stack next to our home": the colour said just before, in the clause.
            before = re.findall(r"\b(brown|yellow|pink)\b", m.string[max(0, m.start() - 40):m.start()], re.I)
            if not before and m.group("noun").lower().startswith("one"):
                return None
            color = before[-1] if before else None
        xy = _landmark_xy(field, m.group("landmark"), team)
        if xy is None:
            return None
        stacks = {n: tuple(s["xy"]) for n, s in field.stacks.items() if color is None or s["color"] == color.lower()}
        _, c, n = _nearest(stacks, xy).split("_")
        return f"the {c} stack {n}"

    def opp_plate(m: re.Match[str]) -> str | None:
        xy = _landmark_xy(field, m.group("landmark"), team)
        if xy is None:
            return None
        plates = {f"opponent_plate_{k}": field.position(f"opponent_plate_{k}", team) for k in range(1, 6)}
        return f"their plate {_nearest(plates, xy).rsplit('_', 1)[1]}"

    def support(m: re.Match[str]) -> str | None:
        side = (m.group("side") or "").lower()
        said = m.string[sentence_start(m.string, m.start()):m.start()]
        if re.match(r"(?:the\s+)?one\b", m.group(0), re.I) and _STEALING.search(said) and not re.search(r"\bcherr", said, re.I):
            # "steal the cakes from their edge plates: the one on the east edge to our plate 3": a plate of theirs
            edge = side or m.group("end").lower()
            if edge not in ("west", "east", "north", "south"):
                return None
            plate = _plate_on_edge([f"opponent_plate_{k}" for k in range(1, 6)], edge, team, field, True)
            return None if plate is None else f"the cake on {plate}"
        if side in ("our", "their"):
            named = team if side == "our" else ("green" if team == "blue" else "blue")
        else:
            named = _SIDES[side] if side else _ENDS[m.group("end").lower()]
        return f"the {named} support"

    def support_near(m: re.Match[str]) -> str | None:
        xy = _landmark_xy(field, m.group("landmark"), team)
        if xy is None:
            return None
        supports = {n: field.position(n, team) for n in field.supports}
        return f"the {_nearest(supports, xy)[len('support_'):]} support"

    def support_end(m: re.Match[str]) -> str | None:
        if re.search(r"\b(?:brown|yellow|pink|stack|layers?|plate)\s*$", m.string[:m.start()], re.I) or (
                re.match(r"(?:the\s+)?one\b", m.group(0), re.I)
                and not re.search(r"cherr|support|dispenser|rack|holder", m.string[max(0, m.start() - 80):m.start()], re.I)):
            return None  # "the yellow one at the far end" is a stack, "the one on the opposite side" a plate
        which = (m.group("which") or "").lower().split()[-1:]
        if m.group("long") or which == ["opposite"]:
            if which != ["opposite"] or not m.group("long") and not re.search(r"wall|edge|side", m.group(0), re.I):
                return None
            return f"the {'green' if team == 'blue' else 'blue'} support"
        if m.group("noun").lower() not in ("end", "wall") and not m.group("short"):
            return None  # "the far side", "the home side of the middle": no end of the table (a short one is)
        if m.group("by") or which in (["home"], ["basket"]):
            return "the north support"
        if m.group("away") or which == ["far"]:
            return "the south support"
        return None

    def plate_mid_side(m: re.Match[str]) -> str:
        west = m.group("side").lower() in ("left", "west")
        plates = [(abs(xy[1] - field.length_m / 2), k) for k in range(1, len(field.plates) // 2 + 1)
                  if ((xy := field.position(f"plate_{k}", team))[0] < field.width_m / 2) == west]
        return f"our plate {min(plates)[1]}"

    def plate_by_edge(m: re.Match[str]) -> str | None:
        desc = (m.group("desc") + (m.group("tail") or "")).lower()
        ours_x = 0.0 if team == "blue" else field.width_m
        theirs_x = field.width_m - ours_x
        x = y = None
        if re.search(r"\b(?:opposite|far|other|their)\s+(?:long\s+)?(?:edge|side|wall)\b|\btheir\s+(?:side|half)\b", desc):
            x = theirs_x
        elif re.search(r"\bour\s+(?:long\s+)?(?:edge|side|half|wall)\b|\bon\s+our\s+side\b", desc):
            x = ours_x
        if re.search(r"\bfar\s+(?:end|corner)\b|\baway\s+from\s+(?:our\s+)?home\b", desc):
            y = 0.0
        if re.search(r"\b(?:home|basket)\s+end\b|\b(?:near(?:er|est)?|closer|closest|by)\s+(?:to\s+)?(?:the\s+|our\s+)?"
                     r"(?:home|basket)\b", desc):
            y = field.length_m
        if re.search(r"\bother\s+corner\b", desc) and y == field.length_m:
            x = theirs_x  # our home is in the corner of our side at the home end
        if re.search(r"\bdiagonally\s+opposite\s+(?:our\s+|the\s+)?(?:home|basket)\b", desc):
            x, y = theirs_x, 0.0
        theirs = not m.group("owner").lower().startswith("our")
        names = [f"{'opponent_' if theirs else ''}plate_{k}" for k in range(1, 6)]
        compass = re.search(r"\b(east|west|north|south)(?:ern)?\s+(?:long\s+|short\s+)?(?:edge|side|wall|end)\b", desc)
        if x is None and y is None and compass is not None and not re.search(r"\bcorner\b", desc):
            return _plate_on_edge(names, compass.group(1), team, field, theirs)
        if x is None and y is None:
            return None
        if y is None and re.search(r"\bcorner\b", desc):  # a corner of the table: a plate at either end
            names = [n for n in names if min(field.position(n, team)[1], field.length_m - field.position(n, team)[1])
                     < float(field.raw["plate_size_m"])]

        def off(name: str) -> float:
            px, py = field.position(name, team)
            return (abs(px - x) if x is not None else 0.0) + (abs(py - y) if y is not None else 0.0)

        return _plate_said(names, off, theirs)  # one long edge holds two of each team's: then None

    def plate_between(m: re.Match[str]) -> str | None:
        owner = m.group("owner")
        if owner is None:  # "the one between ...": whose plate was said just before
            said = re.findall(r"\b(our|their|there|opponents?'?s?|enemy'?s?)\s+(?:\w+\s+){0,2}?plate\b",
                              m.string[max(0, m.start() - 120):m.start()], re.I)
            if not said:
                return None
            owner = said[-1]
        theirs = not owner.lower().startswith("our")
        a, b = (_landmark_xy(field, m.group(g), team) for g in ("a", "b"))
        if a is None or b is None:
            return None
        names = [f"{'opponent_' if theirs else ''}plate_{k}" for k in range(1, 6)]

        def off(name: str) -> float:  # from the segment a-b; inf when not between them
            px, py = field.position(name, team)
            dx, dy = b[0] - a[0], b[1] - a[1]
            s = ((px - a[0]) * dx + (py - a[1]) * dy) / ((dx * dx + dy * dy) or 1.0)
            return math.dist((px, py), (a[0] + s * dx, a[1] + s * dy)) if 0.0 < s < 1.0 else math.inf
        return _plate_said(names, off, theirs, within_m=0.3)

    def stack_by_corner(color: str, xy: tuple[float, float]) -> str:
        stacks = {n: tuple(s["xy"]) for n, s in field.stacks.items() if s["color"] == color.lower()}
        return f"the {color.lower()} stack {_nearest(stacks, xy).rsplit('_', 1)[1]}"

    def stack_compass(m: re.Match[str]) -> str:
        color = m.group("color") or m.group("color2")
        return stack_by_corner(color, _corner(m.group("compass") or m.group("compass2")))

    def stack_end_side(m: re.Match[str]) -> str:
        ours_west = team == "blue"
        west = ours_west if m.group("side").lower() == "our" else not ours_west
        return stack_by_corner(m.group("color"), _CORNERS[m.group("end")[0].lower() + ("w" if west else "e")])

    def stack_half(m: re.Match[str]) -> str | None:
        end = next((m.group(g) for g in ("end1", "end2", "end3", "end4") if m.group(g)), None)
        color = m.group("color")
        if color is None:  # "the brown layers from the centre stack ...": the colour said just before
            before = re.findall(r"\b(brown|yellow|pink)\b", m.string[max(0, m.start() - 40):m.start()], re.I)
            color = before[-1] if before else None
        if end is None or color is None or (m.group("noun").lower() == "layers" and not m.group("end1")):
            return None
        if not (m.group("side0") and m.group("end1")) and not any(m.group(g) for g in ("end2", "end3", "end4", "side")):
            return None  # "the brown stack", "the southern stack": no half said
        side = (m.group("side") or m.group("side2") or m.group("side0") or "our").lower()
        west = (team == "blue") == (side == "our")
        return stack_by_corner(color, _CORNERS[end[0].lower() + ("w" if west else "e")])

    def cake_in_corner(m: re.Match[str]) -> str:
        theirs = bool(m.group("their") or re.match(r"their\b", m.group("what"), re.I)
                      or _STEALING.search(m.string[sentence_start(m.string, m.start()):m.start()]))
        prep = "from" if m.group("prep").lower() in ("from", "off") else "on"
        return f"{m.group('what')} {prep} {'their' if theirs else 'our'} plate in the {m.group('compass')} corner"

    def one_by_side(m: re.Match[str]) -> str | None:
        clause = m.string[sentence_start(m.string, m.start(), ".;!?,"):m.start()]
        if not re.search(r"\bcherr|\bsupports?\b|support_", clause, re.I) or re.search(r"\b(?:stack|layers?|plate|cake)\b",
                                                                                     clause, re.I):
            return None  # "the left one" is a support only where the clause is about cherries
        return "the " + _DIRECTION_SUPPORT[_SIDE_OF_TABLE[m.group("dir").lower()]] + " support"

    def plate_in_corner(compass: str, theirs: bool = True) -> str | None:
        """The plate in a corner of the table ("our plate 2", "their plate 5"), of ours only unless ``theirs``."""
        xy = _corner(compass)
        plates = {n: field.position(n, team) for n in
                  [f"plate_{k}" for k in range(1, 6)] + ([f"opponent_plate_{k}" for k in range(1, 6)] if theirs else [])}
        best = _nearest(plates, xy)
        if math.dist(plates[best], xy) > float(field.raw["plate_size_m"]):
            return None  # no plate in that corner
        k = best.rsplit("_", 1)[1]
        return f"their plate {k}" if best.startswith("opponent_") else f"our plate {k}"

    def corner_plate(m: re.Match[str]) -> str | None:
        groups = m.groupdict()
        if groups.get("compass3"):
            nouns = re.findall(r"\b(plate|stack|support)s?\b", m.string[:m.start()], re.I)
            return plate_in_corner(groups["compass3"]) if nouns and nouns[-1].lower() == "plate" else None
        return plate_in_corner(groups.get("compass") or groups.get("compass2"))

    def corner_plate_by_them(m: re.Match[str]) -> str | None:
        said = list(_CORNER_SAID.finditer(m.string, sentence_start(m.string, m.start()), m.start()))
        return plate_in_corner(said[-1].group("compass"), theirs=False) if said else None

    def edge_plate(m: re.Match[str]) -> str | None:
        theirs = bool(re.search(r"\b(?:from|off)\s+$", m.string[:m.start()], re.I)) and \
            bool(_STEALING.search(m.string[sentence_start(m.string, m.start()):m.start()]))
        names = [f"{'opponent_' if theirs else ''}plate_{k}" for k in range(1, 6)]
        return _plate_on_edge(names, (m.group("edge") or m.group("edge2")).lower(), team, field, theirs)

    def corner_plate_end(m: re.Match[str]) -> str | None:
        end = m.group("end").lower()
        y = 0.0 if end in ("bottom", "south", "far") else field.length_m
        corners = [(0.0, y), (field.width_m, y)]
        plates = {f"plate_{k}": field.position(f"plate_{k}", team) for k in range(1, 6)}
        inside = [n for n in sorted(plates) if min(math.dist(plates[n], c) for c in corners) <= 0.5]
        return f"our plate {inside[0].rsplit('_', 1)[1]}" if len(inside) == 1 else None

    def stack_compass_after(m: re.Match[str]) -> str | None:
        before = re.findall(r"\b(brown|yellow|pink)\b", m.string[max(0, m.start() - 40):m.start()], re.I)
        if not before:
            return None
        return stack_by_corner(before[-1], _corner(m.group("compass") or m.group("compass2")))

    def stack_there(m: re.Match[str]) -> str | None:
        said = list(_PLACE_SAID.finditer(m.string, 0, m.start()))
        color = m.group("color")
        if color is None:  # "the pink layers from the stack up there": the colour said just before
            before = re.findall(r"\b(brown|yellow|pink)\b", m.string[max(0, m.start() - 30):m.start()], re.I)
            color = before[-1] if before else None
        if not said or color is None:
            return None
        xy = _landmark_xy(field, re.sub(r"^(?:our|the)\s+", "", said[-1].group(0), flags=re.I), team)
        return None if xy is None else stack_by_corner(color, xy)

    def own_plate_near(m: re.Match[str]) -> str | None:
        landmark = m.group("landmark")
        xy = _landmark_xy(field, landmark, team)
        if xy is None:
            return None
        named = re.fullmatch(r"plate[\s_](\d)", landmark.lower())
        plates = {f"plate_{k}": field.position(f"plate_{k}", team) for k in range(1, 6)
                  if named is None or str(k) != named.group(1)}  # "the plate next to plate 3" is another one
        return f"our plate {_nearest(plates, xy).rsplit('_', 1)[1]}"

    def stack_desc(m: re.Match[str]) -> str | None:
        desc = m.group("desc")
        keep: list[Callable[[tuple[float, float]], bool]] = []
        landmark: tuple[float, float] | None = None
        mid_x, mid_y = field.width_m / 2, field.length_m / 2
        for e in _EDGE_X.finditer(desc):
            keep.append(lambda xy, west=e.group(1).lower() == "west": (xy[0] < mid_x) == west)
        for e in _END_Y.finditer(desc):
            keep.append(lambda xy, north=(e.group(1) or e.group(2)).lower() == "north": (xy[1] > mid_y) == north)
        for e in _OF_CENTRE.finditer(desc):
            if e.group("ns"):
                keep.append(lambda xy, north=e.group("ns").lower() == "north": (xy[1] > mid_y) == north)
            if e.group("ew"):
                keep.append(lambda xy, west=e.group("ew").lower() == "west": (xy[0] < mid_x) == west)
        for e in _OF_LANDMARK.finditer(desc):
            what = re.sub(r"^(?:our|the)\s+", "", e.group("what").lower())
            what = "home" if what.startswith("home") else what  # ("below our home plate")
            if "start" in what:  # the start plate of the robot the sentence names
                before = m.string[sentence_start(m.string, m.start()):m.start()]
                said = {r for r, pattern in zip(ROBOTS, NAME_OR_INITIALS) if re.search(rf"\b(?:{pattern})\b", before, re.I)}
                if len(said) != 1:
                    return None
                what = f"plate {field.start_plate(said.pop())}"
            at = _landmark_xy(field, what, team)
            if at is None:
                return None
            d = "south" if e.group("under") else "north" if e.group("above") else e.group("dir").lower()
            axis, above = (1, d == "north") if d in ("north", "south") else (0, d == "east")
            keep.append(lambda xy, a=axis, up=above, ref=at: (xy[a] > ref[a]) == up)
            landmark = at
        if not keep:
            return None
        left = [n for n, spec in sorted(field.stacks.items()) if spec["color"] == m.group("color").lower()
                and all(k(tuple(spec["xy"])) for k in keep)]
        if len(left) > 1 and landmark is not None:
            # "the pink stack just below our home": on that side of it, and the one next to it
            near = [n for n in left if math.dist(field.stacks[n]["xy"], landmark) <= NEXT_TO_M]
            left = near if len(near) == 1 else left
        return f"the {m.group('color').lower()} stack {left[0].rsplit('_', 1)[1]}" if len(left) == 1 else None

    # "the pink icing pile" after the aliases: one colour said twice
    text = _TWICE.sub(recorded(lambda m: m.group(1), changes), text)
    text = _PLATE_THEN_ORDINAL.sub(recorded(lambda m: f"{'their' if m.group('owner').lower() == 'their' else 'our'} "
                                                      f"plate {ORDINAL_VALUE[m.group('ord').lower()]}", changes), text)
    text = _PLATE_MID_SIDE.sub(recorded(plate_mid_side, changes), text)
    text = _CORNER_PLATE_BY_THEM.sub(recorded(corner_plate_by_them, changes), text)  # (before the corner is named)
    text = _STACK_DESC.sub(recorded(stack_desc, changes), text)
    text = _STACK_END_SIDE.sub(recorded(stack_end_side, changes), text)
    text = _STACK_HALF.sub(recorded(stack_half, changes), text)
    text = _DRIVE_TO_CORNER.sub(recorded(lambda m: (f"{m.group('verb')} to {plate}" if (plate := corner_plate(m))
                                                     else None), changes), text)
    text = _STACK_COMPASS.sub(recorded(stack_compass, changes), text)
    text = _STACK_COMPASS_AFTER.sub(recorded(stack_compass_after, changes), text)
    text = _QUARTER.sub(recorded(lambda m: _waypoint_by_corner(field, m), changes), text)
    text = _STACK_THERE.sub(recorded(stack_there, changes), text)
    text = _CORNER_PLATE_END.sub(recorded(corner_plate_end, changes), text)
    text = _END_CORNER_PLATE.sub(recorded(corner_plate_end, changes), text)
    text = _CORNER_PLATE_THEN_COMPASS.sub(recorded(corner_plate, changes), text)
    text = _EDGE_PLATE.sub(recorded(edge_plate, changes), text)
    text = _CAKE_IN_CORNER.sub(recorded(cake_in_corner, changes), text)
    text = _CORNER_PLATE_COMPASS.sub(recorded(corner_plate, changes), text)
    text = _OWN_PLATE_NEAR.sub(recorded(own_plate_near, changes), text)
    text = _CORNER_PLATE.sub(recorded(lambda m: f"{'our' if m.group('owner').lower() == 'our' else 'their'} plate "
                                               "in the corner", changes), text)
    text = _PLATE_BETWEEN.sub(recorded(plate_between, changes), text)
    text = _PLATE_BY_EDGE.sub(recorded(plate_by_edge, changes), text)
    text = _SUPPORT_UP.sub(recorded(lambda m: "the north support" if m.group("top") else "the south support", changes), text)
    text = _SUPPORT_OF.sub(recorded(lambda m: f"the {_DIRECTION_SUPPORT[m.group('dir').lower()]} support", changes), text)
    text = _SUPPORT_BY_SIDE.sub(recorded(lambda m: "the " + _DIRECTION_SUPPORT[_SIDE_OF_TABLE[
        (m.group("dir") or m.group("dir2")).lower()]] + " support", changes), text)
    text = _ONE_BY_SIDE.sub(recorded(one_by_side, changes), text)
    text = _SUPPORT_END.sub(recorded(support_end, changes), text)
    text = _SUPPORT_NEAR.sub(recorded(support_near, changes), text)
    text = _OPP_PLATE_NEAR.sub(recorded(opp_plate, changes), text)
    text = _SUPPORT_SIDE.sub(recorded(support, changes), text)
    text = _STACK_NEAR.sub(recorded(stack, changes), text)
    return text, changes
