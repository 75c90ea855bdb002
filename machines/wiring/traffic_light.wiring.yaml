# yaml-language-server: $schema=../../schemas/wiring.schema.json
#
# The pedestrian crossing on a Raspberry Pi: one LED (or a relay for a real lamp) per lamp,
# each on its own pin, and the push button to 3.3 V with the pull-down on. A value lights the
# pins listed for it and every other lamp of its output is off; Walkers=Dark lights nothing.
# The lamp monitor's output goes high while a lamp is broken. Pin numbers are BCM numbers.
format: 1
machine: traffic_light

inputs:
  Button: {pin: 17}        # latched in the machine: a press between two ticks still counts
  Lamp_fault: {pin: 27}

outputs:
  Cars:
    lamps:
      Green: 22
      Yellow: 23
      Red: 24
      Flashing_yellow: {pin: 23, blink: 0.5s}   # the yellow lamp: 0.5 s on, 0.5 s off
  Walkers:
    lamps:
      Dont_walk: 5
      Walk: 6
