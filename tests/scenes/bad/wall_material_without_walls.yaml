# Bad: a wall material other than the particles' in a scene without walls (no floor, no cylinder: periodic sides
# are no walls), where no particle ever touches a wall (the value was read and ignored).
gravity: [0, 0, 0]
container: {floor: false, side: periodic, box: [0.04, 0.04]}
particles:
  material: {sliding_friction: 0.3}
walls:
  material: {sliding_friction: 0.8}
