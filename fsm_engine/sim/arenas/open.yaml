# yaml-language-server: $schema=../../../schemas/arena.schema.json
# An empty walled room: the robot meets only the walls.
format: 1
name: open
description: An empty 4 m x 3 m room.
size: {width: 4.0, height: 3.0}
start: {x: 0.6, y: 0.6, heading: 30}
