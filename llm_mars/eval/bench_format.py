"""The benchmark file: one command per JSONL line, with the tasks it asks for.

A line reads ``{"id", "command", "team", "opponents", "seed", "order", "tasks",
"setup"}``; each task is ``{"type", "robot", ...params}`` and a parameter left
out means "any". The models are strict: an unknown task type, an unknown
parameter or a place outside the field's vocabulary is an error that names the
file, the line and the field. Place names are the team-relative names of
``llm_mars.field`` (``plate_2``, ``opponent_plate_1``, ``basket``, ``home``; stacks,
supports and waypoints by their absolute names).

Optional ``setup`` prepares the table before the match:
``{"opponent_cakes": {"opponent_plate_1": ["brown", "yellow", "pink"]}}`` puts a
cake of those layers (bottom to top) on each named opponent plate, so that
stealing tasks have something to steal.
"""
from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter, ValidationError, field_validator, model_validator

from ..field import COLORS, load_field
from .conventions import OPPONENT_MODES

Color = Literal["brown", "yellow", "pink"]
TaskRobot = Literal["black_samurai", "orange_shogun", "any"]


class BenchFormatError(ValueError):
    """A benchmark file that does not follow the format; says where."""

    def __init__(self, path: str, line: int, where: str, message: str) -> None:
        self.path, self.line, self.where = path, line, where
        super().__init__(f"{path}:{line}: {where}: {message}" if where else f"{path}:{line}: {message}")


def _own_plates() -> tuple[str, ...]:
    n = len(load_field().raw["plates"]) // 2
    return tuple(f"plate_{i}" for i in range(1, n + 1))


def _opponent_plates() -> tuple[str, ...]:
    return tuple(f"opponent_{p}" for p in _own_plates())


def _check_in(value: str | None, allowed: tuple[str, ...], what: str) -> str | None:
    if value is not None and value not in allowed:
        raise ValueError(f"unknown {what} {value!r}; expected one of: {', '.join(allowed)}")
    return value


class TaskBase(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")
    robot: TaskRobot = "any"
    # Indices (in the item's task list) of tasks that must be done before this one is, by either robot:
    # "put a cherry on it once Black Samurai's cake is there".
    after: tuple[int, ...] = ()
    # Done by this match time: "be home before 90 s".
    before_s: float | None = Field(default=None, gt=0.0, le=100.0)


class TakeLayers(TaskBase):
    """The robot took layers from a stack of that colour (or that very stack)."""

    type: Literal["take_layers"]
    color: Color | None = None
    stack: str | None = None

    @field_validator("stack")
    @classmethod
    def _stack(cls, v: str | None) -> str | None:
        return _check_in(v, tuple(load_field().stacks), "stack")

    @model_validator(mode="after")
    def _consistent(self) -> TakeLayers:
        if self.stack is not None and self.color is not None:
            if load_field().stacks[self.stack]["color"] != self.color:
                raise ValueError(f"stack {self.stack!r} is not {self.color}")
        return self


class BuildCake(TaskBase):
    """At the end a cake of that recipe and at least that many layers stands on the plate."""

    type: Literal["build_cake"]
    plate: str | None = None
    recipe: Literal["legendary", "any"] = "any"
    layers: int | None = Field(default=None, ge=1, le=9)
    # The cake's layers from the bottom, as the command gives them ("brown, then yellow, pink on top"):
    # the cake's lowest layers are these colours in this order.
    layer_colors: tuple[Color, ...] | None = Field(default=None, min_length=1, max_length=9)

    @field_validator("plate")
    @classmethod
    def _plate(cls, v: str | None) -> str | None:
        return _check_in(v, _own_plates(), "own plate")

    @model_validator(mode="after")
    def _consistent(self) -> BuildCake:
        if self.recipe == "legendary" and self.layers is not None and self.layers < 3:
            raise ValueError("a legendary cake has at least 3 layers")
        if self.recipe == "legendary" and self.layer_colors is not None and \
                tuple(self.layer_colors[:3]) != ("brown", "yellow", "pink")[:len(self.layer_colors)]:
            raise ValueError("a legendary cake is brown, yellow, pink from the bottom")
        return self


class CherryOnCake(TaskBase):
    """At the end a cake on the plate has a cherry on top."""

    type: Literal["cherry_on_cake"]
    plate: str | None = None

    @field_validator("plate")
    @classmethod
    def _plate(cls, v: str | None) -> str | None:
        return _check_in(v, _own_plates(), "own plate")


class CollectCherries(TaskBase):
    """The robot took at least ``count`` cherries (default 1) from the support."""

    type: Literal["collect_cherries"]
    support: str | None = None
    count: int | None = Field(default=None, ge=1, le=10)

    @field_validator("support")
    @classmethod
    def _support(cls, v: str | None) -> str | None:
        return _check_in(v, tuple(load_field().supports), "support")


class FillBasket(TaskBase):
    """At the end our basket holds at least ``count`` cherries (default 1), put there by the robot."""

    type: Literal["fill_basket"]
    count: int | None = Field(default=None, ge=1, le=40)


class StealCake(TaskBase):
    """A cake that stood on an opponent plate ended on one of our plates, moved by the robot."""

    type: Literal["steal_cake"]
    from_plate: str | None = None
    to_plate: str | None = None

    @field_validator("from_plate")
    @classmethod
    def _from(cls, v: str | None) -> str | None:
        return _check_in(v, _opponent_plates(), "opponent plate")

    @field_validator("to_plate")
    @classmethod
    def _to(cls, v: str | None) -> str | None:
        return _check_in(v, _own_plates(), "own plate")


class GoTo(TaskBase):
    """The robot's true position came within the tolerance of the place."""

    type: Literal["go_to"]
    place: str

    @field_validator("place")
    @classmethod
    def _place(cls, v: str) -> str:
        _check_in(v, tuple(load_field().relative_place_names()), "place")
        return v


class ReturnHome(TaskBase):
    """At the end the robot stands in the home zone."""

    type: Literal["return_home"]


class FunnyAction(TaskBase):
    type: Literal["funny_action"]


class EstimateScore(TaskBase):
    """The robot announced a score estimate (that very value, when the command gives one)."""

    type: Literal["estimate_score"]
    value: int | None = Field(default=None, ge=0, le=999)


class Wait(TaskBase):
    """The robot waited at least that long (any wait when left out)."""

    type: Literal["wait"]
    seconds: float | None = Field(default=None, gt=0.0, le=100.0)


Task = Annotated[
    Union[TakeLayers, BuildCake, CherryOnCake, CollectCherries, FillBasket, StealCake, GoTo, ReturnHome,
          FunnyAction, EstimateScore, Wait],
    Field(discriminator="type"),
]
TASK_TYPES: dict[str, type[TaskBase]] = {
    t.model_fields["type"].annotation.__args__[0]: t  # type: ignore[union-attr]
    for t in (TakeLayers, BuildCake, CherryOnCake, CollectCherries, FillBasket, StealCake, GoTo, ReturnHome,
              FunnyAction, EstimateScore, Wait)
}


class Setup(BaseModel):
    """How the table differs from the standard start before the match."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    opponent_cakes: dict[str, list[Color]] = {}
    own_cakes: dict[str, list[Color]] = {}  # cakes already standing on our plates ("the cake on plate 2")

    @field_validator("opponent_cakes")
    @classmethod
    def _cakes(cls, v: dict[str, list[str]]) -> dict[str, list[str]]:
        return _check_cakes(v, _opponent_plates(), "opponent plate")

    @field_validator("own_cakes")
    @classmethod
    def _own(cls, v: dict[str, list[str]]) -> dict[str, list[str]]:
        return _check_cakes(v, _own_plates(), "own plate")


def _check_cakes(v: dict[str, list[str]], plates: tuple[str, ...], what: str) -> dict[str, list[str]]:
    for plate, layers in v.items():
        _check_in(plate, plates, what)
        if not 1 <= len(layers) <= 3:
            raise ValueError(f"cake on {plate} must have 1 to 3 layers, has {len(layers)}")
    return v


_ID_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


class BenchItem(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")
    id: str
    command: str = Field(min_length=1)
    team: Literal["blue", "green"] = "blue"
    opponents: str = "none"
    seed: int = 0
    order: Literal["any", "sequence"] = "any"
    tasks: list[Task] = Field(min_length=1)
    # Tasks the operator asked for and then took back ("no, scratch that"): a tree that does one
    # of them does work nobody wants, counted against its precision.
    retracted: list[Task] = []
    setup: Setup | None = None
    tags: tuple[str, ...] = ()  # free labels for reporting by kind ("plain", "noisy")

    @model_validator(mode="after")
    def _after(self) -> BenchItem:
        n = len(self.tasks)
        for i, t in enumerate(self.tasks):
            for j in t.after:
                if not 0 <= j < n or j == i:
                    raise ValueError(f"tasks[{i}].after: {j} is not the index of another task (0..{n - 1})")
        # No cycles: a task cannot wait, directly or not, for itself.
        state: dict[int, int] = {}

        def visit(i: int) -> None:
            state[i] = 1
            for j in self.tasks[i].after:
                if state.get(j) == 1:
                    raise ValueError(f"tasks[{i}].after: a cycle through task {j}")
                if j not in state:
                    visit(j)
            state[i] = 2

        for i in range(n):
            if i not in state:
                visit(i)
        for i, t in enumerate(self.retracted):
            if t.after:
                raise ValueError(f"retracted[{i}].after: a retracted task has no order")
        return self

    @field_validator("id")
    @classmethod
    def _id(cls, v: str) -> str:
        if not _ID_RE.match(v):
            raise ValueError(f"id {v!r} must be letters, digits, '_', '.', '-' (it names files)")
        return v

    @field_validator("opponents")
    @classmethod
    def _opponents(cls, v: str) -> str:
        _check_in(v, OPPONENT_MODES, "opponent mode")
        return v

    @property
    def n_tasks(self) -> int:
        return len(self.tasks)

    def to_json(self) -> dict[str, Any]:
        """The item as it appears in a file (defaults written out)."""
        return self.model_dump(mode="json", exclude_none=True)


_ITEM = TypeAdapter(BenchItem)


def _where(loc: tuple[Any, ...]) -> str:
    """pydantic's location as a path: ('tasks', 0, 'take_layers', 'colr') -> tasks[0].colr."""
    out = ""
    for i, part in enumerate(loc):
        if isinstance(part, int):
            out += f"[{part}]"
        elif i >= 2 and loc[0] == "tasks" and isinstance(loc[i - 1], int) and part in TASK_TYPES:
            continue  # the discriminator's tag, not a field
        else:
            out += ("." if out else "") + str(part)
    return out


def parse_item(obj: Any, path: str = "<item>", line: int = 1) -> BenchItem:
    """One item from its JSON object; errors name the path, line and field."""
    if not isinstance(obj, dict):
        raise BenchFormatError(path, line, "", f"an item is a JSON object, got {type(obj).__name__}")
    for i, task in enumerate(obj.get("tasks") or []):
        if isinstance(task, dict) and "type" not in task:
            raise BenchFormatError(path, line, f"tasks[{i}].type", "missing task type")
        if isinstance(task, dict) and (not isinstance(task["type"], str) or task["type"] not in TASK_TYPES):
            raise BenchFormatError(path, line, f"tasks[{i}].type",
                                   f"unknown task type {task['type']!r}; known: {', '.join(TASK_TYPES)}")
    try:
        return _ITEM.validate_python(obj)
    except ValidationError as e:
        err = e.errors()[0]
        msg = err["msg"].removeprefix("Value error, ")
        raise BenchFormatError(path, line, _where(tuple(err["loc"])), msg) from None


def parse_bench(text: str, source: str) -> list[BenchItem]:
    """All items of a JSONL benchmark's text, in order (``source``, the file's name, is what errors name).
    Blank lines and ``//`` comment lines are skipped. Reading the file is the application's
    (``app.eval_files.load_bench``)."""
    items: list[BenchItem] = []
    seen: dict[str, int] = {}
    for n, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("//"):
            continue
        try:
            obj = json.loads(line)
        except json.JSONDecodeError as e:
            raise BenchFormatError(source, n, "", f"not JSON: {e.msg} at column {e.colno}") from None
        item = parse_item(obj, source, n)
        if item.id in seen:
            raise BenchFormatError(source, n, "id", f"duplicate id {item.id!r} (first on line {seen[item.id]})")
        seen[item.id] = n
        items.append(item)
    if not items:
        raise BenchFormatError(source, 0, "", "no items")
    return items


def shipped_bench_path(name: str = "seed60") -> Path:
    """Path of a benchmark shipped in llm_mars/data/bench/."""
    from importlib import resources

    return Path(str(resources.files("llm_mars.data").joinpath("bench", f"{name}.jsonl")))


__all__ = ["BenchItem", "BenchFormatError", "Setup", "Task", "TaskBase", "TASK_TYPES", "parse_bench", "parse_item",
           "shipped_bench_path", "COLORS"]

