"""The one registry of diagnostic codes: code → severity, summary and docs anchor.

Every code fsm-engine reports is defined here once, as a constant named after the code
(``E201``); modules import the constant, never write the literal. ``tests/test_codes.py``
proves every code unique, registered, used, and documented in ``docs/errors.md`` with an
example that triggers it.

Ranges: E0xx a file as a whole (reading, YAML), E1xx schema, E2xx references and values,
E3xx guards, E4xx/W4xx/I4xx analysis, E5xx runs and command-line options and files, E6xx
simulation and wiring, E7xx traces and replay. A new code takes the next free number of its
range; a retired code is deleted, never reused for another meaning.

Imports only :mod:`fsm_engine.errors`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import Severity

__all__ = ["REGISTRY", "CodeInfo", "code_info"]


@dataclass(frozen=True, slots=True)
class CodeInfo:
    """What a diagnostic code means.

    Attributes:
        code: the code, e.g. ``"E201"``.
        severity: how bad a diagnostic with this code is.
        summary: one line saying what the code means.
    """

    code: str
    severity: Severity
    summary: str

    @property
    def anchor(self) -> str:
        """The page and anchor documenting the code: ``errors.md#e201``."""
        return f"errors.md#{self.code.lower()}"


REGISTRY: dict[str, CodeInfo] = {}
"""Every code, by code. Do not mutate."""

_SEVERITIES = {"E": Severity.ERROR, "W": Severity.WARNING, "I": Severity.INFO}


def _code(code: str, summary: str) -> str:
    if code in REGISTRY:
        raise ValueError(f"diagnostic code {code} is registered twice")
    REGISTRY[code] = CodeInfo(code, _SEVERITIES[code[0]], summary)
    return code


def code_info(code: str) -> CodeInfo:
    """The registry entry of ``code``.

    Raises:
        KeyError: ``code`` is not a registered code.
    """
    return REGISTRY[code]


# -- E0xx: a user file as a whole --------------------------------------------------------------
E001 = _code("E001", "a user file cannot be read, or is not a regular file (a FIFO, a device)")
E002 = _code("E002", "the file is larger than the limit for its kind")
E003 = _code("E003", "a user file is not UTF-8 text")
E004 = _code("E004", "YAML syntax error")
E005 = _code("E005", "a mapping key is written twice")
E006 = _code("E006", "YAML anchors and aliases are not supported")
E007 = _code("E007", "the YAML nesting is too deep")
E008 = _code("E008", "a mapping key is not text")
E009 = _code("E009", "explicit YAML tags are not supported")
E010 = _code("E010", "the file is not one YAML mapping")
E011 = _code("E011", "a number is not finite (.nan, .inf, or too large for a float)")
E012 = _code("E012", "text holds a lone surrogate (a \\ud800 escape), which is not a character")

# -- E1xx: the JSON Schema of the file kind ----------------------------------------------------
E101 = _code("E101", "a required property is missing")
E102 = _code("E102", "a property is not allowed here")
E103 = _code("E103", "a value has the wrong type")
E104 = _code("E104", "a value is not one of the allowed ones")
E105 = _code("E105", "a value is not a duration")
E106 = _code("E106", "a value breaks another schema rule (empty, too long, repeated, out of range)")

# -- E2xx: references and values in a machine ---------------------------------------------------
E201 = _code("E201", "unknown state")
E202 = _code("E202", "unknown output")
E203 = _code("E203", "an output value that the output does not have")
E204 = _code("E204", "a state (or safe_outputs, initial_outputs) sets no value for an output")
E205 = _code("E205", "a transition is written twice, or can never fire")
E206 = _code("E206", "an input's encoding or default is inconsistent")
E207 = _code("E207", "a random source's values or disabled value are inconsistent")
E208 = _code("E208", "a name is both an input and a random source")
E209 = _code("E209", "a name is not a valid identifier")
E210 = _code("E210", "the tick is not a positive duration")
E211 = _code("E211", "an input, output or random source has a name CSV files reserve")
E212 = _code("E212", "two names are the same after Unicode normalisation (NFKC)")
E213 = _code("E213", "a final state has transitions")
E214 = _code("E214", "a number input's range or default is inconsistent")
E215 = _code("E215", "an action names an unknown variable")
E216 = _code("E216", "an action assigns to or reads an input or random source")
E217 = _code("E217", "a variable's range or initial value is inconsistent")
E218 = _code("E218", "a variable has the name of an input or random source")
E219 = _code("E219", "an action always puts a variable outside its range")
E220 = _code("E220", "a state of a Mealy machine has outputs")
E221 = _code("E221", "a transition of a Moore machine has outputs")
E222 = _code("E222", "a Mealy machine does not declare initial_outputs")
E223 = _code("E223", "a Moore machine declares initial_outputs")

# -- E3xx: guards -----------------------------------------------------------------------------
E301 = _code("E301", "guard syntax error")
E302 = _code("E302", "a guard names no input or random source")
E303 = _code("E303", "a guard compares with a value the signal does not have")
E304 = _code("E304", "a guard uses a value as a condition, or a bool input as a value")
E305 = _code("E305", "a guard is too long")
E306 = _code("E306", "a guard is nested too deeply")
E307 = _code("E307", "a malformed 'after' duration")
E308 = _code("E308", "a guard compares a number input with a constant outside its range")
E309 = _code("E309", "a number comparison that is always true or always false over the range")
E310 = _code("E310", "action syntax error")
E311 = _code("E311", "an action is too long or nested too deeply")
E312 = _code("E312", "an action's arithmetic could exceed 64-bit integers")

# -- E4xx/W4xx/I4xx: analysis (fsm-engine check) ----------------------------------------------
E401 = _code("E401", "a state is unreachable")
I401 = _code("I401", "a state is reachable only with the random generator enabled")
E402 = _code("E402", "a transition can never fire")
I402 = _code("I402", "a transition can fire only with the random generator enabled")
E403 = _code("E403", "a state is a trap: once entered, never left")
I403 = _code("I403", "a state is a trap while the random generator is disabled")
E404 = _code("E404", "two transitions of a state can hold at once in a machine that declares "
             "exclusive_guards")
I404 = _code("I404", "two transitions overlap only with the random generator enabled")
E405 = _code("E405", "the machine is too large to check exactly (past a limit of the analysis)")
E406 = _code("E406", "a reachable action would put a variable outside its range")
E407 = _code("E407", "the variables reach too many combinations of values to check exactly")
W405 = _code("W405", "a set of states, once entered, is never left")
W406 = _code("W406", "the machine may get stuck in a state: from some time in it on, no input "
             "and no random value leads out")
W407 = _code("W407", "a guard is always true or always false")
W408 = _code("W408", "an 'after' duration is not a multiple of the tick")
W409 = _code("W409", "an input is never read by a guard")
W410 = _code("W410", "a random source is never read by a guard")
W411 = _code("W411", "an output value is never set by any state")
W412 = _code("W412", "an enum input value that no raw reading of its encoding gives")
W413 = _code("W413", "a variable is never read by a guard")
W414 = _code("W414", "a Mealy transition sets an output to the value it already holds "
              "every time it fires")
W415 = _code("W415", "two transitions of a state can hold at once: the declared order decides")
I416 = _code("I416", "the machine waits in a state as long as its inputs keep every way out "
             "false")

# -- E5xx: runs, command-line options, input scripts, output files ----------------------------
E501 = _code("E501", "a --rng random provider cannot be read")
E502 = _code("E502", "a time option is not a number of seconds")
E503 = _code("E503", "an option is out of range or needs another option")
E504 = _code("E504", "an output file cannot be written")
E505 = _code("E505", "two machines would share a docs page")
E506 = _code("E506", "fsm-engine init would overwrite a file")
E512 = _code("E512", "an input script is not CSV, or is empty")
E513 = _code("E513", "an input script's first column is not t")
E514 = _code("E514", "an input script's header names an unknown or repeated column")
E515 = _code("E515", "an input script row has the wrong number of cells")
E516 = _code("E516", "an input script time is not a number of seconds")
E517 = _code("E517", "an input script's times do not increase")
E518 = _code("E518", "an input script cell is not a raw value of its input")
E520 = _code("E520", "the witness directory cannot be created")
E521 = _code("E521", "an action would put a variable outside its range while the machine runs")
E524 = _code("E524", "fsm-engine convert cannot convert the machine (not a Mealy machine, or a "
              "construct it does not carry)")
E525 = _code("E525", "fsm-engine convert would write more Moore states than --max-states")
E530 = _code("E530", "fsm-engine generate cannot translate a construct for the chosen language")
E531 = _code("E531", "a number input's range is too wide for exact arithmetic in generated C")
E540 = _code("E540", "an output would be written over one of the command's input files")
E541 = _code("E541", "a --rng value is not a value of the machine's random sources")
E542 = _code("E542", "shell completion needs shtab, which is not installed")

# -- E6xx: simulation (arena, robot) and wiring ------------------------------------------------
E602 = _code("E602", "a wiring file does not fit the machine")
E603 = _code("E603", "an arena's start point is not on free floor")
E604 = _code("E604", "no simulated robot is shipped for the machine")
E605 = _code("E605", "a robot file names an output the machine does not have")
E606 = _code("E606", "a robot file's wheel speeds do not match the output values")
E607 = _code("E607", "a robot file names an input the machine does not have")
E608 = _code("E608", "a robot file's sensor value is not a raw value of its input")
E609 = _code("E609", "the picture format of a simulate output cannot be told")
E610 = _code("E610", "the GPIO pins of a wiring file need gpiozero, which is not installed")
E611 = _code("E611", "the pins of a wiring file cannot be opened")
E612 = _code("E612", "no shipped arena has this name")
E613 = _code("E613", "a robot too small for its speed: a tick would need too many sub-steps")
E614 = _code("E614", "a wiring pin is not a GPIO pin of the 40-pin header")
E615 = _code("E615", "a distance sensor feeds a number input whose unit is not a length")
E616 = _code("E616", "a distance sensor's readings do not all fit its input's range")
E617 = _code("E617", "a sensor or device cannot give the values of the input it is wired to")
E618 = _code("E618", "a motor speed names a value that is not the output's or that stops it")
E619 = _code("E619", "an MCP3008 channel is wired to two inputs")
E620 = _code("E620", "a machine without safe_outputs cannot drive hardware")
E621 = _code("E621", "a line drawn in an arena leaves its walls")
E622 = _code("E622", "a lamps output names a value that the output does not have")
E623 = _code("E623", "a lamp's blink is not a duration above zero")
E624 = _code("E624", "one value of a lamps output lists the same pin twice")

# -- E7xx: traces and replay ---------------------------------------------------------------------
E701 = _code("E701", "a trace file cannot be written")
E703 = _code("E703", "a trace line is not a trace record")
W701 = _code("W701", "a trace's last line is cut short")
E704 = _code("E704", "a trace header names no machine file")
E705 = _code("E705", "the machine file has changed since the trace was recorded")
