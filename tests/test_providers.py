"""Providers: input scripts (docs/semantics.md S15), random providers, clocks, adapters."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsm_engine import ScriptError, load_machine_text
from fsm_engine.model import RandomSource
from fsm_engine.providers import (
    ConstantInputs,
    DisabledRandom,
    FixedRandom,
    MonotonicClock,
    ScriptedInputs,
    SeededRandom,
    SequenceRandom,
    VirtualClock,
    as_input_provider,
    as_output_provider,
    as_random_provider,
    random_from_spec,
)
from tests.machine_texts import small_machine

MACHINE = small_machine([])
COIN = MACHINE.random_source("Coin")


def script(text: str) -> ScriptedInputs:
    return ScriptedInputs.from_csv_text(text, MACHINE, source="s.csv")


def problems(text: str) -> list[str]:
    with pytest.raises(ScriptError) as caught:
        script(text)
    return [str(d) for d in caught.value.diagnostics]


def test_s15_each_row_holds_from_its_time_until_the_next() -> None:
    inputs = script("t,Button,Mode\n0.2,1,Fast\n0.5,0,Slow\n")
    assert inputs.read(100) == {}
    assert inputs.read(200) == {"Button": 1, "Mode": "Fast"}
    assert inputs.read(499) == {"Button": 1, "Mode": "Fast"}
    assert inputs.read(500) == {"Button": 0, "Mode": "Slow"}
    assert inputs.read(10**9) == {"Button": 0, "Mode": "Slow"}


def test_s15_an_empty_cell_keeps_the_value_of_the_row_before() -> None:
    inputs = script("t,Button,Mode\n0,1,Fast\n1,,Slow\n")
    assert inputs.read(1000) == {"Button": 1, "Mode": "Slow"}


def test_s15_columns_in_any_order_and_missing_inputs_keep_defaults() -> None:
    inputs = script("t,Mode\n0,Fast\n")
    assert inputs.read(0) == {"Mode": "Fast"}
    inputs = script("t , Mode , Button\n 0 , Fast , 1\n")
    assert inputs.read(0) == {"Mode": "Fast", "Button": 1}


def test_s15_blank_lines_are_ignored_and_a_bom_is_fine(tmp_path: Path) -> None:
    path = tmp_path / "s.csv"
    path.write_bytes(b"\xef\xbb\xbft,Button\n\n0.1,1\n")
    assert ScriptedInputs.from_csv(path, MACHINE).read(100) == {"Button": 1}


def test_s15_values_outside_the_raw_domain_are_errors_with_line_and_column() -> None:
    assert problems("t,Button,Mode\n0,1,Fast\n0.5,2,fast\n") == [
        "s.csv:3:5: E518 '2' is not a raw value of Button (raw values: 0, 1)",
        "s.csv:3:7: E518 'fast' is not a raw value of Mode (raw values: Slow, Fast)",
    ]


def test_s15_an_unknown_column_gets_a_did_you_mean() -> None:
    assert problems("t,Buton\n0,1\n") == [
        "s.csv:1:3: E514 unknown input column 'Buton' (did you mean 'Button'?)"
    ]


def test_s15_unsorted_or_repeated_times_are_errors() -> None:
    assert problems("t,Button\n1,1\n0.5,0\n1,1\n") == [
        "s.csv:3:1: E517 time 0.5 s is not after the previous row's 1 s "
        "(rows must be in increasing time order)",
        "s.csv:4:1: E517 time 1 s is not after the previous row's 1 s "
        "(rows must be in increasing time order)",
    ]


@pytest.mark.parametrize("cell", ["-1", "abc", "0.0005", "nan", "inf", ""])
def test_s15_a_time_that_is_not_whole_milliseconds_of_seconds_is_an_error(cell: str) -> None:
    (problem,) = problems(f"t,Button\n{cell},1\n")
    assert ": E516 time" in problem


@pytest.mark.parametrize(
    ("text", "code"),
    [
        ("", "E512"),
        ("\n\n", "E512"),
        ("time,Button\n0,1\n", "E513"),
        ("t,Button\n0,1,1\n", "E515"),
        ("t,Button,Button\n0,1,1\n", "E514"),
        ('t,"Button\n0,1\n', "E512"),
    ],
)
def test_s15_garbage_scripts_get_a_coded_error(text: str, code: str) -> None:
    assert any(f" {code} " in p for p in problems(text))


def test_s15_a_missing_or_non_utf8_file_is_a_script_error(tmp_path: Path) -> None:
    with pytest.raises(ScriptError, match="E001 cannot read the input script"):
        ScriptedInputs.from_csv(tmp_path / "nope.csv", MACHINE)
    bad = tmp_path / "bad.csv"
    bad.write_bytes(b"t,Button\n0,\xff\n")
    with pytest.raises(ScriptError, match=r"bad.csv:2:3: E003"):
        ScriptedInputs.from_csv(bad, MACHINE)


def test_scripted_rows_must_increase() -> None:
    with pytest.raises(ValueError, match="row times must increase"):
        ScriptedInputs([(100, {}), (100, {})])


def test_constant_inputs_return_the_same_values_at_any_time() -> None:
    inputs = ConstantInputs({"Button": 1})
    assert inputs.read(0) == inputs.read(12345) == {"Button": 1}


def test_random_providers_draw_as_documented() -> None:
    assert DisabledRandom().draw(COIN) == 0
    assert FixedRandom(1).draw(COIN) == 1
    sequence = SequenceRandom([1, 0, 0])
    assert [sequence.draw(COIN) for _ in range(5)] == [1, 0, 0, 1, 0]
    first, second = SeededRandom(3), SeededRandom(3)
    draws = [first.draw(COIN) for _ in range(50)]
    assert draws == [second.draw(COIN) for _ in range(50)]
    assert set(draws) == {0, 1}


def test_an_empty_sequence_is_refused() -> None:
    with pytest.raises(ValueError, match="at least one value"):
        SequenceRandom([])


@pytest.mark.parametrize(
    ("spec", "expected"),
    [
        ("disabled", "DisabledRandom()"),
        ("fixed:1", "FixedRandom(1)"),
        ("fixed:Left", "FixedRandom('Left')"),
        ("sequence:1,0, 1", "SequenceRandom([1, 0, 1])"),
        ("seed:42", "SeededRandom(42)"),
    ],
)
def test_random_specs_parse(spec: str, expected: str) -> None:
    assert repr(random_from_spec(spec)) == expected


@pytest.mark.parametrize(
    "spec", ["", "fixed:", "sequence:", "sequence:1,,0", "seed:x", "dice", "disabled:1"]
)
def test_bad_random_specs_are_script_errors(spec: str) -> None:
    with pytest.raises(ScriptError, match="E501"):
        random_from_spec(spec)


def test_virtual_clock_jumps_and_never_goes_back() -> None:
    clock = VirtualClock()
    clock.sleep_until_ns(500)
    clock.sleep_until_ns(200)
    assert clock.now_ns() == 500


def test_monotonic_clock_sleeps_until_an_absolute_deadline() -> None:
    clock = MonotonicClock()
    clock.sleep_until_ns(20_000_000)
    assert clock.now_ns() >= 20_000_000


def test_adapters_accept_mappings_callables_and_providers() -> None:
    assert as_input_provider({"Button": 1}).read(0) == {"Button": 1}
    assert as_input_provider(lambda t: {"Button": t % 2}).read(3) == {"Button": 1}
    assert as_input_provider(None).read(0) == {}
    provider = ConstantInputs({})
    assert as_input_provider(provider) is provider

    def coin(source: RandomSource) -> int:
        return 1

    assert as_random_provider(coin).draw(COIN) == 1
    assert as_random_provider(None).draw(COIN) == 0
    with pytest.raises(TypeError, match="inputs must be"):
        as_input_provider(42)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="rng must be"):
        as_random_provider("seed:1")  # type: ignore[arg-type]


def test_output_adapter_accepts_callables_and_providers() -> None:
    written: list[dict[str, str]] = []
    as_output_provider(lambda outputs: written.append(dict(outputs))).write({"Lamp": "On"})
    assert written == [{"Lamp": "On"}]

    class Lamp:
        def write(self, outputs: object) -> None:
            pass

    lamp = Lamp()
    assert as_output_provider(lamp) is lamp
    with pytest.raises(TypeError, match="an output must be"):
        as_output_provider("Lamp")  # type: ignore[arg-type]


def test_e518_caps_the_raw_values_it_lists() -> None:
    """Issue #9: a 0-400 cm encoding must not print 401 values in one hint."""
    encoding = ", ".join(f"{{raw: {r}, value: {'Near' if r < 20 else 'Far'}}}" for r in range(401))
    machine = load_machine_text(f"""\
format: 1
name: ranger
tick: 100ms
initial: A
inputs:
  Distance: {{type: enum, values: [Near, Far], encoding: [{encoding}], default: 0}}
outputs:
  Lamp: {{values: [Off]}}
states:
  A: {{outputs: {{Lamp: Off}}}}
transitions:
  - {{from: A, to: A, guard: Distance == Near}}
""")
    with pytest.raises(ScriptError) as caught:
        ScriptedInputs.from_csv_text("t,Distance\n0,401\n", machine, source="in.csv")
    (problem,) = caught.value.diagnostics
    assert problem.code == "E518"
    assert problem.hint == "raw values: 0, 1, 2, 3, 4, 5, 6, ..., 400 (401 values)"
