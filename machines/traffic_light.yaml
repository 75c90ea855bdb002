# yaml-language-server: $schema=../schemas/machine.schema.json
#
# A pedestrian crossing: cars have green until a pedestrian presses the button; cars keep green
# for at least 5 s. A press is its edge, rose(Button) (S30): a button held down, or stuck,
# asks for one crossing, not one per cycle, and only a release and a new press asks again.
# The button is latched, so a press shorter than a tick is read by the next tick and is still
# an edge there (S32). A lamp fault switches to flashing yellow until the fault has been gone
# for 3 s.
format: 1
name: traffic_light
description: >-
  A pedestrian crossing with a latched push button: each press (the button's rising edge, so a
  button held down asks once) gives at least 5 s of green for the cars, then yellow, all red,
  walk and clear; a lamp fault gives flashing yellow until it is repaired.
tick: 100ms
initial: Green_min

inputs:
  Button:
    type: bool
    latched: true
    default: 0
    description: Pedestrian push button (active high); latched between ticks.
  Lamp_fault:
    type: bool
    default: 0
    description: Lamp monitor; true while a lamp is broken.

outputs:
  Cars:
    values: [Green, Yellow, Red, Flashing_yellow]
  Walkers:
    values: [Dont_walk, Walk, Dark]

safe_outputs: {Cars: Flashing_yellow, Walkers: Dark}

states:
  Green_min:   {outputs: {Cars: Green,  Walkers: Dont_walk}, description: the first 5 s of green}
  Green_asked: {outputs: {Cars: Green,  Walkers: Dont_walk}, description: pressed during the first 5 s}
  Green:       {outputs: {Cars: Green,  Walkers: Dont_walk}, description: waiting for a press}
  Yellow:      {outputs: {Cars: Yellow, Walkers: Dont_walk}}
  All_red:     {outputs: {Cars: Red,    Walkers: Dont_walk}}
  Walk:        {outputs: {Cars: Red,    Walkers: Walk}}
  Clear:       {outputs: {Cars: Red,    Walkers: Dont_walk}, description: walkers clear the road}
  Fault:       {outputs: {Cars: Flashing_yellow, Walkers: Dark}}

# Every state's guards exclude each other: no order is needed to decide (and check proves it:
# with exclusive_guards an overlap would be an error, E404).
exclusive_guards: true
transitions:
  - {from: Green_min,   to: Fault,       guard: Lamp_fault}
  - {from: Green_min,   to: Green_asked, guard: not Lamp_fault and rose(Button) and not after 5s}
  - {from: Green_min,   to: Yellow,      guard: not Lamp_fault and rose(Button) and after 5s}
  - {from: Green_min,   to: Green,       guard: not Lamp_fault and not rose(Button) and after 5s}
  - {from: Green_asked, to: Fault,       guard: Lamp_fault}
  - {from: Green_asked, to: Yellow,      guard: not Lamp_fault and after 5s}
  - {from: Green,       to: Fault,       guard: Lamp_fault}
  - {from: Green,       to: Yellow,      guard: not Lamp_fault and rose(Button)}
  - {from: Yellow,      to: Fault,       guard: Lamp_fault}
  - {from: Yellow,      to: All_red,     guard: not Lamp_fault and after 2s}
  - {from: All_red,     to: Fault,       guard: Lamp_fault}
  - {from: All_red,     to: Walk,        guard: not Lamp_fault and after 1s}
  - {from: Walk,        to: Fault,       guard: Lamp_fault}
  - {from: Walk,        to: Clear,       guard: not Lamp_fault and after 5s}
  - {from: Clear,       to: Fault,       guard: Lamp_fault}
  - {from: Clear,       to: Green_min,   guard: not Lamp_fault and after 3s}
  - {from: Fault,       to: All_red,     guard: not Lamp_fault and after 3s}
