"""Command -> trees, and question -> query (answered from a context), on one base with two adapters.

``TreeGenerator`` loads a Hugging Face causal LM from a folder (the shipped
default, or any local model), the ``bt`` and ``qa`` LoRA adapters resident
together (peft ``set_adapter`` switches in milliseconds), and decodes greedily
with a KV cache under an xgrammar grammar of the task program, built per
command (``grammar.command_values``): every output parses and expands into a
valid tree. Every Generation records the base and adapter hashes and the
decoding settings. torch loads only with such a model: the shipped one runs
through onnxruntime (onnx_bt.py, ``load_default_model``), writing the same programs.
"""
from __future__ import annotations

import hashlib
import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Protocol

from ..field import Team, load_field
from ..qa.query_text import parse_query, query_ebnf
from ..qa.questions import Query, QuestionError
from ..qa.reference import QueryAnswerer
from ..text.language import not_english
from ..text.words import zipf_frequency
from . import default_model_dir  # noqa: F401 (re-exported: train and tests import it from here)
from .coverage import MAX_RESTARTS, CoverageGuide, Stutter, command_cues
from .decompose import cake_robots, split_clauses, split_command
from .expand import expand_program
from .grammar import FULL, command_values, program_ebnf
from .normalize import Normalized, default_lexicon, normalize_command
from .model import bt_prompt_ids, folder_hash, is_word_level, qa_prompt_ids
from .program import (Program, ProgramError, drop_repeated_takes, drop_summaries, format_program, open_steals, parse_program,
                      tokenize_words)
from .recipes import Recipe, apply_recipes, cut_recipes
from .grounding import unsaid_dropped
from .clause_context import repeats_for_another_robot, resolve_program_references

if TYPE_CHECKING:  # torch loads only with a model on torch (see load_default_model)
    import torch

MAX_COMMAND_CHARS = 4000
# More tasks than a 100 s match can hold: such a command is a list to split, not an order (the model also
# repeats itself past its training's lengths).
MAX_COMMAND_TASKS = 20
MATCH_S = int(load_field().raw["match_duration_s"])
# SQL, shell and script text pasted as a command: its words ("drop", "table") are field words too.
_CODE = re.compile(r"\b(?:drop|create|alter|truncate)\s+table\b|\bselect\b.+\bfrom\b|\binsert\s+into\b|"
                   r"\bdelete\s+from\b|;\s*--|^\s*'\s*;|<\s*script\b|\brm\s+-rf\b|\bimport\s+os\b|"
                   r"\b__import__\b|\$\(|`[^`]+`", re.I)
# A time said with its unit ("99999 seconds", "120 s") or as a wait ("wait 500"): read from the text, where
# "b4 90" stays two words (the word tokens join digits).
_TIME = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)\s*(?:s|sec|secs|seconds?)\b|\bwait(?:\s+for)?\s+(\d+(?:\.\d+)?)\b", re.I)
_NEGATIVE_TIME = re.compile(r"(?<![\w.])-\s*\d+(?:\.\d+)?\s*(?:s|sec|secs|seconds?)\b", re.I)
# A plate of theirs named by number ("their plate 2", "opponent_plate_4"): a steal from it; else from any.
_THEIR_PLATE = re.compile(r"\b(?:their|opponents?'?s?|enemy|other team'?s?|opponent)[\s_]+(?:home[\s_]+)?"
                          r"plates?[\s_#]+(?:number\s+)?(?:\d|one|two|three|four|five)\b|\bplate\s+\d\s+of theirs\b",
                          re.I)
_DIGIT_GAP = re.compile(r"(?<=\d) (?=\d)")
_DECIMAL = re.compile(r"(?<=\d) \. (?=\d)")
_BEFORE_PUNCT = re.compile(r" (?=[.,;:!?')])")


def detokenize(words: list[str]) -> str:
    """Word tokens back to text: "3 1 . 0 s ." -> "31.0 s." (the tokenizer lower-cases; case is not restored)."""
    text = _DIGIT_GAP.sub("", " ".join(words))
    text = _DECIMAL.sub(".", _DIGIT_GAP.sub("", text))
    return _BEFORE_PUNCT.sub("", text).replace("( ", "(").replace(" _ ", "_")


class CommandRefused(ValueError):
    """A command that cannot be turned into any task (empty, binary, nothing recognisable)."""

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(f"command refused: {reason}")


@dataclass(frozen=True)
class DecodingConfig:
    # None: the longest program the grammar admits (3 sections x 8 items x 3 wrapped tasks = 630 word tokens;
    # more for a generic BPE tokenizer), so a grammatical output is never cut. A trained model stops at ~50.
    max_new_tokens: int | None = None
    grammar: str = "per_command"  # per_command | full | none
    max_answer_tokens: int = 24
    coverage: bool = True  # coverage-guided decoding of programs (coverage.py; word-level tokenizer only)
    decompose: bool = True  # a command of several sentences is read sentence by sentence (decompose.py)
    clauses: bool = True  # ... and each sentence order by order (decompose.split_clauses)
    normalize: bool = True  # misspellings, aliases and number words mapped to the model's words (normalize.py)


@dataclass
class Generation:
    trees: dict[str, str]  # robot -> BT.CPP v4 document with that robot's tree and the TreeNodesModel
    document: str  # both robots' trees in one document
    program: str  # what the model wrote (compact program)
    tasks: list[dict[str, object]]  # eval-format tasks after allocating "any"
    model_id: str
    base_hash: str
    adapter_id: str
    adapter_hash: str
    decoding: dict[str, Any]
    latency_s: float
    n_tokens: int = 0
    raw_output: str = ""
    extras: dict[str, Any] = field(default_factory=dict)


    def events(self, command_id: int, t_ns: int) -> list[Any]:
        """One TreeGenerated event per robot, carrying the model, adapter and decoding provenance."""
        from ..msgs.bt import TreeGenerated

        return [TreeGenerated(t_ns=t_ns, robot=robot, command_id=command_id, xml=xml, model_id=self.model_id,
                              base_hash=self.base_hash, adapter_id=self.adapter_id, adapter_hash=self.adapter_hash,
                              decoding=self.decoding) for robot, xml in self.trees.items()]


def _domain_words() -> frozenset[str]:
    """Words that show a text is about the robots' work: task verbs and nouns, places, values, robot names."""
    from ..names import ROBOT_NAMES

    words = set("""take grab pick fetch collect get load bring gather harvest empty build make put place drop set
    deliver leave assemble restack create stack stacks layer layers cake cakes cherry cherries basket plate plates
    support supports home base zone steal snatch move go drive head navigate travel return park finish funny
    disguise costume action score estimate announce predict declare points wait pause sleep idle hold stay
    legendary recipe brown yellow pink fill north south blue green center centre middle waypoint wp opponent enemy
    retry attempts tries seconds sec time left remain robot robots samurai shogun both someone""".split())
    for names in ROBOT_NAMES.values():
        for n in names:
            words.update(w for w in tokenize_words(n) if w.isalpha() and len(w) > 1 and w not in ("the", "of"))
    words -= {"one", "a", "all", "you", "each", "is", "free", "whichever", "either", "any", "team", "two"}
    return frozenset(words)


DOMAIN_WORDS = _domain_words()


# "Red Ninja, go home", "Opponent 1: take the stack": the name a command is addressed to, at its start.
_VOCATIVE = re.compile(r"^\s*(?:hey\s+|ok\s+|okay\s+)?((?:[A-Z][a-z]+|opponents?|the opponents?|their robots?)"
                       r"(?:\s+(?:[A-Z][a-z]+|#?\d))?)\s*[,:]")
_OPPONENT = re.compile(r"(?:the\s+)?opponents?(?:\s+#?\d)?|their robots?")
_OURS = frozenset({"black", "samurai", "orange", "shogun", "team", "robots", "robot", "both", "everyone", "guys",
                   "all", "you", "bots"})


def _unknown_robot(name: str) -> bool:
    """A name that is none of ours nor a word of address: "Red Ninja", "Silver Ronin" (a rare word in it)."""
    from rapidfuzz.distance import Indel

    words = name.lower().split()
    if set(words) & _OURS or any(w.isdigit() or w.startswith("#") for w in words):
        return False
    # A misspelt name of ours ("Orangge Shgoun") is ours: the normaliser reads it later.
    if any(Indel.normalized_similarity(w, ours) >= 0.6 for w in words for ours in ("samurai", "shogun", "orange",
                                                                                      "black")):
        return False
    known = DOMAIN_WORDS | default_lexicon().known
    # Two words neither lexicon knows, not both everyday words ("Good Morning, ..." is a greeting).
    return (len(words) == 2 and not set(words) & known
            and min(zipf_frequency(w, "en") for w in words) < 5.0)


def _check_times(text: str) -> None:
    """A wait or a deadline the match cannot hold is refused with the value, not read as another number."""
    negative = _NEGATIVE_TIME.search(text)
    if negative:
        raise CommandRefused(f"{negative.group(0)!r}: a time cannot be negative")
    said = [float(m.group(1) or m.group(2)) for m in _TIME.finditer(text)]
    long = sorted(int(n) for n in said if n > MATCH_S)
    if long:
        raise CommandRefused(f"{long[-1]} s is longer than the match ({MATCH_S} s)")


def check_command(command: object) -> str:
    """The command as text, or CommandRefused saying why it is not one."""
    if isinstance(command, (bytes, bytearray)):
        try:
            command = bytes(command).decode("utf-8")
        except UnicodeDecodeError:
            raise CommandRefused("binary data, not text") from None
    if not isinstance(command, str):
        raise CommandRefused(f"expected text, got {type(command).__name__}")
    text = command.strip()
    if not text:
        raise CommandRefused("empty command")
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as e:
        # Lone surrogates: undecodable bytes from argv/stdin (surrogateescape). No event could record
        # such text, so it is refused here rather than at the log writer.
        raise CommandRefused(f"not valid Unicode text (undecodable byte or lone surrogate at character "
                             f"{e.start})") from None
    if len(text) > MAX_COMMAND_CHARS:
        raise CommandRefused(f"command of {len(text)} characters; at most {MAX_COMMAND_CHARS}")
    controls = sum(1 for ch in text if (ord(ch) < 32 and ch not in "\t\n\r") or ch == "\ufffd")
    if controls > 0.05 * len(text):
        raise CommandRefused("looks like binary data (control characters)")
    if _CODE.search(text):
        raise CommandRefused("this looks like code or SQL, not an order to the robots")
    why = not_english(text, DOMAIN_WORDS | default_lexicon().known)
    if why:
        raise CommandRefused(f"{why}: I understand commands in English")
    addressed = _VOCATIVE.match(text)
    if addressed:
        name = addressed.group(1)
        if _OPPONENT.fullmatch(name.lower()):
            raise CommandRefused(f"{name!r} is not ours to command: our robots are Black Samurai and Orange Shogun")
        if _unknown_robot(name):
            raise CommandRefused(f"there is no robot called {name!r}: our robots are Black Samurai and Orange Shogun")
    words = tokenize_words(text)
    if not any(w in DOMAIN_WORDS for w in words) and \
            not any(w in DOMAIN_WORDS for w in tokenize_words(normalize_command(text).text)):  # "fil teh baskit"
        raise CommandRefused("no task, place or robot recognised in the command")
    return text


def sentence_parts(text: str, decoding: DecodingConfig = DecodingConfig()) -> list[tuple[list[str], list[Recipe]]]:
    """What the model reads of a (normalised) command: sentence by sentence, its clauses, and the recipes said
    by their layers that were cut out of it (read by rule and given to the sentence's cakes afterwards)."""
    out = []
    cakes_by: frozenset[str] = frozenset()
    for sentence in (split_command(text) if decoding.decompose else [text]):
        sentence, recipes = cut_recipes(sentence) if decoding.normalize else (sentence, [])
        out.append((split_clauses(sentence, cakes_by) if decoding.decompose and decoding.clauses else [sentence],
                    recipes))
        cakes_by |= cake_robots(sentence)
    return out


class TokenConstraint(Protocol):
    """A grammar's state during one decoding, as the greedy loop asks it: the mask, the step, the end."""

    def mask(self, logits: Any) -> Any:
        """The logits with every token the grammar does not allow next at -inf (a copy)."""

    def accept(self, token: int) -> bool: ...

    def is_terminated(self) -> bool: ...


class _GrammarMask:
    """The grammar on torch logits as xgrammar masks it, and for a word-level tokenizer the whole-word mask."""

    def __init__(self, compiled: Any, vocab_size: int, whole: torch.Tensor | None) -> None:
        import xgrammar as xgr

        self._apply = xgr.apply_token_bitmask_inplace
        self._matcher = xgr.GrammarMatcher(compiled)
        self._bitmask = xgr.allocate_token_bitmask(1, vocab_size)
        self._whole = whole

    def mask(self, logits: torch.Tensor) -> torch.Tensor:
        self._matcher.fill_next_token_bitmask(self._bitmask)
        logits = logits.clone()
        self._apply(logits, self._bitmask)
        if self._whole is not None:
            logits[~self._whole] = float("-inf")
        return logits

    def accept(self, token: int) -> bool:
        return bool(self._matcher.accept_token(token))

    def is_terminated(self) -> bool:
        return bool(self._matcher.is_terminated())


def _probability(logits: Any, token: int) -> float:
    """The softmax of ``logits`` at ``token``, computed by the logits' own library (torch or numpy), so each
    backend's confidence is what its own arithmetic gives."""
    if hasattr(logits, "softmax"):  # a torch tensor
        return float(logits.float().softmax(dim=-1)[token])
    import numpy as np

    with np.errstate(invalid="ignore", over="ignore"):
        p = np.exp(logits.astype(np.float32) - logits.max())
        return float(p[token] / p.sum())


@dataclass(frozen=True)
class _ReadProgram:
    program: Program
    ebnf: str | None
    guided: bool
    forced: int
    n_tokens: int
    raw: str
    confidence: float = 1.0  # the lowest probability of a token the model chose


class TreeGenerator:
    """A base model with its bt and qa adapters; generate() writes trees, answer() answers questions."""

    def __init__(self, base_path: str | Path | None = None, bt_adapter: str | Path | None = None,
                 qa_adapter: str | Path | None = None, decoding: DecodingConfig = DecodingConfig(),
                 threads: int | None = 1) -> None:
        import torch
        from transformers import AutoTokenizer

        if threads is not None:
            # One thread: at this model size a token's work is too small to split, so more threads only add
            # synchronisation (bench llm times it). This is process-wide, as torch's setting is.
            torch.set_num_threads(threads)
        root = default_model_dir()
        if base_path is None:
            base_path = root / "base"
            bt_adapter = bt_adapter if bt_adapter is not None else root / "bt"
            qa_adapter = qa_adapter if qa_adapter is not None else root / "qa"
        self.base_path = Path(base_path)
        if not (self.base_path / "config.json").exists():
            raise FileNotFoundError(f"no model at {self.base_path} (config.json missing)")
        self.decoding = decoding
        self.tok = AutoTokenizer.from_pretrained(str(self.base_path))
        model = _load_base(self.base_path, quiet=self.base_path == root / "base")
        self.base_hash = folder_hash(self.base_path)
        self.model_id = f"{self.base_path.name}@{self.base_hash[:8]}"
        self.adapters: dict[str, tuple[str, str]] = {}  # name -> (path, hash)
        if bt_adapter is not None or qa_adapter is not None:
            from peft import PeftModel

            first = True
            for name, path in (("bt", bt_adapter), ("qa", qa_adapter)):
                if path is None:
                    continue
                if first:
                    model = PeftModel.from_pretrained(model, str(path), adapter_name=name)
                    first = False
                else:
                    model.load_adapter(str(path), adapter_name=name)
                self.adapters[name] = (str(path), folder_hash(path))
        self.model = model.eval()
        self.active: str | None = None
        self.word_level = is_word_level(self.tok)
        self._vocab_size = int(self.model.config.vocab_size) if hasattr(self.model, "config") else len(self.tok)
        # The longest sequence the model takes (GPT-2 has a table of positions: past it, an IndexError).
        config = getattr(self.model, "config", None)
        self._max_positions: int | None = getattr(config, "max_position_embeddings", None) or \
            getattr(config, "n_positions", None)
        self._compiler = self._make_compiler()
        self._grammar_cache: dict[str, Any] = {}
        self._word_masks: dict[str, torch.Tensor] = {}
        self._id_words = list(self.tok.convert_ids_to_tokens(list(range(len(self.tok)))))
        self._id_words += [""] * (self._vocab_size - len(self._id_words))

    @property
    def max_new_tokens(self) -> int:
        if self.decoding.max_new_tokens is not None:
            return self.decoding.max_new_tokens
        return 640 if self.word_level else 2000

    # ------------------------------------------------------------ adapters
    def set_adapter(self, name: str | None) -> float:
        """Make ``name`` ("bt", "qa", or None for the bare base) active; returns the seconds it took."""
        t0 = time.perf_counter()
        if name is not None and name not in self.adapters:
            raise KeyError(f"no adapter {name!r}; loaded: {', '.join(self.adapters) or 'none'}")
        if self.adapters:
            if name is None:
                self.model.base_model.disable_adapter_layers()
            else:
                if self.active is None:
                    self.model.base_model.enable_adapter_layers()
                self.model.set_adapter(name)
        self.active = name
        return time.perf_counter() - t0

    def _use(self, name: str) -> None:
        if name in self.adapters and self.active != name:
            self.set_adapter(name)

    # ------------------------------------------------------------ prompts
    def _bt_prompt(self, command: str, team: str) -> list[int]:
        return bt_prompt_ids(self.tok, command, team)

    def _qa_prompt(self, question: str) -> list[int]:
        return qa_prompt_ids(self.tok, question)

    # ------------------------------------------------------------ grammar
    def _make_compiler(self) -> Any:
        import xgrammar as xgr

        if self.word_level:
            specials = set(self.tok.all_special_tokens) | {"<team>", "<cmd>", "<out>", "<ctx>", "<q>", "<ans>"}
            vocab = self.tok.convert_ids_to_tokens(list(range(len(self.tok))))
            encoded = [t if t in specials else " " + t for t in vocab]
            encoded += [f"<unused{i}>" for i in range(self._vocab_size - len(encoded))]
            info = xgr.TokenizerInfo(encoded, stop_token_ids=[self.tok.eos_token_id])
        else:
            info = xgr.TokenizerInfo.from_huggingface(self.tok, vocab_size=self._vocab_size)
        return xgr.GrammarCompiler(info, max_threads=1)

    def _compiled(self, ebnf: str) -> Any:
        # Per-command grammars repeat (same value sets): compile each once, not once per command.
        hit = self._grammar_cache.get(ebnf)
        if hit is None:
            if len(self._grammar_cache) >= 512:
                self._grammar_cache.clear()
            hit = self._grammar_cache[ebnf] = self._compiler.compile_grammar(ebnf)
        return hit

    # ------------------------------------------------------------ decoding
    def _greedy(self, prompt: list[int], max_new: int, ebnf: str | None,
                guide: CoverageGuide | None = None) -> list[int]:
        """The constrained greedy loop of every backend: mask the next token's logits to what the grammar
        allows, let the coverage guide steer, take the best, stop at the end token or where the grammar ends.
        A backend supplies the model step (``_model_step``) and the grammar's mask on its logits
        (``_constraint``); the loop works on torch tensors and numpy arrays alike."""
        step = self._model_step()
        if self._max_positions is not None:
            if len(prompt) >= self._max_positions:
                raise CommandRefused(f"the prompt is {len(prompt)} tokens long; the model takes at most "
                                     f"{self._max_positions} in all")
            max_new = min(max_new, self._max_positions - len(prompt))  # an unfinished program then fails to parse
        matcher = self._constraint(ebnf) if ebnf is not None else None
        eos = self.tok.eos_token_id
        self.last_probs: list[float] = []
        logits = step(prompt)  # (V,)
        ids: list[int] = []
        for _ in range(max_new):
            if matcher is not None:
                logits = matcher.mask(logits)
            if guide is not None:
                logits = guide.adjust(logits, ids)
            nxt = int(logits.argmax())
            # The chosen token's probability among those the grammar and the guide left: how sure the model
            # was where it had a choice (clarify.py asks back when it was not).
            self.last_probs.append(_probability(logits, nxt))
            if matcher is not None and not math.isfinite(float(logits[nxt])):
                # A tokenizer without some word the grammar needs (a base built from a small corpus).
                raise RuntimeError(f"the grammar allows no token of this vocabulary after {self._decode_words(ids)!r}:"
                                   f" the tokenizer lacks a word it needs")
            if matcher is not None and not matcher.accept(nxt):
                raise RuntimeError(f"grammar rejected token {nxt} it allowed")  # cannot happen: masked
            if nxt == eos:
                break
            ids.append(nxt)
            if matcher is not None and matcher.is_terminated():
                break
            logits = step([nxt])
        return ids

    def _model_step(self) -> Callable[[list[int]], Any]:
        """A fresh decoding's model step: the logits of the token after ``new`` (the prompt first, then each
        token chosen), the KV cache holding what came before."""
        import torch

        past: Any = None
        started = False

        def step(new: list[int]) -> torch.Tensor:
            nonlocal past, started
            with torch.no_grad():
                if started:
                    out = self.model(input_ids=torch.tensor([new]), cache=past, use_cache=True)
                else:
                    out = self.model(input_ids=torch.tensor([new]), use_cache=True, logits_to_keep=1)
                    started = True
            past = out.cache
            return out.logits[0, -1]  # (V,)
        return step

    def _constraint(self, ebnf: str) -> TokenConstraint:
        return _GrammarMask(self._compiled(ebnf), self._vocab_size, self._whole_words(ebnf) if self.word_level else None)

    def _whole_words(self, ebnf: str) -> torch.Tensor:
        """Tokens that are whole words of the grammar. xgrammar matches bytes, so it also admits a word
        token that is only a prefix of a literal (" s" of " score"), after which no token fits: a dead end
        an undertrained model can walk into. With a word-level tokenizer every literal is one token."""
        import torch

        hit = self._word_masks.get(ebnf)
        if hit is None:
            words = set(re.findall(r'" ([^"\s]+)"', ebnf)) | {str(d) for d in range(10)}
            hit = torch.tensor([w in words for w in self._id_words], dtype=torch.bool)
            hit[self.tok.eos_token_id] = True
            if len(self._word_masks) >= 512:
                self._word_masks.clear()
            self._word_masks[ebnf] = hit
        return hit

    def _decode_words(self, ids: list[int]) -> list[str]:
        if self.word_level:
            return [t for t in self.tok.convert_ids_to_tokens(ids) if t not in ("<eos>", "<pad>")]
        return tokenize_words(self.tok.decode(ids, skip_special_tokens=True))

    def grammar_for(self, command: str, team: str | None = None) -> str | None:
        mode = self.decoding.grammar
        if mode == "none":
            return None
        return program_ebnf(command_values(command, team) if mode == "per_command" else FULL)

    def clarification(self, command: str, team: Team = "blue") -> Any:
        """The question to ask back about a command before reading it (clarify.py), or None."""
        from .clarify import clarification

        vocabulary = frozenset(self._id_words) if self.word_level else frozenset()
        return clarification(command, team, vocabulary) if self.word_level else \
            clarification(command, team, frozenset(tokenize_words(command)))

    def generate(self, command: object, team: Team = "blue") -> Generation:
        """Trees for the command. Raises CommandRefused for input that holds no command."""
        text = check_command(command)
        if team not in ("blue", "green"):
            raise ValueError(f"team must be 'blue' or 'green', got {team!r}")
        t0 = time.perf_counter()
        self._use("bt")
        norm = normalize_command(text, team) if self.decoding.normalize else Normalized(text)
        text = norm.text
        _check_times(text)
        read, kept, sentences = [], [], []
        for clauses, recipes in sentence_parts(text, self.decoding):
            first = len(kept)
            for part in clauses:
                try:
                    r = self._read_program(part, team)
                except CommandRefused:
                    if not repeats_for_another_robot(part) or not kept:
                        continue  # a part that holds no order ("ok you two listen.")
                    r = _ReadProgram(Program(()), None, False, 0, 0, "")  # "os too": filled from the last part
                if not r.program.items and not (repeats_for_another_robot(part) and kept):
                    continue  # the model read no order in it ("none": "Samurai, radio check.")
                read.append(r)
                kept.append(part)
            sentences.append((first, len(kept), recipes))
        resolved = resolve_program_references([(part, unsaid_dropped(part, r.program.items))
                                               for part, r in zip(kept, read)])
        programs = [drop_summaries(apply_recipes(Program(tuple(it for items in resolved[a:b] for it in items)), recipes))
                    for a, b, recipes in sentences]
        parts = kept
        if not read:
            parts, read = [text], [self._read_program(text, team)]
            programs = [read[0].program]
        prog = drop_repeated_takes(Program(tuple(item for p in programs for item in p.items)))
        if not prog.items:
            raise CommandRefused("no order for the robots found in the command")
        if len(prog.tasks()) > MAX_COMMAND_TASKS:
            raise CommandRefused(f"the command asks for {len(prog.tasks())} tasks; one command holds at most "
                                 f"{MAX_COMMAND_TASKS} (a match lasts {MATCH_S} s): give the rest in a later order")
        exp = expand_program(prog, team)
        latency = time.perf_counter() - t0
        path, ahash = self.adapters.get("bt", ("", ""))
        grammars = "\n".join(r.ebnf or "" for r in read)
        decoding = {"strategy": "greedy", "grammar": self.decoding.grammar, "coverage": read[0].guided,
                    "forced_continuations": sum(r.forced for r in read), "max_new_tokens": self.max_new_tokens,
                    "grammar_sha": hashlib.sha256(grammars.encode()).hexdigest()[:12],
                    "format": "task-program-v1", "expansion": "llm_mars.llm.expand",
                    "decompose": self.decoding.decompose, "clauses": self.decoding.clauses, "parts": len(parts), "normalize": self.decoding.normalize}
        extras: dict[str, Any] = {"parts": parts} if len(parts) > 1 else {}
        extras["confidence"] = min(r.confidence for r in read)
        extras["parts_confidence"] = [round(r.confidence, 4) for r in read]
        if norm.edits:  # what the model read, in the log beside the operator's own words
            decoding["normalized"] = norm.text
            extras["edits"] = [e.as_dict() for e in norm.edits]
        return Generation(trees=exp.trees, document=exp.document, program=format_program(prog),
                          tasks=[t.as_dict() for t in exp.program.tasks()], model_id=self.model_id,
                          base_hash=self.base_hash, adapter_id="bt" if path else "", adapter_hash=ahash,
                          decoding=decoding, latency_s=latency, n_tokens=sum(r.n_tokens for r in read),
                          raw_output=" | ".join(r.raw for r in read), extras=extras)

    def _read_program(self, text: str, team: Team) -> _ReadProgram:
        """The program the bt adapter writes for one command (or one part of one)."""
        check_command(text)
        ebnf = self.grammar_for(text, team)
        guide = None
        prompt = self._bt_prompt(text, team)
        if self.decoding.coverage and self.word_level and ebnf is not None:
            cues = command_cues(text)
            bans: dict[tuple[int, ...], set[int]] = {}  # prefix -> tokens banned there (stutters found)
            for attempt in range(MAX_RESTARTS + 1):
                guide = CoverageGuide(cues, self._id_words, self.tok.eos_token_id, bans,
                                      stutters=attempt < MAX_RESTARTS)
                try:
                    ids = self._greedy(prompt, self.max_new_tokens, ebnf, guide)
                    break
                except Stutter as s:  # an entry written twice: again, with its last choice banned there
                    bans.setdefault(s.prefix, set()).add(s.token)
        else:
            ids = self._greedy(prompt, self.max_new_tokens, ebnf, guide)
        words = self._decode_words(ids)
        raw = " ".join(words)
        try:
            prog = parse_program(words)
        except ProgramError as e:
            # Without a grammar, or a program the model's positions ran out in: say so, not a broken tree.
            raise CommandRefused(f"the model's program does not parse ({e}): {raw!r}") from None
        if not _THEIR_PLATE.search(text):
            prog = open_steals(prog)
        return _ReadProgram(prog, ebnf, guide is not None, guide.forced if guide is not None else 0, len(ids) + 1, raw,
                            min(self.last_probs, default=1.0))

    def read_query(self, question: str) -> Query:
        """The query the qa adapter reads the question as (greedy, under the query grammar)."""
        if not isinstance(question, str) or not question.strip():
            raise QuestionError("empty question")
        self._use("qa")
        ids = self._greedy(self._qa_prompt(question), self.decoding.max_answer_tokens, query_ebnf())
        return parse_query(self._decode_words(ids), question)

    def qa_answerer(self) -> QueryAnswerer:
        """The qa adapter as an answerer: it reads the question, the context's facts answer it."""
        return QueryAnswerer("qa", self.read_query, self.adapters.get("qa", ("", ""))[1])

    def answer(self, context: str, question: str) -> str:
        """The answer to a question about the context: the qa adapter's query, answered from its facts."""
        if not isinstance(question, str) or not question.strip():
            raise ValueError("empty question")
        return self.qa_answerer()(context, question)


_DEFAULT: TreeGenerator | None = None


def _load_base(path: Path, quiet: bool) -> Any:
    """The causal LM at ``path``. ``quiet``: without transformers' weight-loading bar (the shipped model's
    39 tensors load in a millisecond: the bar only flashes across every command's output)."""
    import torch
    from transformers import AutoModelForCausalLM
    from transformers.utils import logging as hf_logging

    shown = hf_logging.is_progress_bar_enabled()
    if quiet:
        hf_logging.disable_progress_bar()
    try:
        return AutoModelForCausalLM.from_pretrained(str(path), dtype=torch.float32)
    finally:
        if quiet and shown:
            hf_logging.enable_progress_bar()


def load_default_model() -> TreeGenerator:
    """The shipped base + bt + qa adapters (llm_mars/data/model), loaded once per process: through
    onnxruntime, without importing torch, when the folder's bt.onnx was exported from the weights beside
    it (onnx_bt.py: the same programs), else on torch."""
    global _DEFAULT
    if _DEFAULT is None:
        from .onnx_bt import shipped_generator

        _DEFAULT = shipped_generator() or TreeGenerator()
    return _DEFAULT
