# user10's t03: a slide as the first state (MPC510: the hand starts at its home, not over the
# tile) of a 5 x 5 x 4 cm tile on the default frictions (MPC511: 0.64 x 4 cm + 5 mm > 2.5 cm)
statemachine:
  name: slide_start_tip
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: tile, shape: box, size: [0.05, 0.05, 0.04], mass: 0.1, position: [0.1, 0.6, 0.02], approach: [0, 0, -1]}
  states:
    - {name: slide_it, type: slide, object: tile, path: [{position: [0.25, 0.6, 0.02]}], force_range: [3, 10]}
    - {name: up, type: move, movement: guarded, path: [{position: [0.25, 0.6, 0.2]}]}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: slide_it, destination: up, events: [success]}
    - {origin: slide_it, destination: fail_end, events: [failure]}
    - {origin: slide_it, destination: fail_end, events: [{timeout: {duration: 30}}]}
    - {origin: up, destination: success_end, events: [success]}
    - {origin: up, destination: fail_end, events: [{timeout: {duration: 10}}]}
